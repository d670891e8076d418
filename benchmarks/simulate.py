"""``drina simulate`` on generated worlds with hidden and with moving obstacles (docs/simulate.md, docs/benchmarks.md).

Usage (from the repository root):

    python benchmarks/simulate.py --count 20 --seed 1 [--out /tmp/sim-suite] [--json results.json]

Generates ``--count`` worlds of each family (``hidden``, ``moving``; the same
seed gives the same worlds) into ``OUT/FAMILY/`` (kept when already there),
runs :func:`drina.simulate.drive.simulate` on each in this one process
(after one warm-up run: compiling is not a replanning), and checks every
run's driven states with :func:`drina.simulate.check.run_problems`: against
the true map with ``validate_plan`` (unknown obstacles included) and against
every moving obstacle at the driven times.  The table gives, per family: the
runs that reached every goal, the replans (median and largest), the
replanning latency over all replannings of the family (p50, p95, largest:
the wall-clock time of one replanning, this machine's, whatever else it is
doing; and the processor time of the same replannings, which a loaded
machine's waits do not inflate) and the runs whose driven states collide with
the true map or with a moving obstacle.
"""

from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import drina
from drina.generator import generate
from drina.simulate.check import run_problems
from drina.simulate.drive import simulate

FAMILIES = ("hidden", "moving")


def worlds(out: Path, family: str, count: int, seed: int) -> list[Path]:
    folder = out / family
    have = sorted(folder.glob(f"{family}-{seed}-*.yaml")) if folder.is_dir() else []
    if len(have) >= count:
        return have[:count]
    return generate(family, count, seed, folder)


def run_family(paths: list[Path], time_limit: float) -> dict:
    rows = []
    for path in paths:
        problem = drina.load_scenario(path)
        started = time.perf_counter()
        plan = simulate(problem, time_limit=time_limit)
        wall = time.perf_counter() - started
        problems = run_problems(plan, problem)
        s = plan.stats
        rows.append({"world": path.stem, "status": plan.status, "message": plan.message, "replans": s["replans"],
                     "replan_s": s["replan_s"], "replan_cpu_s": s["replan_cpu_s"], "sim_time_s": s["sim_time_s"],
                     "wall_s": round(wall, 3),
                     "states": len(plan), "collisions": problems[:3], "planners_made": s["planners_made"],
                     "planners_reused": s["planners_reused"]})
        print(f"  {path.stem}: {plan.status}, {s['replans']} replans, {len(plan)} states, "
              f"{'collides: ' + problems[0] if problems else 'no collision'}", file=sys.stderr)
    latencies = np.array([v for r in rows for v in r["replan_s"]], dtype=float)
    cpu = np.array([v for r in rows for v in r["replan_cpu_s"]], dtype=float)
    replans = np.array([r["replans"] for r in rows])

    def pct(p: float, values: np.ndarray = latencies) -> float | None:
        return round(float(np.percentile(values, p)) * 1000, 1) if len(values) else None

    return {"runs": len(rows), "reached": sum(r["status"] == "solved" for r in rows),
            "replans_median": float(np.median(replans)), "replans_max": int(replans.max()),
            "replannings": int(len(latencies)), "latency_ms": {"p50": pct(50), "p95": pct(95), "max": pct(100)},
            "cpu_ms": {"p50": pct(50, cpu), "p95": pct(95, cpu), "max": pct(100, cpu)},
            "wall_s_median": round(float(np.median([r["wall_s"] for r in rows])), 2),
            "sim_time_s_median": round(float(np.median([r["sim_time_s"] for r in rows])), 1),
            "colliding_runs": sum(bool(r["collisions"]) for r in rows), "rows": rows}


def reuse_figures(paths: list[Path], time_limit: float) -> dict:
    """What a Planner kept for one known map saves: the same query again on it (its preparation reused), against
    a fresh Planner for a map with one more obstacle (as after sensing one): medians (ms) over ``paths``."""
    from dataclasses import replace

    from drina.planner import Planner
    from drina.simulate.sensing import true_map

    fresh, again, made = [], [], []
    for path in paths:
        problem = drina.load_scenario(path)
        world = true_map(problem)
        goals = list(problem.goals)
        for target in (fresh, again):
            if target is fresh:
                t0 = time.perf_counter()
                planner = Planner(problem.robot, replace(world, obstacles=world.obstacles[:-1]),
                                  angle_step=problem.angle_step)
                made.append(time.perf_counter() - t0)
                planner.solve(problem.start, goals, time_limit=time_limit)  # the map before the last sensing
                planner = Planner(problem.robot, world, angle_step=problem.angle_step)
            t0 = time.perf_counter()
            planner.solve(problem.start, goals, time_limit=time_limit)
            target.append(time.perf_counter() - t0)
    return {"worlds": len(paths), "new_planner_ms": round(1000 * float(np.median(made)), 2),
            "new_map_solve_ms": round(1000 * float(np.median(fresh)), 1),
            "same_map_solve_ms": round(1000 * float(np.median(again)), 1)}


def _commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                              cwd=Path(__file__).parent, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "?"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=20, help="worlds per family (default 20)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", type=Path, default=Path("/tmp/drina-sim-suite"), help="folder of the worlds")
    ap.add_argument("--time-limit", type=float, default=10.0, help="seconds per planning call (default 10)")
    ap.add_argument("--json", type=Path, help="write every run's figures here")
    args = ap.parse_args(argv)
    warm = sorted(worlds(args.out, "hidden", 1, args.seed))[0]
    simulate(drina.load_scenario(warm), time_limit=args.time_limit)  # compiles or loads the kernels: not timed
    results = {}
    for family in FAMILIES:
        print(f"{family}:", file=sys.stderr)
        results[family] = run_family(worlds(args.out, family, args.count, args.seed), args.time_limit)
    reuse = reuse_figures(worlds(args.out, "hidden", args.count, args.seed), args.time_limit)
    meta = {"command": " ".join(["python", "benchmarks/simulate.py", *(argv or sys.argv[1:])]), "commit": _commit(),
            "machine": f"{platform.machine()}, {platform.processor() or '?'}, "
                       f"{len(__import__('os').sched_getaffinity(0))} cores, Python {platform.python_version()}"}
    print("| family | runs | reached every goal | replans median (max) | replannings | latency p50 | p95 | max "
          "| processor time p50 | p95 | runs colliding |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for family, r in results.items():
        lat, cpu = r["latency_ms"], r["cpu_ms"]
        print(f"| {family} | {r['runs']} | {r['reached']} | {r['replans_median']:g} ({r['replans_max']}) | "
              f"{r['replannings']} | {lat['p50']} ms | {lat['p95']} ms | {lat['max']} ms | {cpu['p50']} ms | "
              f"{cpu['p95']} ms | {r['colliding_runs']} |")
        print(f"  {family}: wall-clock time of a run (simulating) median {r['wall_s_median']} s, "
              f"simulated time median {r['sim_time_s_median']} s", file=sys.stderr)
    print(f"\nA Planner per known map, on the {reuse['worlds']} hidden worlds' true maps (medians): making one "
          f"{reuse['new_planner_ms']} ms; solving on a map it has not prepared {reuse['new_map_solve_ms']} ms, "
          f"the same query again on a prepared map {reuse['same_map_solve_ms']} ms.")
    print(f"\n{meta['command']} at {meta['commit']} on {meta['machine']}")
    if args.json:
        args.json.write_text(json.dumps({"meta": meta, "families": results, "reuse": reuse}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
