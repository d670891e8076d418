"""How much of an OMPL run's solve time is drina's checks, and the rate the planner would make if they were free.

    python benchmarks/check_share.py SCENARIO:PLANNER:RANGE [...] [--time-limit 10] [--seed 1]
    python benchmarks/check_share.py --misses results.csv [...]   # every OMPL run there below 20,000 checks/s

Runs each OMPL planner as ``drina bench`` does (one run, the given seed),
with a clock around every state and motion callback (the copy of OMPL's
state into the checker's buffer and the compiled test; about 0.1 µs of
clock reading each, counted inside).  Prints per run: the solve time, the
checks, checks a second, the time inside the checks and its share, and
``checks / (solve time - time in checks)``: the rate the same planner would
make on the same problem if every check took no time at all.  Where that is
below 20,000 a second, no checker can bring the run to the target: OMPL's
own work (and its calls into Python) takes the time.
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from pathlib import Path
from typing import Any

from drina.bench.ompl_peer import DrinaValidity, solve_with_ompl
from drina.scenario import load_scenario

#: The issue's target rate, checks a second.
TARGET = 20_000


def _clocked() -> list[float]:
    """Wrap the two callbacks of :class:`DrinaValidity` with a clock; returns the accumulator."""
    spent = [0.0]
    state, motion = DrinaValidity.indexed_state_valid, DrinaValidity.indexed_motion_valid

    def state_valid(self: DrinaValidity, s: Any) -> bool:
        t0 = time.perf_counter()
        ok = state(self, s)
        spent[0] += time.perf_counter() - t0
        return ok

    def motion_valid(self: DrinaValidity, s1: Any, s2: Any) -> bool:
        t0 = time.perf_counter()
        ok = motion(self, s1, s2)
        spent[0] += time.perf_counter() - t0
        return ok

    DrinaValidity.indexed_state_valid = state_valid  # type: ignore[method-assign]
    DrinaValidity.indexed_motion_valid = motion_valid  # type: ignore[method-assign]
    return spent


def _misses(paths: list[str]) -> list[str]:
    """``scenario:planner:range`` of every OMPL run below the target in the CSVs (the scenario as its file)."""
    out = []
    for path in paths:
        with open(path, newline="") as fh:
            for row in csv.DictReader(fh):
                rate = row.get("checks_per_s") or ""
                if row["family"] == "ompl" and rate and float(rate) < TARGET:
                    opts = dict(kv.split("=", 1) for kv in (row["options"] or "").split(";") if "=" in kv)
                    out.append(f"{row['scenario']}:{row['name']}:{opts.get('range', '')}")
    return out


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+", help="SCENARIO:PLANNER:RANGE, or CSV files with --misses")
    p.add_argument("--misses", action="store_true", help="the runs are CSV files: probe their runs below 20,000/s")
    p.add_argument("--where", type=Path, default=None, help="folder holding the CSV's scenario files (name.yaml)")
    p.add_argument("--time-limit", type=float, default=10.0)
    p.add_argument("--seed", type=int, default=1)
    args = p.parse_args(argv)
    runs = _misses(args.runs) if args.misses else args.runs
    spent = _clocked()
    print("| run | status | solve s | checks | checks/s | in checks s | share | checks/s with free checks |")
    print("|---|---|---|---|---|---|---|---|")
    for spec in runs:
        scenario, planner, rng = spec.rsplit(":", 2)
        if args.where is not None:
            found = sorted(args.where.glob(f"**/{scenario}.yaml"))
            scenario = str(found[0]) if found else scenario
        problem = load_scenario(scenario)
        spent[0] = 0.0
        res = solve_with_ompl(problem, planner, time_limit=args.time_limit, seed=args.seed,
                              extension_range=float(rng) if rng else None)
        checks = res["state_checks"] + res["motion_checks"]
        solve, inside = res["solve_s"], spent[0]
        free = checks / (solve - inside) if solve > inside else float("inf")
        print(f"| {Path(scenario).stem} {planner}:{rng} | {res['status']} | {solve:.3f} | {checks:,} | "
              f"{checks / solve:,.0f} | {inside:.3f} | {100 * inside / solve:.0f} % | {free:,.0f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
