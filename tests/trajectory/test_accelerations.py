"""The exported CSV, read back: every module centre's acceleration (the whole vector) and every hinge's within the limits.

Measured as docs/trajectory.md says: the change of each module's velocity
(``m{i}_vx``, ``m{i}_vy`` turned into the map frame by ``m{i}_yaw``) between
consecutive samples over the time between them, and the second differences
of its positions ``m{i}_x``, ``m{i}_y``; for hinge ``j``, the change of its
rate ``m{j}_wz - m{j-1}_wz`` and the second differences of ``q{j}``.
"""

from __future__ import annotations

import csv
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings

import drina
from drina.trajectory.limits import Drive, MotionLimits
from drina.trajectory.model import make_trajectory
from drina.trajectory.tables import write_csv
from tests.search.test_plan_validity_property import problems

ROUNDING = 1e-2  # the CSV's 6 decimals, in second differences of positions 0.05 s apart (about 1e-3)


def _read(path: Path) -> dict[str, np.ndarray]:
    with open(path, newline="") as f:
        r = csv.reader(f)
        header = next(r)
        rows = np.array([[float(v) for v in row] for row in r])
    return {name: rows[:, k] for k, name in enumerate(header)}


def _second_differences(values: np.ndarray, t: np.ndarray) -> np.ndarray:
    """``(N, ...)`` samples at times ``t``: the change of the mean rate between intervals over the time between them."""
    dt = np.diff(t).reshape((-1,) + (1,) * (values.ndim - 1))
    rate = np.diff(values, axis=0) / dt
    return np.diff(rate, axis=0) / ((dt[:-1] + dt[1:]) / 2)


def peak_accelerations(col: dict[str, np.ndarray], n: int) -> dict[str, float]:
    """The largest module-centre (cm/s^2) and hinge (deg/s^2) accelerations of a CSV, measured both ways."""
    t = col["t"]
    dt = np.diff(t)[:, None]
    acc_v = acc_p = hinge_v = hinge_q = 0.0
    for i in range(1, n + 1):
        yaw = np.radians(col[f"m{i}_yaw"])
        vx, vy = col[f"m{i}_vx"], col[f"m{i}_vy"]
        v = np.column_stack((np.cos(yaw) * vx - np.sin(yaw) * vy, np.sin(yaw) * vx + np.cos(yaw) * vy))
        acc_v = max(acc_v, float(np.linalg.norm(np.diff(v, axis=0) / dt, axis=1).max(initial=0.0)))
        p = np.column_stack((col[f"m{i}_x"], col[f"m{i}_y"]))
        acc_p = max(acc_p, float(np.linalg.norm(_second_differences(p, t), axis=1).max(initial=0.0)))
    for j in range(2, n + 1):
        rate = col[f"m{j}_wz"] - col[f"m{j - 1}_wz"]
        hinge_v = max(hinge_v, float(np.abs(np.diff(rate) / dt[:, 0]).max(initial=0.0)))
        hinge_q = max(hinge_q, float(np.abs(_second_differences(col[f"q{j}"], t)).max(initial=0.0)))
    return {"accel": acc_v, "accel_from_positions": acc_p, "hinge_accel": hinge_v, "hinge_accel_from_angles": hinge_q}


def _check(peaks: dict[str, float], limits) -> None:  # noqa: ANN001
    assert peaks["accel"] <= limits.accel * (1 + 1e-6) + 1e-4, peaks
    assert peaks["accel_from_positions"] <= limits.accel + ROUNDING, peaks
    assert peaks["hinge_accel"] <= limits.hinge_accel * (1 + 1e-6) + 1e-4, peaks
    assert peaks["hinge_accel_from_angles"] <= limits.hinge_accel + ROUNDING, peaks


def test_exported_case1_keeps_the_acceleration_limits(exported, case1) -> None:  # noqa: ANN001
    plan, problem = case1
    peaks = peak_accelerations(_read(exported["csv"]), plan.robot.modules)
    _check(peaks, problem.drive.limits)
    assert peaks["accel"] > 0.95 * problem.drive.limits.accel  # and the profile does use them
    assert peaks["hinge_accel"] > 0.95 * problem.drive.limits.hinge_accel


@pytest.mark.parametrize("rate", [20.0, 200.0])
def test_narrow_gap_keeps_them_at_any_rate(narrow_gap, tmp_path: Path, rate: float) -> None:  # noqa: ANN001
    """Big rounded corners on a coarse lattice; at 200 samples a second the samples see the curve up close."""
    plan, problem = narrow_gap
    out = write_csv(make_trajectory(plan, problem, rate=rate), tmp_path / "narrow.csv")
    peaks = peak_accelerations(_read(out), plan.robot.modules)
    if rate > 100:  # 6 decimals, 5 ms apart: the positions' second differences are rounding-limited
        peaks["accel_from_positions"] = peaks["hinge_accel_from_angles"] = 0.0
    _check(peaks, problem.drive.limits)


def test_tight_limits_are_kept_too(case1, tmp_path: Path) -> None:  # noqa: ANN001
    plan, problem = case1
    problem = replace(problem, drive=Drive(MotionLimits(speed=30.0, accel=3.0, hinge_rate=45.0, hinge_accel=10.0)))
    out = write_csv(make_trajectory(plan, problem), tmp_path / "slow.csv")
    _check(peak_accelerations(_read(out), plan.robot.modules), problem.drive.limits)


@settings(max_examples=5, deadline=None,
          suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow, HealthCheck.data_too_large,
                                 HealthCheck.function_scoped_fixture])
@given(problem=problems())
def test_random_plans_keep_the_acceleration_limits(problem, tmp_path: Path) -> None:  # noqa: ANN001
    """Random maps, robots and lattices (the planner's own property test's problems), exported and read back."""
    plan = drina.plan(problem, engine="fast", weight=2.0)
    assume(plan.solved)
    out = write_csv(make_trajectory(plan, problem), tmp_path / "random.csv")
    _check(peak_accelerations(_read(out), plan.robot.modules), problem.drive.limits)
