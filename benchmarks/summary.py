"""The README's summary table, from the two runs of ``benchmarks/run_shipped.sh``.

Usage (from the repository root, after ``benchmarks/run_shipped.sh``):

    python benchmarks/summary.py [benchmarks/shipped]

One line per shipped scenario: drina's default (``fast``) from the engines
run (median time, success, module travel over the lower bound), the anytime
mode's module travel over the bound (``fast:a=true``, 10 s; and
``fast:a=true,s=diagonal``, on the diagonal successor set), the paper
engine (success, median time), the paper engine's median time per expansion
divided by the fast engine's in the same run (default configuration, and
weight 1 with the paper's heuristic and cost, whole plan time / search loop
only), and OMPL's best success rate in the peers run (30 s), with drina's
default success in that run.
"""

from __future__ import annotations

import csv
import statistics
import sys
from collections import defaultdict
from pathlib import Path


def _rows(path: Path) -> dict[tuple[str, str], list[dict[str, str]]]:
    out: dict[tuple[str, str], list[dict[str, str]]] = defaultdict(list)
    with path.open() as fh:
        for r in csv.DictReader(fh):
            out[(r["scenario"], r["planner"])].append(r)
    return out


def _med(rs: list[dict[str, str]], key: str, solved_only: bool = False) -> float | None:
    vals = [float(r[key]) for r in rs if r.get(key) not in (None, "") and (not solved_only or r["solved"] == "True")]
    return statistics.median(vals) if vals else None


def _solved(rs: list[dict[str, str]]) -> str:
    if rs and all(r["status"] == "no_path" for r in rs):
        return "no_path"
    return f"{sum(r['solved'] == 'True' for r in rs)}/{len(rs)}"


def _f(v: float | None, fmt: str) -> str:
    return "–" if v is None else format(v, fmt)


def main(argv: list[str]) -> int:
    root = Path(argv[0] if argv else "benchmarks/shipped")
    eng = _rows(root / "engines" / "results.csv")
    peers = _rows(root / "peers" / "results.csv")
    scenarios = list(dict.fromkeys(s for s, _ in eng))
    print("| scenario | `fast`: solved, median s | travel ÷ bound | with `anytime` (10 s) | same, diagonal moves "
          "| `paper`: solved, median s "
          "| paper ÷ fast per expansion, `fast` (plan / search) | same, `fast:w=1,h=paper,c=paper` | OMPL best / `fast`, 30 s |")
    print("|---|---|---|---|---|---|---|---|---|")
    for s in scenarios:
        fast, anyt, paper = eng[(s, "fast")], eng[(s, "fast:a=true")], eng[(s, "paper")]
        diag = eng.get((s, "fast:a=true,s=diagonal"), [])
        w1 = eng[(s, "fast:w=1,h=paper,c=paper")]
        p_total, p_search = _med(paper, "us_per_expansion"), _med(paper, "us_per_expansion_search")

        def ratio(rs: list[dict[str, str]], p_total: float | None = p_total, p_search: float | None = p_search) -> str:
            t, q = _med(rs, "us_per_expansion"), _med(rs, "us_per_expansion_search")
            if None in (p_total, p_search, t, q) or not t or not q:
                return "–"
            return f"×{p_total / t:.0f} / ×{p_search / q:.0f}"

        ompl = [(p, rs) for (sc, p), rs in peers.items() if sc == s and p.startswith("ompl:")]
        best = max((sum(r["solved"] == "True" for r in rs) / len(rs) for _, rs in ompl), default=None)
        pf = peers.get((s, "fast"), [])
        pf_rate = sum(r["solved"] == "True" for r in pf) / len(pf) if pf else None
        if pf and all(r["status"] == "no_path" for r in pf):
            peer = f"{_f(best, '.0%')} / no_path"
        else:
            peer = f"{_f(best, '.0%')} / {_f(pf_rate, '.0%')}"
        print(f"| {s} | {_solved(fast)}, {_f(_med(fast, 'time_s'), '.3f')} | {_f(_med(fast, 'travel_ratio', True), '.2f')} "
              f"| {_f(_med(anyt, 'travel_ratio', True), '.2f')} | {_f(_med(diag, 'travel_ratio', True), '.2f')} "
              f"| {_solved(paper)}, {_f(_med(paper, 'time_s'), '.2f')} "
              f"| {ratio(fast)} | {ratio(w1)} | {peer} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
