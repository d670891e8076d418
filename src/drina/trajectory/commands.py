"""``drina export PLAN -o FILE``: a plan's smoothed, timed trajectory as CSV, JSON or a ROS 2 bag (MCAP).

The format is chosen by the output's suffix (``.csv``, ``.json``, ``.mcap``).
The map and the drives' limits come from the plan's scenario, found as
:mod:`drina.viz.scene` finds it (``--scenario`` names it explicitly).  Exit
codes: 0 written; 2 bad input (a missing or malformed plan file, an unknown
suffix, a scenario that cannot be found, invalid limits, a plan that is not
``solved`` without ``--partial``), with one line on stderr.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from drina.cli import positive_float, register_command
from drina.errors import InputError

SUFFIXES = (".csv", ".json", ".mcap")


def _arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("plan", type=Path, help="plan file (JSON, format drina-plan/1)")
    p.add_argument("-o", "--output", type=Path, required=True,
                   help="file to write: TRAJ.csv, TRAJ.json (drina-trajectory/1) or RUN.mcap (a ROS 2 bag)")
    p.add_argument("--scenario", help="scenario file or shipped scenario name with the map and the limits "
                                      "(default: the one the plan file names)")
    p.add_argument("--rate", type=positive_float, default=None, help="samples per second (default 20)")
    p.add_argument("--partial", action="store_true",
                   help="export the states of a plan that is not solved (or has a partial leg) too")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")


def _partial_leg(stats: dict) -> str:
    for seg in stats.get("segments", []) if isinstance(stats.get("segments"), list) else []:
        if isinstance(seg, dict) and seg.get("status", "solved") != "solved":
            return f"leg to goal {seg.get('goal')} is {seg.get('status')!r}"
    return ""


def run_export(args: argparse.Namespace) -> int:
    from drina.plan import Plan
    from drina.trajectory.model import DEFAULT_RATE, make_trajectory
    from drina.viz.scene import find_problem

    out: Path = args.output
    suffix = out.suffix.lower()
    if suffix not in SUFFIXES:
        raise InputError(f"unknown output format {out.suffix or '(no suffix)'!r}: use .csv, .json or .mcap",
                         field="--output", file=str(out))
    plan = Plan.load(args.plan)
    if out.resolve() == args.plan.resolve():
        raise InputError("the output would overwrite the plan file", field="--output", file=str(out))
    why = "" if plan.solved else f"the plan is {plan.status!r}, not 'solved'"
    why = why or _partial_leg(plan.stats)
    if why and not args.partial:
        raise InputError(f"{why}; give --partial to export it anyway", field="status", file=str(args.plan))
    if not len(plan):
        raise InputError("the plan holds no states: there is nothing to export", field="states", file=str(args.plan))
    problem, note = find_problem(plan, args.scenario, plan_file=args.plan)
    if problem is None:
        reason = note.split("; drawing")[0]
        raise InputError(f"cannot smooth or time the plan without its map: {reason}; give --scenario FILE_OR_NAME",
                         file=str(args.plan))
    traj = make_trajectory(plan, problem, rate=args.rate or DEFAULT_RATE)
    if suffix == ".csv":
        from drina.trajectory.tables import write_csv

        write_csv(traj, out)
    elif suffix == ".json":
        from drina.trajectory.tables import write_json

        write_json(traj, out, scenario=plan.scenario, source=problem.source, plan_file=str(args.plan))
    else:
        from drina.trajectory.rosbag import write_bag

        write_bag(traj, problem.world, out)
    if not args.quiet:
        s = traj.summary
        print(f"wrote {out} ({len(traj)} samples, {traj.duration:.2f} s; module travel "
              f"{s['module_travel']['plan']:.1f} -> {s['module_travel']['smoothed']:.1f}, hinge reversals "
              f"{s['hinge_reversals']['plan']} -> {s['hinge_reversals']['smoothed']})")
    return 0


register_command("export", "write a plan's smoothed, timed trajectory (CSV, JSON, ROS 2 bag)", _arguments, run_export)
