"""``drina simulate SCENARIO -o RUN.plan.json``: drive a mission among unknown and moving obstacles (see
docs/simulate.md).

Exit codes: 0 every goal reached; 1 the run stopped (no path remains, or a
planning call reached its limit), the plan file holding what was driven; 2 bad
input, with one line on stderr naming the file and the field; no file is
written then.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from drina.cli import EXIT_NOT_SOLVED, EXIT_SOLVED, positive_float, register_command


def _arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", help="scenario YAML file, or the name of a shipped scenario")
    p.add_argument("-o", "--output", type=Path, required=True, help="plan file of the states driven (drina-plan/1)")
    p.add_argument("--time-limit", type=positive_float,
                   help="seconds for each planning call (default: the scenario's planner.time_limit)")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")


def _printer(quiet: bool) -> Any:
    if quiet:
        return None

    def show(e: dict) -> None:
        print(f"t = {e['t']:7.2f} s  {e['message']}", file=sys.stderr)

    return show


def run(args: argparse.Namespace) -> int:
    from drina.errors import InputError
    from drina.io_safety import check_output
    from drina.scenario import TIME_LIMIT, load_scenario
    from drina.simulate.drive import simulate

    problem = load_scenario(args.scenario)
    if args.time_limit is not None and not TIME_LIMIT[0] < args.time_limit <= TIME_LIMIT[1]:
        raise InputError(f"must be in (0, {TIME_LIMIT[1]:g}], got {args.time_limit:g}", field="--time-limit")
    out = check_output(args.output, inputs=problem.inputs)
    if (problem.options.get("engine") or "fast") == "fast" and not args.quiet:
        from drina.progress import compiling_notice
        from drina.search.fast import warm_up

        with compiling_notice(sys.stderr):
            warm_up()
    result = simulate(problem, time_limit=args.time_limit, on_event=_printer(args.quiet))
    result.save(out)
    if not args.quiet:
        s = result.stats
        line = f"{problem.name}: {result.status}"
        if result.message:
            line += f" ({result.message})"
        print(f"{line}, {len(result)} states driven in {s['sim_time_s']:.1f} s, {s['replans']} replans -> {out}")
    return EXIT_SOLVED if result.solved else EXIT_NOT_SOLVED


register_command("simulate", "drive a scenario's mission, sensing unknown and moving obstacles and replanning",
                 _arguments, run)
