"""The paper-faithful DRiNA* engine: solves, stops, and finds optimal paper_g at w = 1."""

import time

import numpy as np
import pytest
from shapely.geometry import box

import drina
from drina.problem import Limits, Pose, Problem
from drina.robot import Robot
from drina.search.lattice import paper_moves, single_joint_moves
from drina.validate import validate_plan
from drina.world.map import Map


def small_problem(goals, obstacles=(), limits=None, size=(60.0, 40.0), resolution=2.0, step=45.0):
    robot = Robot(2, 6.0)
    world = Map(size[0], size[1], tuple(obstacles), resolution=resolution, inflation=1.0)
    return Problem(robot, world, Pose(14.0, 20.0, (0.0, 0.0)), tuple(goals), limits or Limits(30, 20000), step, "small")


def test_paper_move_count():
    for n in (2, 3, 4):
        moves = paper_moves(n)
        assert len(moves) == 5 * 3**n - 1
        assert len({tuple(m) for m in moves}) == len(moves)
        assert not np.any(np.all(moves == 0, axis=1))
    assert len(single_joint_moves(8)) == 4 + 10 * 8


def test_open_space_plan_is_valid_and_straight():
    problem = drina.load_scenario("open-space")
    plan = drina.plan(problem, engine="paper")
    assert plan.solved
    assert validate_plan(plan, problem) == []
    # 40 cm to the right and a 90 degree heading change: one linear cell or
    # one 5-degree turn per step, so at least 40 steps.
    assert len(plan) - 1 >= 40
    assert plan.cost["paper_g"] == pytest.approx(40 + 10 * np.radians(90), rel=1e-6)


def test_optimal_at_weight_one_matches_dijkstra():
    """With w = 1 the (consistent) heuristic keeps A* optimal: same cost as w = 0 (Dijkstra)."""
    goal = Pose(30.0, 22.0, (90.0, -90.0))
    wall = [box(21, 0, 24, 15)]
    problem = small_problem([goal], wall, size=(40.0, 32.0))
    a = drina.plan(problem, engine="paper", weight=1.0)
    b = drina.plan(problem, engine="paper", weight=0.0)
    assert a.solved and b.solved
    assert a.cost["paper_g"] == pytest.approx(b.cost["paper_g"], abs=1e-9)
    assert a.stats["expansions"] < b.stats["expansions"]
    for p in (a, b):
        assert validate_plan(p, problem) == []


def test_no_path_when_a_single_module_cannot_pass():
    wall = [box(28, 0, 32, 40)]
    plan = drina.plan(small_problem([Pose(44.0, 20.0, (0.0, 0.0))], wall), engine="paper")
    assert plan.status == "no_path"
    assert plan.stats["expansions"] <= 1
    assert len(plan) == 0


def test_no_path_when_the_space_is_exhausted():
    """A closed corridor one module wide: a single module could stand at the goal, but the
    robot cannot turn round to face the other way, so the search runs out of states."""
    walls = [box(0, 0, 50, 16), box(0, 24, 50, 40), box(0, 16, 10, 24), box(40, 16, 50, 24)]
    robot = Robot(2, 6.0)
    world = Map(50.0, 40.0, tuple(walls), resolution=2.0, inflation=1.0)
    problem = Problem(robot, world, Pose(20.0, 20.0, (0.0, 0.0)), (Pose(20.0, 20.0, (180.0, 0.0)),),
                      Limits(30, 20000), 90.0, "corridor")
    plan = drina.plan(problem, engine="paper")
    assert plan.status == "no_path"
    assert 1 <= plan.stats["expansions"] < 100
    assert plan.message == "the search space was exhausted"


def test_expansion_limit_is_respected():
    problem = drina.load_scenario("narrow-gap").with_settings(limits=Limits(60, 25))
    plan = drina.plan(problem, engine="paper")
    assert plan.status == "limit_reached"
    assert plan.stats["expansions"] <= 25
    assert "expansion" in plan.message


def test_time_limit_is_respected():
    problem = drina.load_scenario("narrow-gap").with_settings(limits=Limits(0.5, 10**9))
    t = time.perf_counter()
    plan = drina.plan(problem, engine="paper", weight=1.0)
    assert plan.status == "limit_reached"
    assert time.perf_counter() - t < 0.5 + 1.0  # one expansion of slack, plus set-up
    assert "time" in plan.message


def test_multi_waypoint_mission():
    goals = [Pose(30.0, 20.0, (90.0, 0.0)), Pose(30.0, 30.0, (90.0, -90.0)), Pose(46.0, 30.0, (0.0, 0.0))]
    problem = small_problem(goals)
    plan = drina.plan(problem, engine="paper")
    assert plan.solved
    assert [s[0] for s in plan.segments] == [0, 1, 2]
    for (_, _, last), (_, first, _) in zip(plan.segments, plan.segments[1:]):
        assert first == last
    assert validate_plan(plan, problem) == []


def test_progress_callback_is_called():
    seen = []
    problem = drina.load_scenario("narrow-gap").with_settings(limits=Limits(60, 60))
    from drina.planner import ENGINES

    plan = drina.plan(problem, engine="paper", on_progress=seen.append, progress_every=0.0)
    assert "paper" in ENGINES and plan.stats["expansions"] <= 60
    assert len(seen) >= 30
    assert [p.expansions for p in seen] == sorted(p.expansions for p in seen)
    assert seen[-1].expansions <= 60 and seen[-1].elapsed > 0


def test_scenario_options_for_other_engines_are_left_out_and_noted():
    problem = drina.load_scenario("open-space").with_settings(options={"cost": "travel", "weight": 2.0})
    plan = drina.plan(problem, engine="paper")
    assert plan.solved and plan.stats["ignored_options"] == ["cost"]
    with pytest.raises(drina.InputError, match="takes no option heuristic"):
        drina.plan(problem, engine="paper", heuristic="modules")
