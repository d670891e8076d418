"""The interactive viewer: one self-contained HTML file (no network, no external script) that plays a plan.

What the page holds (a JSON object in ``<script id="plan-data">``):

- ``robot``: modules, side, the kind of each module (``adjacent``/``diagonal``)
  and the link lengths, enough to run the forward kinematics in the page;
- ``states``: ``count`` and, base64 of little-endian float32 arrays, ``xyq``
  (``count x (2 + n)``: x, y, q1..qn per state), ``travel`` and ``paper_g``
  (the costs so far, per state, computed by drina).  About ``4 (n + 4)`` bytes
  a state before base64, so 50,000 states of a four-module robot are 2.1 MB;
  module squares are computed in the page, only for the frame drawn;
- ``map``: size, inflation, the raw obstacles and the inflated region as
  polygon rings; ``poses``: the start and goals asked for, as module squares;
- ``segments``, ``waypoints``, ``title``, ``subtitle``, colours;
- for a run of ``drina simulate`` (:mod:`drina.viz.run_overlay`), ``run``: its
  unknown obstacles (rings, and the state at which each was sensed, -1 for
  never), its moving obstacles (the first place's ring, and per state the
  offset from it, base64 float32), the states at which it replanned and its
  events; and ``times``, each state's time, so that it plays in real time.

The page draws the map, the poses and the full traces once into an off-screen
canvas; each frame copies it and draws the robot and the traces so far
(through at most about 4,000 points a module), so playback and the slider stay
smooth for plans of tens of thousands of states.
"""

from __future__ import annotations

import base64
import html
import json
from pathlib import Path
from typing import Any

import numpy as np
import shapely

from drina.plan import Plan
from drina.problem import Problem
from drina.robot import DIAGONAL
from drina.viz.run_overlay import MOVING_COLOUR, REPLAN_COLOUR, run_overlay
from drina.viz.scene import (
    INFLATION_COLOUR,
    MODULE_COLOURS,
    OBSTACLE_COLOUR,
    Scene,
    as_plan,
    ensure_not_input,
    ensure_parent,
    inflated_region,
    make_scene,
    suffix_of,
    trajectory_scene,
)
from drina.viz.viewer_page import PAGE

#: Samples per second of a trajectory in the viewer.
TRAJECTORY_RATE = 20.0


def _f32(a: np.ndarray) -> str:
    return base64.b64encode(np.ascontiguousarray(a, dtype="<f4").tobytes()).decode("ascii")


def _rings(geom: shapely.Geometry, digits: int = 3) -> list[list[list[list[float]]]]:
    """Each polygon of ``geom`` as its rings (exterior first), each a list of [x, y]."""
    out = []
    for poly in shapely.get_parts(geom):
        if poly.geom_type == "MultiPolygon":
            out.extend(_rings(poly, digits))
            continue
        if poly.geom_type != "Polygon" or poly.is_empty:
            continue
        rings = [poly.exterior, *poly.interiors]
        out.append([np.round(np.asarray(r.coords, dtype=float), digits).tolist() for r in rings])
    return out


