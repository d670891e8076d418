"""Pictures of a drina simulate run: unknown obstacles faded until sensed, moving obstacles moving, replans marked."""

from __future__ import annotations

import json

import numpy as np
import pytest

import drina
from drina.simulate.drive import simulate
from drina.viz.animation import render_frames
from drina.viz.run_overlay import MOVING_COLOUR, run_overlay
from drina.viz.scene import OBSTACLE_COLOUR, make_scene
from drina.viz.viewer import render_page, viewer_data
from tests.simulate.conftest import scenario, write

WALL = [[80, 0], [90, 0], [90, 50], [80, 50]]
SHUTTLE = {"polygon": [[100, 60], [110, 60], [110, 70], [100, 70]], "velocity": [0, -3]}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    path = write(tmp_path_factory.mktemp("run"), scenario(unknown_obstacles=[WALL], moving_obstacles=[SHUTTLE],
                                                          sensor={"range": 30}))
    problem = drina.load_scenario(path)
    plan = simulate(problem)
    assert plan.solved and plan.stats["replans"] >= 1
    return plan, problem


def _pixels(frame: np.ndarray, hex_colour: str, alpha: float = 1.0, tol: float = 10.0) -> np.ndarray:
    want = alpha * np.array([int(hex_colour[i:i + 2], 16) for i in (1, 3, 5)]) + (1 - alpha) * 255
    ys, xs = np.nonzero(np.abs(frame.astype(float) - want).max(axis=-1) <= tol)
    return np.column_stack((xs, ys))


def test_the_overlay_says_what_was_known_when(run):
    plan, problem = run
    o = run_overlay(plan, problem)
    sensed = [e["state"] for e in plan.stats["events"] if e["event"] == "sensed" and e["kind"] == "unknown"]
    assert o.sensed_at == [sensed[0]] and 0 < sensed[0] < len(plan)
    assert not o.known(0, sensed[0] - 1) and o.known(0, sensed[0])
    assert o.replans and all(0 < r < len(plan) for r in o.replans)
    assert len(o.places[0]) == len(plan) and o.places[0][-1].centroid.y < o.places[0][0].centroid.y
    assert run_overlay(drina.plan(problem), problem) is None  # a plain plan is no run


def test_the_animation_fades_the_unknown_wall_until_it_is_sensed_and_moves_the_shuttle(run):
    plan, problem = run
    o = run_overlay(plan, problem)
    scene = make_scene(plan, problem)
    assert 0 < o.moving_sensed_at[0] < len(plan) - 1
    later = int(np.searchsorted(o.times, o.times[o.moving_sensed_at[0]] + 3.0))  # 9 cm further down
    states = np.array([0, o.sensed_at[0], o.moving_sensed_at[0], later])
    before, after, seen, last = list(render_frames(scene, states, width_px=600, overlay=o))
    # in the map's obstacle colour: the outer wall always, the hidden wall (10 x 50 cm, some 5000 pixels) once known
    assert len(_pixels(after, OBSTACLE_COLOUR, tol=4)) - len(_pixels(before, OBSTACLE_COLOUR, tol=4)) > 3000
    # the shuttle, drawn solid once sensed, lower 3 s later
    assert len(_pixels(before, MOVING_COLOUR, 0.9, 14)) < 20
    a, b = _pixels(seen, MOVING_COLOUR, 0.9, 14), _pixels(last, MOVING_COLOUR, 0.9, 14)
    assert len(a) > 50 and len(b) > 50
    assert b[:, 1].mean() - a[:, 1].mean() > 5  # lower on the map: further down the picture


def test_the_viewer_gets_the_run_and_its_clock(run, tmp_path):
    plan, problem = run
    data = viewer_data(make_scene(plan, problem))
    r = data["run"]
    assert r["unknown"][0]["sensed"] == run_overlay(plan, problem).sensed_at[0]
    assert r["replans"] == run_overlay(plan, problem).replans
    assert len(data["times"]) == len(plan) and data["times"] == sorted(data["times"])
    offsets = np.frombuffer(__import__("base64").b64decode(r["moving"][0]["offsets"]), dtype="<f4").reshape(-1, 2)
    assert offsets.shape == (len(plan), 2) and offsets[0].tolist() == [0, 0] and offsets[-1, 1] < 0
    page = render_page(make_scene(plan, problem))
    assert "drawRun" in page and json.dumps(r["replans"]) in page
