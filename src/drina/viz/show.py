"""``drina show SCENARIO -o map.png``: draw a scenario before any planning.

The picture shows what the planner will be given: the map (raw obstacles, the
inflation band, the walls), the start and each goal pose as the robot's
footprint, and in the title the map's size, grid, inflation and, for each pose
that the planner would refuse, why (a collision, a pose off the lattice), so
that a map read the wrong way round, or a goal in a wall, is seen at once.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from drina.cli import positive_float, register_command
from drina.io_safety import atomic_path
from drina.plan import Plan
from drina.problem import Problem
from drina.scenario import load_scenario, scenario_path
from drina.viz import draw
from drina.viz.figure import FIGURE_FORMATS, make_figure
from drina.viz.scene import Scene, check_pixels, ensure_parent, suffix_of
from drina.world.collision import CollisionChecker, explain_state


def pose_problems(problem: Problem) -> list[str]:
    """Why the planner would refuse each pose (``"start: ..."``, ``"goal 2: ..."``), or ``[]``."""
    checker = CollisionChecker(problem.robot, problem.world)
    many = len(problem.goals) > 1
    poses = [("start", problem.start)] + [(f"goal {i + 1}" if many else "goal", g) for i, g in enumerate(problem.goals)]
    out = []
    for label, pose in poses:
        why = explain_state(checker, pose.x, pose.y, np.asarray(pose.q, dtype=float))
        if why:
            out.append(f"{label} {why}")
    return out


def scenario_title(problem: Problem) -> str:
    """The figure's title: name, then the map's figures and any pose the planner would refuse."""
    w = problem.world
    parts = [f"{w.width:g} x {w.height:g} cm", f"grid {w.resolution:g} cm", f"inflation {w.inflation:g} cm",
             f"{len(w.obstacles)} obstacles"]
    if w.raster:
        parts.append(f"{100 * w.raster_occupied:.0f} % of {w.raster} is obstacle")
    lines = [f"{problem.name}: scenario (not planned)", ", ".join(parts)]
    lines += pose_problems(problem)[:3]
    return "\n".join(lines)


def show_scenario(scenario: str | Path | Problem, path: str | Path, *, width: float = 8.0, dpi: float = 150,
                  max_memory_gb: float | None = None) -> Path:
    """Draw ``scenario`` (a file, a shipped name or a Problem) into ``path`` (PNG, SVG or PDF by its suffix)."""
    problem = scenario if isinstance(scenario, Problem) else load_scenario(scenario)
    out = ensure_parent(path, inputs=list(problem.inputs) or [problem.source])
    fmt = suffix_of(out, FIGURE_FORMATS, "figure")
    empty = Plan(problem.name, "", problem.robot, np.zeros(0), np.zeros(0), np.zeros((0, problem.robot.modules)),
                 problem=problem)
    scene = Scene(empty, problem)
    w_in, h_in = draw.figure_size(scene, width)
    check_pixels(w_in * dpi, h_in * dpi, file=out, field="--width x --dpi", max_memory_gb=max_memory_gb)
    fig = make_figure(scene, width=width, dpi=dpi)
    fig.suptitle(scenario_title(problem), fontsize=9)
    with atomic_path(out) as tmp:
        fig.savefig(tmp, format=fmt, dpi=dpi, metadata={"png": {"Software": "drina"}}.get(fmt, {"Creator": "drina"}))
    return out


def _arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", help="scenario file (YAML) or the name of a shipped scenario")
    p.add_argument("-o", "--output", type=Path, help="file to write, PNG, SVG or PDF by its suffix "
                                                     "(default: STEM.map.png in the current folder)")
    p.add_argument("--width", type=positive_float, default=8.0, help="figure width in inches (default 8)")
    p.add_argument("--dpi", type=positive_float, default=150.0, help="pixels per inch of a PNG (default 150)")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")


def run_show(args: argparse.Namespace) -> int:
    out = args.output if args.output is not None else Path(scenario_path(args.scenario).stem + ".map.png")
    problem = load_scenario(args.scenario)
    written = show_scenario(problem, out, width=args.width, dpi=args.dpi)
    if not args.quiet:
        refused = pose_problems(problem)
        print(f"wrote {written}" + (f" ({'; '.join(refused)})" if refused else ""))
    return 0


register_command("show", "draw a scenario (map, inflation, start and goals) before planning", _arguments, run_show)
