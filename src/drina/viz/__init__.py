"""Pictures of plans: still figures (PNG, SVG, PDF), animations (GIF, MP4) and a self-contained HTML viewer.

Each takes a :class:`~drina.plan.Plan` (or a plan file) and, optionally, the
scenario whose map to draw; see :mod:`drina.viz.scene` for how the map is found
when it is not given.  The same is reachable as ``Plan.plot``, ``Plan.animate``
and ``Plan.write_viewer`` and on the command line as ``drina plot``,
``drina animate`` and ``drina view``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from drina.viz.scene import VizWarning, find_problem, make_scene

__all__ = ["VizWarning", "animate_plan", "find_problem", "make_scene", "plot_plan", "write_viewer"]


def plot_plan(plan: Any, path: str | Path, **options: Any) -> Path:
    """Draw a plan into a PNG, SVG or PDF file (see :func:`drina.viz.figure.plot_plan`)."""
    from drina.viz.figure import plot_plan as _plot

    return _plot(plan, path, **options)


def animate_plan(plan: Any, path: str | Path, **options: Any) -> Path:
    """Write a GIF or MP4 of the plan (see :func:`drina.viz.animation.animate_plan`)."""
    from drina.viz.animation import animate_plan as _animate

    return _animate(plan, path, **options)


def write_viewer(plan: Any, path: str | Path, **options: Any) -> Path:
    """Write the interactive HTML viewer (see :func:`drina.viz.viewer.write_viewer`)."""
    from drina.viz.viewer import write_viewer as _write

    return _write(plan, path, **options)
