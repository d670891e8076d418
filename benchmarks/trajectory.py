"""Module travel and hinge reversals before and after smoothing: shipped scenarios, generated suites (docs/trajectory.md).

Usage (from the repository root):

    python benchmarks/trajectory.py [--only NAME_OR_FILE ...] [--validate] [--json out.json]
    python benchmarks/trajectory.py --only tests/search/scenarios/*.yaml --validate
    python benchmarks/trajectory.py --suite /tmp/gen-suite --validate --json suite.json

Each scenario is planned with its own settings (as ``drina plan FILE`` does,
default engine), then turned into a trajectory as ``drina export`` does
(smoothing, timing at the scenario's limits).  The table shows, for the
plan and for the smoothed motion, the module travel (cm) and the hinge
reversals (changes of turning direction, summed over q1..qn); the stops of
the smoothed motion (the ends, waypoints and corners it could not round);
the trajectory's duration; the largest module-centre and hinge
accelerations between its samples (as the tests measure them on the CSV);
and the seconds smoothing and timing took (this machine's, whatever else it
is doing).  With ``--validate`` every smoothed motion, written as a plan, is
also checked with :func:`drina.validate.validate_plan`.

``--suite DIR`` takes the scenarios of ``DIR/FAMILY/*.yaml`` (the folders
``drina generate --out DIR/FAMILY`` writes) and ends with one row per family:
the medians over its solved worlds.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import drina
from drina.trajectory.model import make_trajectory
from drina.trajectory.timing import centre_rates
from drina.validate import validate_plan


def sample_accelerations(robot, traj) -> tuple[float, float]:  # noqa: ANN001
    """Largest accelerations between consecutive samples: module centres (cm/s^2, whole vector) and hinges (deg/s^2)."""
    if len(traj) < 2:
        return 0.0, 0.0
    dt = np.diff(traj.t)[:, None]
    v = centre_rates(robot, traj.configs, traj.rates)  # (N, n, 2), map frame
    acc = np.linalg.norm(np.diff(v, axis=0), axis=-1) / dt
    hinge = np.abs(np.diff(traj.rates[:, 3:], axis=0)) / dt
    return float(acc.max(initial=0.0)), float(hinge.max(initial=0.0))


def measure(name: str, validate: bool) -> dict:
    """One scenario planned, smoothed and timed: its row (``status`` only when it is not solved)."""
    problem = drina.load_scenario(name)
    plan = drina.plan(problem)
    if not plan.solved:
        return {"scenario": name, "status": plan.status}
    t0 = time.perf_counter()
    traj = make_trajectory(plan, problem)
    elapsed = time.perf_counter() - t0
    acc, hacc = sample_accelerations(plan.robot, traj)
    row = {"scenario": name, "status": "solved", "states": len(plan), **traj.summary,
           "max_accel": acc, "max_hinge_accel": hacc, "seconds": elapsed}
    if validate:
        row["validate_plan"] = validate_plan(traj.path.to_plan(plan), problem)
    return row


def row_line(row: dict, validate: bool) -> str:
    if row["status"] != "solved":
        return f"| {row['scenario']} | {row['status']} | | | | | | | |" + (" |" if validate else "")
    s = row
    line = (f"| {s['scenario']} | {s['states']} | {s['module_travel']['plan']:.1f} -> {s['module_travel']['smoothed']:.1f} "
            f"| {s['hinge_reversals']['plan']} -> {s['hinge_reversals']['smoothed']} | {s['stops']} "
            f"| {s['duration_s']:.1f} | {s['max_accel']:.2f} | {s['max_hinge_accel']:.2f} | {s['seconds']:.1f} |")
    if validate:
        line += f" {'ok' if not s['validate_plan'] else s['validate_plan'][0]} |"
    return line


def family_table(rows: list[dict], families: dict[str, str], validate: bool) -> list[str]:
    """Per family: worlds, solved, medians of travel and reversals before and after, largest accelerations."""
    out = ["| family | worlds | solved | median module travel plan -> smoothed (cm) "
           "| median hinge reversals plan -> smoothed | max accel | max hinge accel |"
           + (" validate_plan ok |" if validate else ""),
           "|---|---|---|---|---|---|---|" + ("---|" if validate else "")]
    for fam in sorted(set(families.values())):
        mine = [r for r in rows if families[r["scenario"]] == fam]
        ok = [r for r in mine if r["status"] == "solved"]
        if not ok:
            out.append(f"| {fam} | {len(mine)} | 0 | | | | |" + (" |" if validate else ""))
            continue
        def med(key: str, when: str, ok: list[dict] = ok) -> float:
            return statistics.median(r[key][when] for r in ok)

        line = (f"| {fam} | {len(mine)} | {len(ok)} "
                f"| {med('module_travel', 'plan'):.1f} -> {med('module_travel', 'smoothed'):.1f} "
                f"| {med('hinge_reversals', 'plan'):g} -> {med('hinge_reversals', 'smoothed'):g} "
                f"| {max(r['max_accel'] for r in ok):.2f} | {max(r['max_hinge_accel'] for r in ok):.2f} |")
        if validate:
            line += f" {sum(not r['validate_plan'] for r in ok)} / {len(ok)} |"
        out.append(line)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="*", help="scenario names or files (default: every shipped scenario)")
    ap.add_argument("--suite", help="a folder of generated worlds, DIR/FAMILY/*.yaml: medians per family at the end")
    ap.add_argument("--validate", action="store_true", help="also run validate_plan on each smoothed motion")
    ap.add_argument("--json", help="write the rows to this JSON file too")
    args = ap.parse_args(argv)
    families: dict[str, str] = {}
    if args.suite:
        for path in sorted(Path(args.suite).glob("*/*.yaml")):
            families[str(path)] = path.parent.name
    names = list(families) or args.only or drina.shipped_scenarios()
    print("| scenario | plan states | module travel plan -> smoothed (cm) | hinge reversals plan -> smoothed | stops "
          "| duration (s) | max accel (cm/s^2) | max hinge accel (deg/s^2) | smooth+time (s) |"
          + (" validate_plan |" if args.validate else ""))
    print("|---|---|---|---|---|---|---|---|---|" + ("---|" if args.validate else ""))
    rows = []
    for name in names:
        rows.append(measure(name, args.validate))
        print(row_line(rows[-1], args.validate))
        sys.stdout.flush()
    if families:
        print()
        print("\n".join(family_table(rows, families, args.validate)))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
