"""Property: every plan the planner returns passes the independent validity check."""

import numpy as np
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st
from shapely.geometry import box

import drina
from drina.planner import ENGINES
from drina.problem import Limits, Pose, Problem
from drina.robot import Robot
from drina.validate import validate_plan
from drina.world.collision import CollisionChecker
from drina.world.map import Map


@st.composite
def problems(draw):
    n = draw(st.sampled_from([2, 3]))
    robot = Robot(n, 6.0)
    obstacles = []
    for _ in range(draw(st.integers(0, 3))):
        x0 = draw(st.integers(0, 50))
        y0 = draw(st.integers(0, 30))
        obstacles.append(box(x0, y0, x0 + draw(st.integers(2, 12)), y0 + draw(st.integers(2, 12))))
    world = Map(60.0, 40.0, tuple(obstacles), resolution=2.0, inflation=1.0)
    step = draw(st.sampled_from([45.0, 90.0]))
    checker = CollisionChecker(robot, world)

    def pose():
        x = 2.0 * draw(st.integers(4, 26))
        y = 2.0 * draw(st.integers(4, 16))
        q1 = step * draw(st.integers(0, int(360 / step) - 1))
        rest = [step * draw(st.integers(int(lo // step), int(hi // step))) for lo, hi in robot.joint_limits]
        q = robot.normalise([q1, *rest])
        assume(bool(checker.states_valid(x, y, q)))
        return Pose(x, y, q)

    start = pose()
    goals = tuple(pose() for _ in range(draw(st.integers(1, 2))))
    return Problem(robot, world, start, goals, Limits(3.0, 400), step, "random")


@settings(max_examples=12, deadline=None,
          suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow, HealthCheck.data_too_large])
@given(problems(), st.sampled_from(sorted(ENGINES)))
def test_every_returned_plan_is_valid(problem, engine):
    plan = drina.plan(problem, engine=engine, weight=2.0)
    assert plan.status in ("solved", "no_path", "limit_reached")
    event(plan.status)
    assert plan.stats["expansions"] <= problem.limits.max_expansions
    if plan.solved:
        assert validate_plan(plan, problem) == []
        assert np.isclose(plan.to_dict()["cost"]["module_travel"], plan.cost["module_travel"], atol=1e-5)
    elif plan.status == "limit_reached":
        # a mission stopped by a limit keeps the legs it solved: those states must be valid too
        assert validate_plan(plan, problem) == []
    else:
        assert len(plan) == 0


@settings(max_examples=10, deadline=None,
          suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow, HealthCheck.data_too_large])
@given(problems(), st.sampled_from(["modules", "paper"]), st.sampled_from(["paper", "diagonal"]))
def test_anytime_and_shortcut_plans_are_valid(problem, heuristic, successors):
    """The fast engine's anytime mode re-parents states after the first solution (checking their steps when
    offered), seeds the diagonal set with a path of the paper's moves, and shortcutting rewrites the path
    (with diagonal steps too); the search from the goal, when it wins, has its path turned round: the returned
    plan must still pass the independent check, at the cost it reports, within the expansion limit."""
    problem = problem.with_settings(limits=Limits(1.0, 3000))
    plan = drina.plan(problem, engine="fast", weight=3.0, heuristic=heuristic, anytime=True, successors=successors)
    event(plan.status)
    for seg in plan.stats["segments"]:
        event(f"won by the search {seg.get('search', 'none')}")
    assert plan.stats["expansions"] <= problem.limits.max_expansions
    if plan.solved:
        assert validate_plan(plan, problem) == []
        for seg in plan.stats["segments"]:
            if "shortcut" in seg:
                assert seg["shortcut"]["cost_after"] <= seg["shortcut"]["cost_before"] + 1e-9
