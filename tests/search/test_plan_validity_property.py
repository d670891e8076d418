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
@given(problems(), st.sampled_from(["modules", "paper"]), st.booleans(), st.sampled_from(["paper", "diagonal"]),
       st.sampled_from([None, False]), st.booleans())
def test_anytime_and_shortcut_plans_are_valid(problem, heuristic, lazy, successors, paper_seed, split):
    """The fast engine's anytime mode re-parents states after the first solution, and shortcutting rewrites
    the path (with diagonal steps too); the search from the goal, when it wins, has its path turned round;
    split re-planning joins a reverse search's half to a forward one's: the returned plan must still pass the
    independent check, at the cost it reports, within the expansion limit."""
    problem = problem.with_settings(limits=Limits(1.0, 3000))
    plan = drina.plan(problem, engine="fast", weight=3.0, heuristic=heuristic, anytime=True, lazy_steps=lazy,
                      successors=successors, paper_seed=paper_seed, split=split)
    event(plan.status)
    for seg in plan.stats["segments"]:
        event(f"won by the search {seg.get('search', 'none')}")
    assert plan.stats["expansions"] <= problem.limits.max_expansions
    if plan.solved:
        assert validate_plan(plan, problem) == []
        for seg in plan.stats["segments"]:
            if "shortcut" in seg:
                assert seg["shortcut"]["cost_after"] <= seg["shortcut"]["cost_before"] + 1e-9
            if "split" in seg:
                event("split: halves joined" if "joined_cost" in seg["split"] else "split: no join")
                assert seg["split"]["cost_after"] <= seg["split"]["cost_before"] + 1e-9


@settings(max_examples=10, deadline=None,
          suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow, HealthCheck.data_too_large])
@given(problems(), st.sampled_from(["paper", "diagonal"]))
def test_split_plans_are_valid_and_never_dearer(problem, successors):
    """Split re-planning joins two searches' halves (the first planned backwards from the middle state): the
    joined plan must pass the independent check at the cost it reports, cost no more than the path it split,
    and stay within the expansion limit.  The module heuristic claims no optimality, so every solved segment
    with time left is split."""
    problem = problem.with_settings(limits=Limits(2.0, 20000))
    plan = drina.plan(problem, engine="fast", weight=3.0, heuristic="modules", anytime=True, split=True,
                      successors=successors)
    assert plan.stats["expansions"] <= problem.limits.max_expansions
    event(plan.status)
    if not plan.solved:
        return
    assert validate_plan(plan, problem) == []
    for seg in plan.stats["segments"]:
        if "split" in seg:
            split = seg["split"]
            event("split: halves joined" if "joined_cost" in split else "split: no join")
            assert split["cost_after"] <= split["cost_before"] + 1e-9
            assert split["expansions"] == sum(h["expansions"] for h in split["halves"])
