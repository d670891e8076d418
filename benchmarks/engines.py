"""Measure the fast engine (and the paper engine's cost per expansion) on the shipped and test scenarios.

Usage (from the repository root):

    python benchmarks/engines.py [--runs 3] [--paper-seconds 60] [--only NAME ...] [--json out.json]

Every scenario is planned once to warm up (numba loads its on-disk cache, or
compiles on the very first run), then ``--runs`` times; the table shows the
median wall time of ``drina.plan`` and of its search, expansions, module
travel against :func:`drina.search.heuristics.module_travel_lower_bound`, and
the peak resident memory of this process.  With ``--paper-seconds`` the paper
engine runs once per scenario for that long, to compare the cost of one
expansion.  Timings are of this machine, whatever else it is doing.
"""

from __future__ import annotations

import argparse
import json
import resource
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

import drina
from drina.problem import Limits
from drina.search.heuristics import module_travel_lower_bound

ROOT = Path(__file__).resolve().parents[1]
TESTS = ROOT / "tests/search/scenarios"


def cases() -> list[tuple[str, str, dict]]:
    """Every shipped scenario as it is, narrow-gap also at 1 cm / 5 degrees, and the test suite's confined cases."""
    out = [(name, name, {}) for name in drina.shipped_scenarios()]
    out.insert(1, ("narrow-gap@1cm", "narrow-gap", {"resolution": 1.0, "angle_step": 5.0}))
    out += [(p.stem, str(p), {}) for p in sorted(TESTS.glob("*.yaml"))]
    return out


def load(path: str, settings: dict) -> drina.Problem:
    p = drina.load_scenario(path)
    if "resolution" in settings:
        p = p.with_settings(world=replace(p.world, resolution=settings["resolution"]))
    if "angle_step" in settings:
        p = p.with_settings(angle_step=settings["angle_step"])
    return p


def peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--paper-seconds", type=float, default=0.0, help="run the paper engine this long on the --paper cases")
    ap.add_argument("--paper", nargs="*", default=[], help="cases on which to measure the paper engine too")
    ap.add_argument("--time-limit", type=float, help="override every scenario's time limit")
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--json", type=Path)
    ap.add_argument("--option", action="append", default=[], help="engine option NAME=VALUE (repeatable)")
    args = ap.parse_args(argv)
    options: dict = {}
    for o in args.option:
        k, v = o.split("=", 1)
        options[k] = v == "true" if v in ("true", "false") else (float(v) if v.replace(".", "", 1).isdigit() else v)
    rows = []
    for label, path, settings in cases():
        if args.only and label not in args.only:
            continue
        problem = load(path, settings)
        if args.time_limit:
            problem = problem.with_settings(limits=Limits(args.time_limit, problem.limits.max_expansions))
        lb = module_travel_lower_bound(problem)
        drina.plan(problem, **options)  # warm-up
        times, search, loop, plans = [], [], [], []
        for _ in range(args.runs):
            t = time.perf_counter()
            plan = drina.plan(problem, **options)
            times.append(time.perf_counter() - t)
            search.append(sum(s.get("search_s", 0.0) for s in plan.stats["segments"]))
            loop.append(sum(s.get("loop_s", s.get("search_s", 0.0) - s.get("prepare_s", 0.0)) for s in plan.stats["segments"]))
            plans.append(plan)
        plan = plans[-1]
        exp = plan.stats["expansions"]
        row = {
            "case": label,
            "status": plan.status,
            "median_s": statistics.median(times),
            "max_s": max(times),
            "median_search_s": statistics.median(search),
            "expansions": exp,
            "us_per_expansion": 1e6 * statistics.median(loop) / exp if exp else None,
            "module_travel": plan.cost["module_travel"] if plan.solved else None,
            "lower_bound": lb,
            "ratio": plan.cost["module_travel"] / lb if plan.solved and lb > 0 else None,
            "peak_rss_mb": peak_rss_mb(),
        }
        if args.paper_seconds > 0 and label in args.paper:
            # the paper engine takes only a weight: drop the scenario's fast-engine options
            pp = problem.with_settings(limits=Limits(args.paper_seconds, 10**9), options={})
            t = time.perf_counter()
            paper = drina.plan(pp, engine="paper")
            el = time.perf_counter() - t
            row["paper_status"] = paper.status
            row["paper_expansions"] = paper.stats["expansions"]
            row["paper_us_per_expansion"] = 1e6 * el / max(1, paper.stats["expansions"])
            row["paper_s"] = el
            if row["us_per_expansion"]:
                row["speedup_per_expansion"] = row["paper_us_per_expansion"] / row["us_per_expansion"]
        rows.append(row)
        print(json.dumps({k: (round(v, 4) if isinstance(v, float) else v) for k, v in row.items()}), flush=True)
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
