"""Smoothing: the smoothed motion starts and ends where the plan does, passes the exact checker and validate_plan."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings

import drina
from drina.costs import module_travel
from drina.trajectory.smoothing import configs_of, hinge_reversals, smooth_path
from drina.validate import validate_plan
from drina.world.collision import CollisionChecker
from tests.search.test_plan_validity_property import problems

_SMOOTHED: dict = {}


@pytest.fixture(params=["narrow_gap", "case1"])
def planned(request: pytest.FixtureRequest):  # noqa: ANN201
    """(plan, problem, smoothed path), smoothed once per session."""
    if request.param not in _SMOOTHED:
        plan, problem = request.getfixturevalue(request.param)
        _SMOOTHED[request.param] = (plan, problem, smooth_path(plan, problem))
    return _SMOOTHED[request.param]


def test_smoothed_motion_is_valid_everywhere(planned) -> None:  # noqa: ANN001
    plan, problem, path = planned
    c = path.configs
    checker = CollisionChecker(problem.robot, problem.world)
    assert checker.states_valid(c[:, 0], c[:, 1], c[:, 2:]).all()
    assert checker.steps_valid(c[:-1, 0], c[:-1, 1], c[:-1, 2:], c[1:, 0], c[1:, 1], c[1:, 2:]).all()
    assert validate_plan(path.to_plan(plan), problem) == []


def test_ends_and_waypoints_are_the_plans(planned) -> None:  # noqa: ANN001
    plan, problem, path = planned
    own = configs_of(plan)
    np.testing.assert_array_equal(path.configs[0], own[0])
    np.testing.assert_array_equal(path.configs[-1], own[-1])
    assert [g for g, _, _ in path.segments] == [g for g, _, _ in plan.segments]
    for (_, _, last), (_, _, plan_last) in zip(path.segments, plan.segments):
        np.testing.assert_array_equal(path.configs[last], own[plan_last])
        assert path.stops[last]
    assert path.stops[0] and path.stops[-1]


def test_steps_are_sub_steps_of_the_lattice(planned) -> None:  # noqa: ANN001
    plan, problem, path = planned
    d = np.abs(np.diff(path.configs, axis=0))
    assert d[:, :2].max() <= min(problem.world.resolution / 2, 0.5) + 1e-9
    assert d[:, 2:].max() <= min(problem.angle_step / 2, 2.5) + 1e-9
    assert (d.max(axis=1) > 0).all()


def test_less_travel_and_fewer_reversals(case1) -> None:  # noqa: ANN001
    plan, problem = case1
    path = smooth_path(plan, problem)
    c = path.configs
    assert module_travel(plan.robot, c[:, 0], c[:, 1], c[:, 2:]) < module_travel(plan.robot, plan.xs, plan.ys, plan.qs)
    assert hinge_reversals(c) < hinge_reversals(configs_of(plan))
    assert path.stops.sum() < len(plan) / 4  # most lattice corners are gone


def test_hinge_reversals_counts_changes_of_direction() -> None:
    q = np.array([[0, 0, 0], [0, 0, 5], [0, 0, 10], [0, 0, 10], [0, 0, 5], [0, 5, 0], [0, 0, 5]], dtype=float)
    c = np.column_stack((np.zeros(len(q)), np.zeros(len(q)), q))
    assert hinge_reversals(c) == 2 + 1  # q3: up, (rest), down, down, up; q2: up then down


@settings(max_examples=8, deadline=None,
          suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow, HealthCheck.data_too_large])
@given(problems())
def test_smoothed_random_plans_pass_both_checkers(problem) -> None:  # noqa: ANN001
    """Random maps, robots and lattices (those of the planner's own property test)."""
    plan = drina.plan(problem, engine="fast", weight=2.0)
    assume(plan.solved)
    path = smooth_path(plan, problem)
    c = path.configs
    checker = CollisionChecker(problem.robot, problem.world)
    assert checker.states_valid(c[:, 0], c[:, 1], c[:, 2:]).all()
    assert checker.steps_valid(c[:-1, 0], c[:-1, 1], c[:-1, 2:], c[1:, 0], c[1:, 1], c[1:, 2:]).all()
    assert validate_plan(path.to_plan(plan), problem, sample_mm=1.0) == []
    np.testing.assert_array_equal(c[[0, -1]], configs_of(plan)[[0, -1]])


def test_a_kept_corner_after_a_rounded_one_is_checked(tmp_path) -> None:  # noqa: ANN001
    """Generated rooms world 8 of seed 1: a corner could not be rounded right after one that was.

    The straight way from the rounded arc's end to the kept corner was not
    checked (the shortcut had checked that segment cut from its own start), and
    it collided: the whole leg failed its last check and fell back to the plan's
    steps with a stop at every state (199 stops, more travel than the plan).
    """
    from drina.generator import make_world
    from drina.generator.write import write_world

    problem = drina.load_scenario(write_world(make_world("rooms", 1, 8), "rooms-1-008", tmp_path))
    plan = drina.plan(problem)
    assert plan.solved, plan.message
    path = smooth_path(plan, problem)
    c = path.configs
    assert module_travel(plan.robot, c[:, 0], c[:, 1], c[:, 2:]) < plan.cost["module_travel"]
    assert path.stops.sum() < 20
    assert validate_plan(path.to_plan(plan), problem) == []
