"""OMPL peers: drina's checks as OMPL's validity checker and motion validator; a real OMPL run when installed."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from drina.bench.ompl_peer import STATUS_EXACT, DrinaValidity
from drina.bench.runner import Task, row_of, run_child
from drina.bench.specs import parse_spec
from drina.scenario import load_scenario
from drina.search.heuristics import module_travel_lower_bound

needs_ompl = pytest.mark.skipif(importlib.util.find_spec("ompl") is None, reason="ompl is not installed")


def _state(pose: Any) -> np.ndarray:
    return np.array([pose.x, pose.y, *pose.q], dtype=float)


def test_substeps_are_at_most_one_lattice_step() -> None:
    problem = load_scenario("narrow-gap")  # resolution 5, angle step 45
    v = DrinaValidity(problem)
    a = _state(problem.start)
    b = a + np.array([23.0, -7.0, 200.0, -100.0, 10.0, 0.0])
    pts = v.substeps(a, b)
    assert np.allclose(pts[0], a) and np.allclose(pts[-1], b)
    steps = np.abs(np.diff(pts, axis=0))
    assert np.all(steps[:, :2] <= 5.0 + 1e-9) and np.all(steps[:, 2:] <= 45.0 + 1e-9)
    assert len(pts) - 1 == math.ceil(200.0 / 45.0)


def test_motion_validator_rejects_a_motion_through_the_wall() -> None:
    problem = load_scenario("narrow-gap")
    v = DrinaValidity(problem)
    start, goal = _state(problem.start), _state(problem.goals[0])
    assert v.state_valid(start) and v.state_valid(goal)
    assert not v.motion_valid(start, goal)  # the O-shaped robot cannot drive through the 20 cm wall
    assert v.motion_valid(start, start + np.array([10.0, 0, 0, 0, 0, 0]))  # free space in front of it
    assert v.motion_valid(start, start + np.array([0, 0, 90.0, 0, 0, 0]))  # turning on the spot
    assert (v.state_checks, v.motion_checks) == (2, 3)


def test_interpolated_path_keeps_its_waypoints() -> None:
    problem = load_scenario("open-space")
    v = DrinaValidity(problem)
    a = _state(problem.start)
    way = np.stack([a, a + [4.5, 0, 0, 0, 0, 0], a + [4.5, 3, 12, 0, 0, 0]])
    dense = v.interpolate(way)
    assert np.allclose(dense[0], way[0]) and np.allclose(dense[-1], way[-1])
    assert any(np.allclose(d, way[1]) for d in dense)
    assert np.all(np.abs(np.diff(dense, axis=0)) <= v.max_step + 1e-9)


def test_the_planners_checks_are_the_reference_checks() -> None:
    """The compiled state and motion tests OMPL calls give the reference checker's verdicts (no OMPL needed)."""
    problem = load_scenario("narrow-gap")
    v = DrinaValidity(problem)
    rng = np.random.default_rng(3)
    a = _state(problem.start)
    lo = np.array([0.0, 0.0, -360.0] + [lim[0] for lim in problem.robot.joint_limits])
    hi = np.array([problem.world.width, problem.world.height, 360.0] + [lim[1] for lim in problem.robot.joint_limits])
    states = rng.uniform(lo, hi, (400, len(a)))
    ref = v.checker.states_valid(states[:, 0], states[:, 1], states[:, 2:])
    assert [v.state_valid(s) for s in states] == list(ref) and 0 < ref.sum() < len(ref)
    valid = states[ref]
    verdicts = []
    for i in range(40):
        b = valid[i] + (valid[i + 1] - valid[i]) * 0.1
        verdicts.append(v.motion_valid(valid[i], b))
        assert verdicts[-1] == (v.path_valid(v.substeps(valid[i], b)))
    assert any(verdicts) and not all(verdicts)


@needs_ompl
@pytest.mark.parametrize("planner", ["ompl:RRTConnect", "ompl:BITstar", "ompl:KPIECE1"])
def test_ompl_solves_the_tiny_case(planner: str, tiny_scenario: Path) -> None:
    task = Task(str(tiny_scenario), planner, 0, 7, 20.0)
    outcome = run_child(task)
    assert outcome.result is not None, outcome.stderr_tail
    bound = module_travel_lower_bound(load_scenario(tiny_scenario))
    row = row_of(task, parse_spec(planner), outcome, bound, "tiny")
    assert row["status"] == "solved", row["message"]
    assert row["solved"] is True and row["verified"] is True and row["ompl_status"] == STATUS_EXACT
    assert row["module_travel"] >= bound * (1 - 1e-3)
    assert row["module_travel_raw"] >= bound * (1 - 1e-3)
    assert row["state_checks"] + row["motion_checks"] > 0 and row["graph_states"] >= 2
    assert row["checks_per_s"] > 0
    # every motion check tests at least its end state
    assert row["motion_state_tests"] >= row["motion_checks"] and row["motion_step_tests"] >= 0
    assert row["tests_per_s"] >= row["checks_per_s"] * (1 - 1e-6)
    assert 0 < row["time_s"] <= 20.0 + 1.0
    assert row["peak_rss_mb"] > 5


@needs_ompl
def test_ompl_reports_failure_on_the_no_path_case() -> None:
    task = Task("no-path", "ompl:RRTConnect", 0, 1, 2.0)
    row = row_of(task, parse_spec("ompl:RRTConnect"), run_child(task), math.inf, "no-path")
    assert row["status"] == "limit_reached" and row["solved"] is False
    assert 1.9 <= row["time_s"] <= 4.0
    assert row["state_checks"] > 0 and row["motion_checks"] > 0 and row["checks_per_s"] > 0  # counts, unsolved too


def test_indexed_checks_are_the_array_checks() -> None:
    """OMPL's callbacks read states by index into the checker's buffers: the same verdicts, counted."""
    problem = load_scenario("narrow-gap")
    v = DrinaValidity(problem)
    rng = np.random.default_rng(5)
    lo = np.array([0.0, 0.0, -360.0] + [lim[0] for lim in problem.robot.joint_limits])
    hi = np.array([problem.world.width, problem.world.height, 360.0] + [lim[1] for lim in problem.robot.joint_limits])
    states = rng.uniform(lo, hi, (300, len(lo)))
    ok = [v.indexed_state_valid(list(s)) for s in states]
    assert ok == [v.state_valid(s) for s in states] and any(ok) and not all(ok)
    valid = states[np.array(ok)]
    ends = valid[:-1] + (valid[1:] - valid[:-1]) * 0.1
    verdicts = [v.indexed_motion_valid(list(a), list(b)) for a, b in zip(valid[:-1], ends, strict=True)]
    assert verdicts == [v.motion_valid(a, b) for a, b in zip(valid[:-1], ends, strict=True)]
    assert any(verdicts) and not all(verdicts)
    assert (v.state_checks, v.motion_checks) == (600, 2 * len(ends))