def viewer_data(scene: Scene, times: np.ndarray | None = None) -> dict[str, Any]:
    """Everything the page needs, as a JSON-ready dict (see the module's doc); ``times``: each state's seconds."""
    plan = scene.plan
    robot = plan.robot
    n = robot.modules
    xyq = np.column_stack((plan.xs, plan.ys, plan.qs)) if len(plan) else np.zeros((0, n + 2))
    title_lines = scene.title().split("\n")
    data: dict[str, Any] = {
        "format": "drina-viewer/1",
        "title": title_lines[0],
        "subtitle": title_lines[1] if len(title_lines) > 1 else "",
        "warning": scene.note,
        "status": plan.status,
        "message": plan.message,
        "robot": {
            "modules": n,
            "side": robot.side,
            "kinds": [("diagonal" if k == DIAGONAL else "adjacent") for k in robot.module_kinds()],
            "links": list(robot.link_lengths()),
        },
        "states": {
            "count": len(plan),
            "xyq": _f32(xyq),
            "travel": _f32(scene.travel_so_far),
            "paper_g": _f32(scene.paper_g_so_far),
        },
        "segments": [{"goal": g, "first": a, "last": b} for g, a, b in plan.segments],
        "waypoints": scene.waypoint_states(),
        "poses": [{"label": label, "corners": np.round(c, 4).reshape(-1).tolist()} for label, c in scene.asked_poses()],
        "bounds": list(scene.bounds(margin=0.015 * max(_span(scene), 1e-9))),
        "colours": list(MODULE_COLOURS),
        "style": {"obstacle": OBSTACLE_COLOUR, "inflation": INFLATION_COLOUR, "moving": MOVING_COLOUR,
                  "replan": REPLAN_COLOUR},
        "map": None,
    }
    overlay = run_overlay(plan, scene.problem) if times is None else None
    if overlay is not None:  # a drina simulate run: what it knew when, and its own clock
        times = overlay.times
        data["run"] = {
            "unknown": [{"rings": _rings(p), "sensed": k} for p, k in zip(overlay.unknown, overlay.sensed_at, strict=True)],
            "moving": [{"ring": np.round(np.asarray(pl[0].exterior.coords), 3).tolist() if pl else [],
                        "offsets": _f32(_offsets(pl)), "sensed": k}
                       for pl, k in zip(overlay.places, overlay.moving_sensed_at, strict=True)],
            "replans": overlay.replans,
            "events": [{"state": st, "message": m} for st, m in overlay.events],
        }
    if times is not None:
        data["times"] = np.round(np.asarray(times, dtype=float), 4).tolist()
    w = scene.world
    if w is not None:
        raw = shapely.union_all(list(w.obstacles)).intersection(w.bounds) if w.obstacles else shapely.GeometryCollection()
        data["map"] = {
            "width": w.width,
            "height": w.height,
            "inflation": w.inflation,
            "obstacles": _rings(raw),
            "inflated": _rings(inflated_region(w)),
        }
    return data


def _offsets(places: list) -> np.ndarray:
    """How far each place of a moving obstacle lies from its first (one ``[dx, dy]`` per state)."""
    if not places:
        return np.zeros((0, 2))
    first = np.asarray(places[0].exterior.coords[0])
    return np.asarray([np.asarray(p.exterior.coords[0]) - first for p in places])


def _span(scene: Scene) -> float:
    xmin, xmax, ymin, ymax = scene.bounds()
    return max(xmax - xmin, ymax - ymin)


def render_page(scene: Scene, times: np.ndarray | None = None) -> str:
    """The viewer's HTML text."""
    from drina import __version__

    data = json.dumps(viewer_data(scene, times), separators=(",", ":"), allow_nan=False)
    # no "<", ">" or "&" in the script element at all: the HTML parser cannot see a tag or comment in it
    data = data.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")
    title = f"drina viewer: {scene.plan.scenario or 'plan'} ({scene.plan.status})"
    return (PAGE.replace("__TITLE__", html.escape(title)).replace("__VERSION__", html.escape(__version__))
            .replace("__DATA__", data))


def write_viewer(plan: Plan | str | Path, path: str | Path, *, problem: str | Path | Problem | None = None,
                 trajectory: bool = False, rate: float = TRAJECTORY_RATE, max_memory_gb: float | None = None) -> Path:
    """Write the viewer of ``plan`` (a Plan or a plan file) to ``path`` (``.html``); the map is found as for plots.

    With ``trajectory`` the page shows the smoothed, timed trajectory of
    ``drina export`` sampled ``rate`` times a second, and plays it against
    the clock (in real time, or a multiple of it), with its time in seconds.
    """
    from drina.io_safety import write_text_atomic

    plan_obj, plan_file = as_plan(plan, max_memory_gb=max_memory_gb)
    out = ensure_parent(path, inputs=[plan_file])
    suffix_of(out, ("html", "htm"), "viewer")
    scene = make_scene(plan_obj, problem, plan_file=plan_file)
    ensure_not_input(out, scene)
    times = None
    if trajectory:
        scene, times, _ = trajectory_scene(scene, rate)
    write_text_atomic(out, render_page(scene, times))
    return out
