"""Matplotlib pieces shared by the figure and the animation: the map, robots, traces, labels."""

from __future__ import annotations

# Figures are made with matplotlib.figure.Figure and drawn by the Agg canvas directly:
# no pyplot, so drina never changes the user's backend nor opens a window.
from typing import Any

import matplotlib
import numpy as np
import shapely
from matplotlib.axes import Axes
from matplotlib.collections import PolyCollection
from matplotlib.patches import Patch, PathPatch, Rectangle
from matplotlib.path import Path as MplPath
from numpy.typing import NDArray

from drina.viz.scene import (
    INFLATION_COLOUR,
    OBSTACLE_COLOUR,
    Scene,
    inflated_region,
    module_colour,
)
from drina.world.map import Map


def geometry_path(geom: shapely.Geometry) -> MplPath | None:
    """A matplotlib path of the polygons in ``geom`` (holes included), or None if it has none."""
    verts: list[NDArray[np.float64]] = []
    codes: list[NDArray[np.uint8]] = []
    for poly in shapely.get_parts(geom):
        if poly.geom_type == "MultiPolygon" or poly.geom_type == "GeometryCollection":
            sub = geometry_path(poly)
            if sub is not None:
                verts.append(sub.vertices)
                codes.append(sub.codes)
            continue
        if poly.geom_type != "Polygon" or poly.is_empty:
            continue
        for ring in [poly.exterior, *poly.interiors]:
            xy = np.asarray(ring.coords, dtype=float)
            c = np.full(len(xy), MplPath.LINETO, dtype=np.uint8)
            c[0] = MplPath.MOVETO
            c[-1] = MplPath.CLOSEPOLY
            verts.append(xy)
            codes.append(c)
    if not verts:
        return None
    return MplPath(np.concatenate(verts), np.concatenate(codes))


def draw_map(ax: Axes, world: Map, *, zorder: float = 0.0) -> None:
    """The free space, the inflation band, the raw obstacles and the walls."""
    ax.add_patch(Rectangle((0, 0), world.width, world.height, facecolor="white", edgecolor="none", zorder=zorder))
    band = geometry_path(inflated_region(world))
    if band is not None:
        ax.add_patch(PathPatch(band, facecolor=INFLATION_COLOUR, edgecolor="none", zorder=zorder + 0.1))
    if world.obstacles:
        raw = geometry_path(shapely.union_all(list(world.obstacles)).intersection(world.bounds))
        if raw is not None:
            ax.add_patch(PathPatch(raw, facecolor=OBSTACLE_COLOUR, edgecolor="none", zorder=zorder + 0.2))
    ax.add_patch(
        Rectangle((0, 0), world.width, world.height, facecolor="none", edgecolor=OBSTACLE_COLOUR, lw=2.5,
                  zorder=zorder + 0.3, clip_on=False)
    )


def map_legend_handles(world: Map | None) -> list[Patch]:
    if world is None:
        return []
    return [
        Patch(facecolor=OBSTACLE_COLOUR, edgecolor="none", label="obstacle"),
        Patch(facecolor=INFLATION_COLOUR, edgecolor="none", label=f"inflation ({world.inflation:g} cm)"),
    ]


def module_legend_handles(n: int) -> list[Patch]:
    return [Patch(facecolor=module_colour(i), edgecolor="black", lw=0.5, label=f"module {i + 1}") for i in range(n)]


def robot_collection(
    corners: NDArray[np.float64],
    *,
    alpha: float,
    edge: str | None = None,
    lw: float = 0.8,
    linestyle: str = "solid",
    zorder: float = 3.0,
    fill: bool = True,
    edge_alpha: float = 0.8,
) -> PolyCollection:
    """The modules of one or more states as coloured squares: ``corners`` is ``(..., n, 4, 2)``."""
    c = np.asarray(corners, dtype=float)
    n = c.shape[-3]
    squares = c.reshape(-1, 4, 2)
    colours = [module_colour(i % n) for i in range(len(squares))]
    faces = [matplotlib.colors.to_rgba(col, alpha if fill else 0.0) for col in colours]
    edges = [edge] * len(squares) if edge else [matplotlib.colors.to_rgba(col, edge_alpha) for col in colours]
    return PolyCollection(squares, facecolors=faces, edgecolors=edges, linewidths=lw, linestyles=linestyle,
                          zorder=zorder, joinstyle="miter")


def label_pose(ax: Axes, corners: NDArray[np.float64], text: str, *, zorder: float = 6.0, fontsize: float = 8.0) -> Any:
    """A short label just above a robot footprint (returns the annotation)."""
    pts = corners.reshape(-1, 2)
    x = float(pts[:, 0].mean())
    y = float(pts[:, 1].max())
    return ax.annotate(text, (x, y), xytext=(0, 3), textcoords="offset points", ha="center", va="bottom", fontsize=fontsize,
                fontweight="bold", zorder=zorder,
                bbox={"boxstyle": "round,pad=0.15", "facecolor": "white", "edgecolor": "none", "alpha": 0.8})


