"""The drive loop: plan on what is known, sense at every state, replan, stop safely; every run checked against the
true map by validate_plan (through drina.simulate.check.run_problems)."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import drina
from drina.errors import InputError
from drina.simulate.check import run_problems
from drina.simulate.drive import PlannerCache, simulate
from drina.simulate.sensing import true_map
from drina.validate import validate_plan
from tests.simulate.conftest import scenario, write

#: validate_plan's sampling here (mm): its 0.5 mm default is slow on these 45-degree turns (arcs of up to 60 cm)
MM = 2.0
WALL = [[80, 0], [90, 0], [90, 50], [80, 50]]  # leaves a 30 cm way at the top


def events(plan, kind):
    return [e for e in plan.stats["events"] if e["event"] == kind]


def test_a_hidden_wall_is_sensed_and_driven_round(load):
    problem = load(unknown_obstacles=[WALL])
    first = drina.plan(problem)  # what a planner that knew only the map would drive
    truth = problem.with_settings(world=true_map(problem))
    assert validate_plan(first, truth, sample_mm=MM) != []  # it goes through the wall: the check can fail
    run = simulate(problem)
    assert run.solved and run.stats["replans"] >= 1
    assert run_problems(run, problem, sample_mm=MM) == []
    kinds = [e["event"] for e in run.stats["events"]]
    assert kinds[0] == "planned" and "sensed" in kinds and kinds[-1] == "reached"
    assert kinds.index("sensed") < kinds.index("replanned")
    assert len(run.stats["replan_s"]) == run.stats["replans"]
    assert events(run, "reached")[0]["message"] == "reached goal 1 of 1" and events(run, "reached")[0]["goal"] == 0
    assert run.segments == [(0, 0, len(run) - 1)]
    times = np.asarray(run.stats["times"])
    assert times.shape == (len(run), 2) and np.all(np.diff(times.ravel()) >= 0)


def test_the_first_plan_comes_before_any_sensing(load):
    # a box in reach of the sensor at the start, off the way: sensed at t = 0, after the first plan, no replan
    problem = load(unknown_obstacles=[[[30, 60], [40, 60], [40, 70], [30, 70]]])
    run = simulate(problem)
    kinds = [(e["event"], e["t"]) for e in run.stats["events"]]
    assert kinds[:2] == [("planned", 0.0), ("sensed", 0.0)]
    assert run.stats["replans"] == 0 and run.solved


def test_a_way_sealed_by_a_hidden_wall_stops_safely_and_says_why(load):
    problem = load(unknown_obstacles=[[[80, 0], [90, 0], [90, 80], [80, 80]]])
    run = simulate(problem)
    assert run.status == "no_path" and run.message.startswith("no path remains")
    assert events(run, "stopped")[0]["message"] == run.message
    assert run_problems(run, problem, sample_mm=MM) == []  # it never drove into the wall it found
    assert run.segments == []


def test_a_goal_covered_by_a_hidden_obstacle_stops_and_names_the_goal(load):
    problem = load(unknown_obstacles=[[[118, 28], [142, 28], [142, 52], [118, 52]]])
    run = simulate(problem)
    assert run.status == "no_path" and "goal 1 of 1" in run.message
    assert run_problems(run, problem, sample_mm=MM) == []


def test_waypoints_are_reached_in_order_and_a_replan_keeps_the_legs_after_it(load):
    goals = [{"x": 130, "y": 40, "shape": "O"}, {"x": 30, "y": 40, "shape": "O"}]
    problem = load(goals=goals, unknown_obstacles=[WALL])
    run = simulate(problem)
    assert run.solved and [e["goal"] for e in events(run, "reached")] == [0, 1]
    assert [e["message"] for e in events(run, "reached")] == ["reached goal 1 of 2", "reached goal 2 of 2"]
    assert run_problems(run, problem, sample_mm=MM) == []


SHUTTLE = {"polygon": [[80, 5], [90, 5], [90, 15], [80, 15]],
           "path": [[85, 10, 2], [85, 70, 8], [85, 10, 14], [85, 70, 20], [85, 10, 26]]}


def test_a_moving_obstacle_is_waited_for_and_never_touched(load):
    problem = load(moving_obstacles=[SHUTTLE], sensor={"range": 40})
    run = simulate(problem)
    assert run.solved
    assert run_problems(run, problem, sample_mm=MM) == []  # its places at the driven times included
    times = np.asarray(run.stats["times"])
    assert np.any(times[:, 1] > times[:, 0]) or run.stats["replans"] > 0  # it had to wait or go round


def test_the_check_sees_a_robot_that_stands_in_a_moving_obstacles_way(tmp_path):
    data = scenario(moving_obstacles=[{"polygon": [[25, -60], [35, -60], [35, -50], [25, -50]], "velocity": [0, 4]}])
    problem = drina.load_scenario(write(tmp_path, data))
    s = problem.start
    run = drina.Plan("sim", "no_path", problem.robot, np.array([s.x]), np.array([s.y]), np.array([s.q]),
                     stats={"times": [[0.0, 60.0]]})
    assert any("comes within the inflation of the standing robot" in e for e in run_problems(run, problem, sample_mm=MM))
    run.stats["times"] = [[0.0, 10.0]]  # gone before it comes
    assert run_problems(run, problem, sample_mm=MM) == []


def test_planners_are_kept_per_known_map(load):
    problem = load(unknown_obstacles=[WALL])
    cache = PlannerCache(problem, 2)
    a = cache.get(problem.world)
    assert cache.get(problem.world) is a and (cache.made, cache.reused) == (1, 1)
    b = cache.get(true_map(problem))
    assert b is not a and cache.made == 2


def test_a_first_plan_with_a_bad_goal_is_an_input_error(load):
    problem = load(goals=[{"x": 131, "y": 40, "shape": "O"}])
    try:
        simulate(problem)
    except InputError as exc:
        assert exc.field == "goals[0]" and exc.file == problem.source
    else:
        raise AssertionError("a goal off the lattice was accepted")


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.tuples(st.integers(50, 140), st.integers(0, 80), st.integers(4, 25), st.integers(4, 40)),
                min_size=1, max_size=4))
def test_any_hidden_boxes_the_run_is_valid_on_the_true_map(tmp_path_factory, boxes):
    polys = [[[x, y], [x + w, y], [x + w, y + h], [x, y + h]] for x, y, w, h in boxes]
    path = write(tmp_path_factory.mktemp("sim"), scenario(unknown_obstacles=polys))
    try:
        problem = drina.load_scenario(path)
    except InputError:
        assume(False)  # a box on the start
    run = simulate(problem, time_limit=5)
    assert run.status in ("solved", "no_path")
    assert run_problems(run, problem, sample_mm=MM) == []


def test_a_detour_never_passes_a_waypoint_by(load):
    # the wall is sensed on the way back (leg 2) while the robot is still on leg 1: the detour must not skip goal 1
    goals = [{"x": 60, "y": 40, "shape": "O"}, {"x": 130, "y": 40, "shape": "O"}]
    problem = load(goals=goals, unknown_obstacles=[WALL], sensor={"range": 40})
    run = simulate(problem)
    assert run.solved and [e["goal"] for e in events(run, "reached")] == [0, 1]
    assert run_problems(run, problem, sample_mm=MM) == []
