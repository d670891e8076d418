"""Module travel and hinge reversals before and after smoothing, on the shipped scenarios (docs/trajectory.md).

Usage (from the repository root):

    python benchmarks/trajectory.py [--only NAME ...] [--validate] [--json out.json]
    python benchmarks/trajectory.py --only tests/search/scenarios/*.yaml --validate

Each shipped scenario is planned with its own settings (``drina plan NAME``),
then turned into a trajectory as ``drina export`` does (smoothing, timing at
drina's default limits).  The table shows, for the plan and for the smoothed
motion, the module travel (cm) and the hinge reversals (changes of turning
direction, summed over q1..qn); the stops of the smoothed motion (the ends,
waypoints and corners it could not round); the trajectory's duration; the
largest module-centre and hinge accelerations across the timing grid; and the
seconds smoothing and timing took (this machine's, whatever else it is doing).
With ``--validate`` every smoothed motion, written as a plan, is also checked
with :func:`drina.validate.validate_plan` (slow: about a minute in all).
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

import drina
from drina.trajectory.model import make_trajectory
from drina.trajectory.timing import centre_rates
from drina.validate import validate_plan


def grid_accelerations(robot, traj) -> tuple[float, float]:  # noqa: ANN001
    """Largest accelerations of the timed path: module centres (cm/s^2) and hinges (deg/s^2).

    On each linear piece the speed changes smoothly (the change over the
    piece's time); across a grid point the direction changes at once, and
    that change is spread over half the time of the two pieces around it.
    """
    tm = traj.timing
    c, sd, dt = tm.configs, np.sqrt(tm.x), np.diff(tm.t)
    tan = np.diff(c, axis=0) / np.diff(tm.s)[:, None]  # per piece: d(config)/ds
    mid = centre_rates(robot, (c[:-1] + c[1:]) / 2, tan)  # per piece: d(centre)/ds, (K-1, n, 2)
    rates = np.concatenate((np.linalg.norm(mid, axis=-1), np.abs(tan[:, 3:])), axis=1)  # (K-1, n + hinges)
    along = rates * np.abs(np.diff(sd))[:, None] / dt[:, None]
    half = (dt[:-1] + dt[1:]) / 2
    turn_p = np.linalg.norm(mid[1:] - mid[:-1], axis=-1) * sd[1:-1, None, None][..., 0] / half[:, None]
    turn_q = np.abs(tan[1:, 3:] - tan[:-1, 3:]) * sd[1:-1, None] / half[:, None]
    n = mid.shape[1]
    acc = max(along[:, :n].max(initial=0.0), turn_p.max(initial=0.0))
    hacc = max(along[:, n:].max(initial=0.0), turn_q.max(initial=0.0))
    return float(acc), float(hacc)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="*", help="scenario names or files (default: every shipped scenario)")
    ap.add_argument("--validate", action="store_true", help="also run validate_plan on each smoothed motion")
    ap.add_argument("--json", help="write the rows to this JSON file too")
    args = ap.parse_args(argv)
    names = args.only or drina.shipped_scenarios()
    rows = []
    print("| scenario | plan states | module travel plan -> smoothed (cm) | hinge reversals plan -> smoothed | stops "
          "| duration (s) | max accel (cm/s^2) | max hinge accel (deg/s^2) | smooth+time (s) |"
          + (" validate_plan |" if args.validate else ""))
    print("|---|---|---|---|---|---|---|---|---|" + ("---|" if args.validate else ""))
    for name in names:
        problem = drina.load_scenario(name)
        plan = drina.plan(problem)
        if not plan.solved:
            print(f"| {name} | {plan.status} | | | | | | | |" + (" |" if args.validate else ""))
            continue
        t0 = time.perf_counter()
        traj = make_trajectory(plan, problem)
        elapsed = time.perf_counter() - t0
        acc, hacc = grid_accelerations(plan.robot, traj)
        s = traj.summary
        row = {"scenario": name, "states": len(plan), **s, "max_accel": acc, "max_hinge_accel": hacc, "seconds": elapsed}
        line = (f"| {name} | {len(plan)} | {s['module_travel']['plan']:.1f} -> {s['module_travel']['smoothed']:.1f} "
                f"| {s['hinge_reversals']['plan']} -> {s['hinge_reversals']['smoothed']} | {s['stops']} "
                f"| {s['duration_s']:.1f} | {acc:.0f} | {hacc:.0f} | {elapsed:.1f} |")
        if args.validate:
            problems = validate_plan(traj.path.to_plan(plan), problem)
            row["validate_plan"] = problems
            line += f" {'ok' if not problems else problems[0]} |"
        print(line)
        sys.stdout.flush()
        rows.append(row)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
