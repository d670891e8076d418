"""``drina plot``, ``drina animate`` and ``drina view``: pictures of a plan file from the command line.

Each reads a plan file and finds its map as :mod:`drina.viz.scene` describes
(``--scenario`` names it explicitly).  Exit codes: 0 written; 2 bad input (a
missing or malformed plan file, an unknown output format, a missing video
encoder), with one line on stderr.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from collections.abc import Callable
from pathlib import Path

from drina.cli import non_negative_int, positive_float, positive_int, register_command
from drina.viz.scene import VizWarning


def _common(p: argparse.ArgumentParser, default_suffix: str, formats: str) -> None:
    p.add_argument("plan", type=Path, help="plan file (JSON, format drina-plan/1)")
    p.add_argument("-o", "--output", type=Path, help=f"file to write, {formats} (default: PLAN{default_suffix})")
    p.add_argument("--scenario", help="scenario file or shipped scenario name whose map to draw "
                                      "(default: the one the plan file names)")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    p.add_argument("--max-memory-gb", type=positive_float, default=None,
                   help="refuse a plan file or a picture whose estimated memory passes this (default 1.5)")


def _output(args: argparse.Namespace, suffix: str) -> Path:
    if args.output is not None:
        return args.output
    name = args.plan.name
    stem = name[: -len(".plan.json")] if name.endswith(".plan.json") else args.plan.stem
    return args.plan.with_name(stem + suffix)


def _run(args: argparse.Namespace, make: Callable[[], Path], what: Callable[[Path], str]) -> int:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", VizWarning)
        out = make()
    for w in caught:
        if issubclass(w.category, VizWarning):
            print(f"drina: warning: {w.message}", file=sys.stderr)
        else:
            warnings.showwarning(w.message, w.category, w.filename, w.lineno)
    if not args.quiet:
        print(what(out))
    return 0


def _plot_arguments(p: argparse.ArgumentParser) -> None:
    _common(p, ".png", "PNG, SVG or PDF by its suffix")
    p.add_argument("--spacing", type=positive_float, help="average module travel (cm) between footprints drawn "
                                                 "(default: 1.5 module sides, or a twelfth of the way if longer)")
    p.add_argument("--width", type=positive_float, default=8.0, help="figure width in inches (default 8)")
    p.add_argument("--dpi", type=positive_float, default=150.0, help="pixels per inch of a PNG (default 150)")


def run_plot(args: argparse.Namespace) -> int:
    from drina.viz.figure import plot_plan

    out = _output(args, ".png")
    return _run(
        args,
        lambda: plot_plan(args.plan, out, problem=args.scenario, spacing=args.spacing, width=args.width, dpi=args.dpi,
                          max_memory_gb=args.max_memory_gb),
        lambda o: f"wrote {o}",
    )


def _animate_arguments(p: argparse.ArgumentParser) -> None:
    _common(p, ".gif", "GIF, or MP4 with the video extra")
    p.add_argument("--fps", type=positive_float,
                   help="frames per second (default: about 8 s in all, 4 to 25 for GIF, 4 to 30 for MP4)")
    p.add_argument("--max-frames", type=non_negative_int, help="subsample longer plans to about this many frames, "
                                                  "waypoints kept; 0 = every state (default 300 GIF, 1800 MP4)")
    p.add_argument("--width", type=positive_int, default=800, help="width in pixels (default 800)")
    p.add_argument("--trajectory", action="store_true",
                   help="play the smoothed, timed trajectory (drina export's) in real time, with its time in seconds "
                        "(default fps 10 for GIF, 25 for MP4)")


def run_animate(args: argparse.Namespace) -> int:
    from drina.viz.animation import animate_plan

    out = _output(args, ".gif")
    frames = [0]

    def count(done: int, total: int) -> None:
        frames[0] = total

    return _run(
        args,
        lambda: animate_plan(args.plan, out, problem=args.scenario, fps=args.fps, max_frames=args.max_frames,
                             width=args.width, on_frame=count, trajectory=args.trajectory,
                             max_memory_gb=args.max_memory_gb),
        lambda o: f"wrote {o} ({frames[0]} frames)",
    )


def _view_arguments(p: argparse.ArgumentParser) -> None:
    _common(p, ".html", "a self-contained HTML file")
    p.add_argument("--trajectory", action="store_true",
                   help="show the smoothed, timed trajectory (drina export's) and play it in real time")


def run_view(args: argparse.Namespace) -> int:
    from drina.viz.viewer import write_viewer

    out = _output(args, ".html")
    return _run(args, lambda: write_viewer(args.plan, out, problem=args.scenario, trajectory=args.trajectory,
                                           max_memory_gb=args.max_memory_gb),
                lambda o: f"wrote {o} (open it in a web browser; it works offline)")


register_command("plot", "draw a plan file over its map (PNG, SVG, PDF)", _plot_arguments, run_plot)
register_command("animate", "animate a plan file (GIF, MP4)", _animate_arguments, run_animate)
register_command("view", "write an interactive HTML viewer of a plan file", _view_arguments, run_view)
