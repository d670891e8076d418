"""TRAJ.csv and TRAJ.json: the columns the issue lists, the limits kept, start and end at the plan's."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from drina.trajectory.tables import TRAJECTORY_FORMAT, columns


def _csv(path) -> tuple[list[str], np.ndarray]:  # noqa: ANN001
    with open(path, newline="") as f:
        r = csv.reader(f)
        header = next(r)
        return header, np.array([[float(v) for v in row] for row in r])


def test_columns_are_the_documented_ones() -> None:
    assert columns(2) == [
        "t", "x", "y", "q1", "q2",
        "m1_x", "m1_y", "m1_yaw", "m1_vx", "m1_vy", "m1_wz", "m1_w1", "m1_w2", "m1_w3", "m1_w4",
        "m2_x", "m2_y", "m2_yaw", "m2_vx", "m2_vy", "m2_wz", "m2_w1", "m2_w2", "m2_w3", "m2_w4",
    ]


def test_csv_keeps_the_speed_and_hinge_rate_limits(exported, case1) -> None:  # noqa: ANN001
    header, rows = _csv(exported["csv"])
    plan, problem = case1
    n = plan.robot.modules
    assert header == columns(n)
    col = {name: rows[:, k] for k, name in enumerate(header)}
    t = col["t"]
    assert t[0] == 0 and np.all(np.diff(t) > 0)
    assert np.diff(t)[:-1] == pytest.approx(0.05, abs=1e-6)  # 20 samples a second, the last one at the end
    lim = problem.drive.limits
    dt = np.diff(t)
    for i in range(1, n + 1):
        speed = np.hypot(col[f"m{i}_vx"], col[f"m{i}_vy"])
        assert speed.max() <= lim.speed + 1e-5
        moved = np.hypot(np.diff(col[f"m{i}_x"]), np.diff(col[f"m{i}_y"])) / dt
        assert moved.max() <= lim.speed * 1.001 + 1e-3  # between samples, too (rounding to 6 decimals aside)
    for j in range(2, n + 1):
        rate = np.abs(np.diff(col[f"q{j}"])) / dt
        assert rate.max() <= lim.hinge_rate * 1.001 + 1e-3
    assert max(np.hypot(col["m1_vx"], col["m1_vy"]).max(), 0) > 0.9 * lim.speed  # and the robot does drive fast
    # start and end at the plan's first and last states, at rest
    np.testing.assert_allclose([col["x"][0], col["y"][0]], [plan.xs[0], plan.ys[0]])
    np.testing.assert_allclose([col["x"][-1], col["y"][-1]], [plan.xs[-1], plan.ys[-1]])
    np.testing.assert_allclose(rows[-1, 3:3 + n], plan.qs[-1], atol=1e-6)
    wheels = [c for c in header if "_w" in c and not c.endswith("wz")]
    assert np.abs(rows[[0, -1]][:, [header.index(c) for c in wheels]]).max() == 0


def test_json_holds_the_same_table(exported) -> None:  # noqa: ANN001
    header, rows = _csv(exported["csv"])
    doc = json.loads(exported["json"].read_text())
    assert doc["format"] == TRAJECTORY_FORMAT
    assert doc["columns"] == header
    np.testing.assert_allclose(np.array(doc["samples"]), rows, atol=1e-6)
    assert doc["duration"] == pytest.approx(rows[-1, 0], abs=1e-6)
    assert doc["limits"] == {"speed": 20.0, "accel": 20.0, "hinge_rate": 30.0, "hinge_accel": 60.0}
    s = doc["summary"]
    assert s["module_travel"]["smoothed"] < s["module_travel"]["plan"]
    assert s["waypoints"][-1]["t"] == pytest.approx(doc["duration"])
