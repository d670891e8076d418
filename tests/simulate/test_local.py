"""A detour planned in a window of the map is a path of the whole map."""

from __future__ import annotations

from drina.planner import Planner
from drina.problem import Pose
from drina.simulate.local import back_in_map, in_window, shifted, window_margin, window_rect
from drina.validate import validate_plan


def test_a_way_planned_in_a_window_is_valid_on_the_whole_map(load):
    # a long corridor with a post: the window about the two robots is a fraction of it, its edge a wall
    problem = load(map={"size": [400, 80], "resolution": 5, "inflation": 2,
                        "obstacles": [[[60, 30], [70, 30], [70, 50], [60, 50]]]})
    start, goal = problem.start, Pose(100.0, 40.0, problem.start.q)
    rect = window_rect(problem, problem.world, [start, goal], window_margin(problem))
    assert rect[0] >= 0 and rect[2] < 400 and rect[2] - rect[0] < 200
    world, corner = in_window(problem.world, rect)
    way = Planner(problem.robot, world, angle_step=problem.angle_step, weight=3).solve(
        shifted(start, corner), [shifted(goal, corner)], time_limit=20)
    assert way.solved
    whole = back_in_map(way, corner)
    assert abs(whole.xs[0] - start.x) < 1e-9 and abs(whole.xs[-1] - goal.x) < 1e-9
    assert validate_plan(whole, problem.with_settings(goals=(goal,)), sample_mm=2.0) == []
