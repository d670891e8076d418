"""A route being driven: its times (stretch by stretch), and a route mended round a run of its states."""

from __future__ import annotations

import numpy as np

import drina
from drina.plan import Plan
from drina.simulate.route import Route
from drina.trajectory.smoothing import configs_of
from drina.trajectory.timing import time_path

TWO_GOALS = [{"x": 130, "y": 40, "shape": "O"}, {"x": 30, "y": 40, "shape": "O"}]


def test_times_stretch_by_stretch_are_those_of_the_whole_motion(load):
    problem = load(goals=TWO_GOALS)
    plan = drina.plan(problem)
    route = Route.of(plan, problem, 0, 2.0)
    assert route.timed_to < len(route) - 1  # only the first stretch, to the first waypoint, is timed at first
    configs = configs_of(plan)
    stops = np.zeros(len(configs), dtype=bool)
    stops[[last for _, _, last in plan.segments]] = True
    timing = time_path(problem.robot, configs, stops, problem.drive.limits)
    whole = 2.0 + timing.t[timing.index]
    assert np.allclose(route.timed_until(np.inf), whole, atol=1e-9)
    route.retime(problem, 3, 10.0)  # the robot waited at state 3 and leaves from rest at t = 10
    assert route.time_of(3) == 10.0 and route.time_of(len(route) - 1) > whole[-1] + 7.0


def test_a_mended_route_keeps_its_states_before_and_after_the_detour_and_its_goals(load):
    problem = load(goals=TWO_GOALS)
    plan = drina.plan(problem)
    route = Route.of(plan, problem, 0, 0.0)
    (_, _, end0), (_, _, end1) = plan.segments
    i, a, m = 2, end0 + 3, end0 + 9  # the robot at state 2; a detour of the second leg, from state a to state m
    xs, ys, qs = plan.xs[a:m + 1], plan.ys[a:m + 1], plan.qs[a:m + 1]
    # the detour: the old way with its first state twice (one state longer)
    way = Plan("w", "solved", problem.robot, np.insert(xs, 1, xs[0]), np.insert(ys, 1, ys[0]),
               np.insert(qs, 1, qs[0], axis=0), [(0, 0, m - a + 1)])
    mended = route.repaired(i, a, way, m, 0)
    assert len(mended) == len(plan) - i + 1
    assert np.allclose(mended.xs[:a - i], plan.xs[i:a]) and np.allclose(mended.xs[a - i:m - i + 2], way.xs)
    assert np.allclose(mended.xs[m - i + 2:], plan.xs[m + 1:])
    assert mended.segments == [(0, 0, end0 - i), (1, end0 - i, end1 - i + 1)]
