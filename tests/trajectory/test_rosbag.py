"""RUN.mcap, read back with rosbags: the topics, their types, and messages that agree with the CSV."""

from __future__ import annotations

import csv

import numpy as np
import pytest
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore

from drina.trajectory.rosbag import TOPICS


def _messages(path):  # noqa: ANN001, ANN202
    store = get_typestore(Stores.ROS2_HUMBLE)
    out: dict[str, list] = {}
    with Reader(path) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        for conn, stamp, raw in reader.messages():
            out.setdefault(conn.topic, []).append((stamp, store.deserialize_cdr(raw, conn.msgtype)))
    return types, out


def test_bag_topics_and_messages(exported, case1) -> None:  # noqa: ANN001
    plan, problem = case1
    n = plan.robot.modules
    types, msgs = _messages(exported["mcap"])
    assert types == TOPICS
    with open(exported["csv"], newline="") as f:
        r = csv.reader(f)
        header = next(r)
        rows = np.array([[float(v) for v in row] for row in r])
    col = {name: rows[:, k] for k, name in enumerate(header)}
    samples = len(rows)
    assert [len(msgs[t]) for t in ("/map", "/drina/path", "/drina/modules", "/joint_states", "/tf")] == \
        [1, 1, samples, samples, samples]
    grid = msgs["/map"][0][1]
    w = problem.world
    assert grid.info.resolution == pytest.approx(w.resolution / 100)
    assert (grid.info.width, grid.info.height) == (round(w.width / w.resolution), round(w.height / w.resolution))
    assert 0 < np.count_nonzero(grid.data == 100) < grid.data.size
    path = msgs["/drina/path"][0][1]
    assert len(path.poses) == samples
    assert path.poses[-1].pose.position.x == pytest.approx(plan.xs[-1] / 100)
    stamps = np.array([s for s, _ in msgs["/joint_states"]]) / 1e9
    np.testing.assert_allclose(stamps, col["t"], atol=1e-6)
    k = samples // 2
    js = msgs["/joint_states"][k][1]
    assert js.name == [f"hinge_{j}" for j in range(2, n + 1)]
    np.testing.assert_allclose(js.position, np.radians([col[f"q{j}"][k] for j in range(2, n + 1)]), atol=1e-6)
    tf = msgs["/tf"][k][1].transforms
    assert [t.child_frame_id for t in tf] == [f"module_{i}" for i in range(1, n + 1)]
    assert all(t.header.frame_id == "map" for t in tf)
    for i, t in enumerate(tf, start=1):
        assert t.transform.translation.x == pytest.approx(col[f"m{i}_x"][k] / 100, abs=1e-8)
        assert t.transform.translation.y == pytest.approx(col[f"m{i}_y"][k] / 100, abs=1e-8)
        yaw = 2 * np.arctan2(t.transform.rotation.z, t.transform.rotation.w)
        assert np.cos(yaw - np.radians(col[f"m{i}_yaw"][k])) == pytest.approx(1.0)
    poses = msgs["/drina/modules"][k][1].poses
    assert len(poses) == n and poses[0].position.x == pytest.approx(col["m1_x"][k] / 100, abs=1e-8)


def test_occupancy_grid_rows_start_at_the_bottom() -> None:
    from shapely.geometry import box

    from drina.trajectory.rosbag import occupancy
    from drina.world.map import Map

    data, width, height = occupancy(Map(10.0, 6.0, (box(0, 0, 2, 3), box(8, 5, 10, 6)), resolution=1.0))
    assert (width, height) == (10, 6)
    grid = data.reshape(height, width)
    assert grid[:3, :2].tolist() == [[100, 100]] * 3  # lower-left obstacle: the first rows
    assert grid[5, 8:].tolist() == [100, 100]  # upper-right obstacle: the last row
    assert np.count_nonzero(grid) == 8