def number_modules(ax: Axes, corners: NDArray[np.float64], *, zorder: float = 6.5, fontsize: float = 6.5) -> None:
    """Write each module's number (1..n) in its square (dark on a white halo, readable over anything)."""
    from matplotlib import patheffects

    halo = [patheffects.withStroke(linewidth=2.2, foreground="white")]
    for i, sq in enumerate(corners):
        cx, cy = sq.mean(axis=0)
        ax.text(cx, cy, str(i + 1), ha="center", va="center", fontsize=fontsize, color="black", fontweight="bold",
                zorder=zorder, path_effects=halo)


def trace_lines(ax: Axes, centres: NDArray[np.float64], *, lw: float = 1.4, alpha: float = 1.0, zorder: float = 5.2,
                halo: bool = True) -> list:
    """Each module's centre path, in its colour, with a thin white halo: ``centres`` is ``(T, n, 2)``."""
    from matplotlib import patheffects

    effects = [patheffects.withStroke(linewidth=lw + 1.6, foreground="white", alpha=0.85)] if halo else []
    lines = []
    for i in range(centres.shape[1]):
        (ln,) = ax.plot(centres[:, i, 0], centres[:, i, 1], color=module_colour(i), lw=lw, alpha=alpha, zorder=zorder,
                        solid_capstyle="round", solid_joinstyle="round", path_effects=effects)
        lines.append(ln)
    return lines


def frame_axes(ax: Axes, scene: Scene, *, margin: float | None = None) -> None:
    """Limits, equal aspect, cm labels and a light grid."""
    xmin, xmax, ymin, ymax = scene.bounds()
    m = margin if margin is not None else 0.015 * max(xmax - xmin, ymax - ymin)
    ax.set_xlim(xmin - m, xmax + m)
    ax.set_ylim(ymin - m, ymax + m)
    ax.set_aspect("equal")
    ax.set_xlabel("x (cm)")
    ax.set_ylabel("y (cm)")
    ax.grid(True, color="#000000", alpha=0.08, lw=0.5, zorder=0.5)
    ax.set_axisbelow(True)
    ax.set_facecolor("#f4f4f4" if scene.world is not None else "white")


def figure_size(scene: Scene, width: float = 8.0, extra_height: float = 1.6) -> tuple[float, float]:
    """Inches for a figure whose plot area has the map's aspect, plus room for title and legend."""
    xmin, xmax, ymin, ymax = scene.bounds()
    aspect = (ymax - ymin) / max(xmax - xmin, 1e-9)
    plot_w = width - 1.0
    h = min(max(plot_w * aspect, 2.0), 12.0) + extra_height
    return width, h


def surprise_patches(ax: Axes, overlay: Any) -> list[PathPatch]:
    """Patches of a simulated run's unknown obstacles, then its moving ones (placed by :func:`update_surprises`)."""
    from drina.viz.run_overlay import MOVING_COLOUR

    out = []
    for poly in overlay.unknown:
        out.append(ax.add_patch(PathPatch(geometry_path(poly), facecolor=OBSTACLE_COLOUR, edgecolor=OBSTACLE_COLOUR,
                                          hatch="//", lw=0.8, zorder=1.5)))
    for places in overlay.places:
        first = places[0] if places else shapely.Polygon([(0, 0), (1, 0), (1, 1)])
        out.append(ax.add_patch(PathPatch(geometry_path(first), facecolor=MOVING_COLOUR, edgecolor="black", lw=0.8,
                                          zorder=5.5)))
    return out


def update_surprises(patches: list[PathPatch], overlay: Any, state: int) -> None:
    """Unknown obstacles faded until sensed; moving obstacles where they were at ``state``'s time."""
    from drina.viz.run_overlay import UNSENSED_ALPHA

    k = len(overlay.unknown)
    for i, patch in enumerate(patches[:k]):
        known = overlay.known(i, state)
        patch.set_alpha(1.0 if known else UNSENSED_ALPHA)
        patch.set_hatch(None if known else "//")
    for m, patch in enumerate(patches[k:]):
        places = overlay.places[m]
        if places:
            patch.set_path(geometry_path(places[min(state, len(places) - 1)]))
        known = 0 <= overlay.moving_sensed_at[m] <= state
        patch.set_alpha(0.9 if known else UNSENSED_ALPHA + 0.2)


def replan_marks(ax: Axes, points: NDArray[np.float64]) -> None:
    """Where the robot replanned: red crosses at module 1's centre."""
    from drina.viz.run_overlay import REPLAN_COLOUR

    if len(points):
        ax.scatter(points[:, 0], points[:, 1], marker="x", s=36, c=REPLAN_COLOUR, linewidths=1.6, zorder=6.2)
