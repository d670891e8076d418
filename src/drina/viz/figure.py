"""The still figure of a plan: map, inflation, footprints along the way, module traces, start and goals.

Which footprints are drawn: every waypoint (the start and each goal reached),
and in between one footprint each time the modules have moved, on average,
``spacing`` cm since the last one drawn (module travel divided by the number of
modules, so that turning in place counts too).  By default the spacing is the
larger of 1.5 module sides and a twelfth of the whole way, which keeps about 12
footprints or fewer in a figure, however long the plan.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from drina.io_safety import atomic_path
from drina.plan import Plan
from drina.problem import Problem
from drina.viz import draw
from drina.viz.scene import Scene, as_plan, check_pixels, ensure_not_input, ensure_parent, make_scene, suffix_of

FIGURE_FORMATS = ("png", "svg", "pdf")


def footprint_states(scene: Scene, spacing: float | None = None) -> list[int]:
    """Indices of the intermediate states to draw as footprints (waypoints excluded)."""
    t = scene.n_states
    if t < 3:
        return []
    per_module = scene.travel_so_far / scene.plan.robot.modules
    total = float(per_module[-1])
    if spacing is None:
        spacing = max(1.5 * scene.plan.robot.side, total / 12.0)
    if spacing <= 0 or total <= 0:
        return []
    waypoints = set(scene.waypoint_states())
    chosen: list[int] = []
    last = 0.0
    for i in range(1, t - 1):
        if per_module[i] - last >= spacing:
            last = float(per_module[i])
            if i not in waypoints:
                chosen.append(i)
        if i in waypoints:
            last = float(per_module[i])
    # do not crowd a waypoint: drop a footprint closer than half a spacing to the next waypoint
    wps = sorted(waypoints)
    out = []
    for i in chosen:
        nxt = min((w for w in wps if w > i), default=t - 1)
        if per_module[nxt] - per_module[i] >= 0.5 * spacing:
            out.append(i)
    return out


def make_figure(scene: Scene, *, spacing: float | None = None, width: float = 8.0, dpi: float = 150) -> Any:
    """A matplotlib Figure of the scene (see the module's doc for the footprints shown)."""
    from matplotlib.figure import Figure

    plan = scene.plan
    n = plan.robot.modules
    fig = Figure(figsize=draw.figure_size(scene, width), dpi=dpi, layout="constrained")
    ax = fig.add_subplot()
    draw.frame_axes(ax, scene)
    if scene.world is not None:
        draw.draw_map(ax, scene.world)
    if scene.n_states:
        steps = footprint_states(scene, spacing)
        if steps:
            ax.add_collection(draw.robot_collection(scene.corners[steps], alpha=0.07, lw=0.8, zorder=2.0))
        draw.trace_lines(ax, scene.centres)
        for s in scene.waypoint_states():
            ax.add_collection(draw.robot_collection(scene.corners[s], alpha=0.6, edge="black", lw=1.1, zorder=5.0))
        draw.number_modules(ax, scene.corners[0])
    asked = scene.asked_poses()
    for label, corners in asked:
        if not scene.n_states:  # nothing planned: show what was asked for
            ax.add_collection(draw.robot_collection(corners, alpha=0.35, edge="black", lw=1.0, zorder=5.0))
        ax.add_collection(
            draw.robot_collection(corners, alpha=0.0, edge="black", lw=1.0, linestyle=(0, (3, 2)), fill=False, zorder=5.5)
        )
        draw.label_pose(ax, corners, label)
    fig.suptitle(scene.title(), fontsize=10)
    handles = draw.module_legend_handles(n) + draw.map_legend_handles(scene.world)
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    if scene.n_states:
        handles.append(Patch(facecolor="#999999", alpha=0.35, edgecolor="#666666", lw=0.7, label="footprint on the way"))
        handles.append(Line2D([], [], color="#555555", lw=1.3, label="module centre traces"))
    handles.append(Patch(facecolor="none", edgecolor="black", lw=1.0, linestyle=(0, (3, 2)), label="start / goal pose"))
    fig.legend(handles=handles, loc="outside lower center", ncol=min(len(handles), 5), fontsize=7.5, frameon=False,
              handlelength=1.6, columnspacing=1.2)
    return fig


def plot_plan(
    plan: Plan | str | Path,
    path: str | Path,
    *,
    problem: str | Path | Problem | None = None,
    spacing: float | None = None,
    width: float = 8.0,
    dpi: float = 150,
    max_memory_gb: float | None = None,
) -> Path:
    """Draw ``plan`` (a Plan or a plan file) into ``path``; the format follows the suffix (png, svg, pdf).

    ``problem`` is the scenario (file, shipped name or Problem) whose map to draw;
    by default it is found from the plan (see :mod:`drina.viz.scene`).
    ``spacing``: average module travel (cm) between two footprints drawn.
    """
    plan_obj, plan_file = as_plan(plan, max_memory_gb=max_memory_gb)
    out = ensure_parent(path, inputs=[plan_file])
    fmt = suffix_of(out, FIGURE_FORMATS, "figure")
    scene = make_scene(plan_obj, problem, plan_file=plan_file)
    ensure_not_input(out, scene)
    w_in, h_in = draw.figure_size(scene, width)
    check_pixels(w_in * dpi, h_in * dpi, file=out, field="--width x --dpi", max_memory_gb=max_memory_gb)
    fig = make_figure(scene, spacing=spacing, width=width, dpi=dpi)
    meta = {"png": {"Software": "drina"}, "svg": {"Creator": "drina"}, "pdf": {"Creator": "drina"}}[fmt]
    with atomic_path(out) as tmp:
        fig.savefig(tmp, format=fmt, dpi=dpi, metadata=meta)
    return out
