"""Per family and planner: correct / runs, median time and median checks per second, from drina bench CSVs.

    python benchmarks/race_summary.py benchmarks/ompl-race/*/results.csv [--misses]

A second table puts drina's ``fast`` against the best OMPL planner of each
family (the highest success rate, then the lowest median time): both rates,
both medians and their ratio.  A third gives, per planner over every run, the
checks per second: minimum, median, and how many runs made at least 20,000
(the issue's target), and the median tests per second where the CSV has
``tests_per_s``.  ``--misses`` adds every OMPL run below 20,000 checks a
second, with its tests a second and the states it tested per motion check.

A run counts as correct when it solved (or, on an infeasible world, when it
answered ``no_path``); the median time is over every run, a failed run with
its time (about the budget).  Shipped scenarios count each as its own family.
"""

from __future__ import annotations

import csv
import statistics
import sys
from collections import defaultdict


def _family(row: dict[str, str]) -> str:
    fam = row.get("world_family") or ""
    return row["scenario"] if fam in ("", "shipped") else fam


#: Shipped scenarios without a path (their files carry no ``expect``).
NO_PATH_SHIPPED = {"no-path"}


def _ok(row: dict[str, str]) -> bool:
    no_path = row.get("expect") == "no_path" or row["scenario"] in NO_PATH_SHIPPED
    return row["solved"] == "True" or (no_path and row["status"] == "no_path")


def _runs(paths: list[str]) -> tuple[dict[tuple[str, str], list[dict[str, str]]], list[str], list[str]]:
    """Rows by (family, planner); the planners in order of appearance; the families, generated ones first."""
    runs: dict[tuple[str, str], list[dict[str, str]]] = defaultdict(list)
    planners: list[str] = []
    for path in paths:
        with open(path, newline="") as fh:
            for row in csv.DictReader(fh):
                runs[(_family(row), row["planner"])].append(row)
                if row["planner"] not in planners:
                    planners.append(row["planner"])
    families = sorted({f for f, _ in runs}, key=lambda f: (f.startswith(("narrow", "no-", "open", "paper")), f))
    return runs, planners, families


def _median_time(rows: list[dict[str, str]]) -> float:
    return statistics.median(float(r["time_s"] or 0) for r in rows)


def versus(paths: list[str], ours: str = "fast") -> str:
    """Per family: ``ours`` against the best OMPL planner (success rate first, then median time)."""
    runs, planners, families = _runs(paths)
    if ours not in planners:
        return f"(no `{ours}` runs in these files)"
    lines = ["| family | `fast`: correct, median s | best OMPL planner | its correct, median s | OMPL ÷ fast median |",
             "|---|---|---|---|---|"]
    for fam in families:
        mine = runs.get((fam, ours), [])
        if not mine:
            continue
        peers = [(p, runs[(fam, p)]) for p in planners if p.startswith("ompl:") and runs.get((fam, p))]
        best, rows = min(peers, key=lambda pr: (-sum(_ok(r) for r in pr[1]) / len(pr[1]), _median_time(pr[1])))
        t0, t1 = _median_time(mine), _median_time(rows)
        ratio = "–" if t0 <= 0 else f"{t1 / t0:.2f}" if t1 / t0 < 10 else f"{t1 / t0:,.0f}"
        lines.append(f"| {fam} | {sum(_ok(r) for r in mine)}/{len(mine)}, {t0:.3f} | `{best}` | "
                     f"{sum(_ok(r) for r in rows)}/{len(rows)}, {t1:.3f} | {ratio} |")
    return "\n".join(lines)


def summary(paths: list[str]) -> str:
    runs, planners, families = _runs(paths)
    head = "| family | " + " | ".join(f"`{p}`" for p in planners) + " |"
    lines = [head, "|---" * (len(planners) + 1) + "|"]
    for fam in families:
        cells = []
        for p in planners:
            rows = runs.get((fam, p), [])
            if not rows:
                cells.append("–")
                continue
            t = _median_time(rows)
            cps = [float(r["checks_per_s"]) for r in rows if r.get("checks_per_s")]
            rate = f", {statistics.median(cps) / 1000:.0f}k/s" if cps else ""
            cells.append(f"{sum(_ok(r) for r in rows)}/{len(rows)}, {t:.2f} s{rate}")
        lines.append(f"| {fam} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


#: The issue's target of checks per second on every OMPL run.
TARGET_CPS = 20_000.0


def checks_table(paths: list[str]) -> str:
    """Per planner: runs with a rate, min / median checks per second, runs at :data:`TARGET_CPS` or more, and the
    median of the tests per second (``tests_per_s``: state checks and the tests inside motion checks) where the
    CSV has it."""
    rates: dict[str, list[float]] = defaultdict(list)
    tests: dict[str, list[float]] = defaultdict(list)
    runs: dict[str, int] = defaultdict(int)
    for row in _rows(paths):
        runs[row["planner"]] += 1
        if row.get("checks_per_s"):
            rates[row["planner"]].append(float(row["checks_per_s"]))
        if row.get("tests_per_s"):
            tests[row["planner"]].append(float(row["tests_per_s"]))
    lines = ["| planner | runs (with a rate) | min checks/s | median checks/s | runs at 20k/s or more | median tests/s |",
             "|---|---|---|---|---|---|"]
    for p, n in runs.items():
        r = rates.get(p, [])
        if not r:
            lines.append(f"| `{p}` | {n} (0) | – | – | – | – |")
            continue
        met = sum(v >= TARGET_CPS for v in r)
        t = f"{statistics.median(tests[p]):,.0f}" if tests.get(p) else "–"
        lines.append(f"| `{p}` | {n} ({len(r)}) | {min(r):,.0f} | {statistics.median(r):,.0f} | {met}/{len(r)} | {t} |")
    return "\n".join(lines)


def misses(paths: list[str]) -> str:
    """Every OMPL run below :data:`TARGET_CPS`: its rates, motion checks and states tested per motion check."""
    lines = ["| world | planner | checks/s | tests/s | motion checks | states tested per motion check |",
             "|---|---|---|---|---|---|"]
    for row in _rows(paths):
        cps = row.get("checks_per_s")
        if row["family"] != "ompl" or not cps or float(cps) >= TARGET_CPS:
            continue
        mc = int(row["motion_checks"] or 0)
        per = f"{int(row['motion_state_tests']) / mc:.1f}" if mc and row.get("motion_state_tests") else "–"
        tps = f"{float(row['tests_per_s']):,.0f}" if row.get("tests_per_s") else "–"
        lines.append(f"| {row['scenario']} | `{row['planner']}` | {float(cps):,.0f} | {tps} | {mc:,} | {per} |")
    return "\n".join(lines)


def _rows(paths: list[str]) -> list[dict[str, str]]:
    out: list[dict[str, str]] = []
    for path in paths:
        with open(path, newline="") as fh:
            out.extend(csv.DictReader(fh))
    return out


if __name__ == "__main__":
    files = [a for a in sys.argv[1:] if a != "--misses"]
    print(summary(files))
    print()
    print(versus(files))
    print()
    print(checks_table(files))
    if "--misses" in sys.argv[1:]:
        print()
        print(misses(files))
