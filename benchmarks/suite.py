"""The generated benchmark suite: 500 worlds over every family, from fixed seeds.

    python benchmarks/suite.py build [--out benchmarks/suite]      # about 10 min on 2 cores; not committed
    python benchmarks/suite.py quick [--out ...] [--set KEY=VALUE ...] [--time-limit 10] [--only FAMILY] [--every N]

``build`` writes the worlds with ``drina generate`` (one family per process).
``quick`` plans every world in one process (no per-run process, no peak
memory: a development check, not the measurement) and prints per-family
success rates and time percentiles; the measurement is ``drina bench``
(docs/benchmarks.md).
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

#: Worlds per family (500 in all) and the seed of the suite.
COUNTS = {"tube": 100, "nook": 70, "rooms": 70, "slalom": 70, "waypoints": 70, "chain": 70, "infeasible": 50}
SEED = 1
DEFAULT_OUT = Path(__file__).parent / "suite"


def _build_one(family: str, out: str) -> str:
    from drina.generator import generate

    t0 = time.perf_counter()
    generate(family, COUNTS[family], SEED, Path(out) / family)
    return f"{family}: {COUNTS[family]} worlds in {time.perf_counter() - t0:.0f} s"


def build(out: Path, jobs: int) -> None:
    with ProcessPoolExecutor(jobs) as pool:
        for line in pool.map(_build_one, COUNTS, [str(out)] * len(COUNTS)):
            print(line, flush=True)


def worlds(out: Path, only: str | None = None, every: int = 1) -> list[Path]:
    """The suite's worlds (of one family with ``only``), every ``every``-th of each family (a fixed sample)."""
    found = sorted(p for p in out.glob("*/*.yaml") if only is None or p.parent.name == only)
    return [p for fam in sorted({p.parent for p in found})
            for i, p in enumerate(q for q in found if q.parent == fam) if i % every == 0]


def quick(out: Path, options: dict, time_limit: float, only: str | None, csv_path: Path | None,
          every: int = 1) -> None:
    import drina
    from drina.validate import validate_plan

    rows = []
    for path in worlds(out, only, every):
        problem = drina.load_scenario(path).with_settings(limits=drina.Limits(time_limit, 10**9))
        t0 = time.perf_counter()
        plan = drina.plan(problem, **options)
        took = time.perf_counter() - t0
        bad = validate_plan(plan, problem, sample_mm=5.0) if plan.solved else []
        ok = (plan.status == problem.expect) and not bad
        rows.append({"world": path.stem, "family": problem.world_family, "expect": problem.expect,
                     "status": plan.status, "correct": ok, "time_s": round(took, 4),
                     "expansions": plan.stats["expansions"],
                     "module_travel": round(plan.cost["module_travel"], 2) if plan.solved else ""})
        print(f"{path.stem:24s} {plan.status:14s} {took:7.3f} s {plan.stats['expansions']:>9}"
              f"{'' if ok else '   <-- ' + (bad[0] if bad else 'wrong')}", flush=True)
    if csv_path is not None:
        with open(csv_path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    summary(rows)


def summary(rows: list[dict]) -> None:
    fams = sorted({r["family"] for r in rows})
    print(f"\n{'family':12s} {'n':>4s} {'correct':>8s} {'p50 s':>7s} {'p90 s':>7s} {'p99 s':>7s} {'max s':>7s}")
    for fam in [*fams, "all"]:
        sel = [r for r in rows if fam in ("all", r["family"])]
        t = np.array([float(r["time_s"]) for r in sel])
        ok = sum(bool(r["correct"]) for r in sel)
        print(f"{fam:12s} {len(sel):4d} {ok / len(sel):8.1%} {np.percentile(t, 50):7.3f} {np.percentile(t, 90):7.3f}"
              f" {np.percentile(t, 99):7.3f} {t.max():7.3f}")


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("what", choices=("build", "quick"))
    p.add_argument("--out", type=Path, default=DEFAULT_OUT)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--set", dest="options", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--time-limit", type=float, default=10.0)
    p.add_argument("--only", help="one family")
    p.add_argument("--csv", type=Path)
    p.add_argument("--every", type=int, default=1, help="plan every N-th world of each family (a fixed sample)")
    args = p.parse_args(argv)
    if args.what == "build":
        build(args.out, args.jobs)
        return 0
    from drina.cli import option_value

    options = {k: option_value(v) for k, _, v in (o.partition("=") for o in args.options)}
    quick(args.out, options, args.time_limit, args.only, args.csv, args.every)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
