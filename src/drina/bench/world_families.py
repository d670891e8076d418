"""The per-world-family table of ``drina bench``: success rates, correct ``no_path`` answers, time percentiles.

Rows are grouped by (``world_family``, planner).  A world's ``expect``
(scenario field) says what a correct answer is: ``solved`` worlds count in
the success rate, ``no_path`` worlds in the rate of correct ``no_path``
answers.  Times are percentiles over every run of the group (a run stopped by
a limit counts with its time); travel ratios are medians over solved runs.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from drina.bench.report import _num

PERCENTILES = (50, 90, 99)


def _median(values: Sequence[float]) -> float | None:
    return float(np.median(values)) if values else None


def family_summary(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """One entry per (world family, planner), in first-seen order; [] when no row has a world family."""
    groups: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for r in rows:
        fam = str(r.get("world_family") or "")
        if fam:
            groups.setdefault((fam, str(r["planner"])), []).append(r)
    out = []
    for (fam, planner), rs in groups.items():
        feasible = [r for r in rs if r.get("expect") == "solved"]
        infeasible = [r for r in rs if r.get("expect") == "no_path"]
        times = [t for t in (_num(r.get("time_s")) for r in rs) if t is not None]
        solved = [r for r in rs if str(r.get("solved")).lower() in ("true", "1")]
        entry: dict[str, Any] = {
            "world_family": fam, "planner": planner, "runs": len(rs),
            "feasible": len(feasible), "solved": sum(str(r.get("correct")).lower() in ("true", "1") for r in feasible),
            "infeasible": len(infeasible),
            "no_path": sum(str(r.get("correct")).lower() in ("true", "1") for r in infeasible),
            "expansions": _median([e for e in (_num(r.get("expansions")) for r in rs) if e is not None]),
            "travel_ratio": _median([x for x in (_num(r.get("travel_ratio")) for r in solved) if x is not None]),
            "witness_ratio": _median([x for x in (_num(r.get("witness_ratio")) for r in solved) if x is not None]),
            "max_s": max(times) if times else None,
        }
        for p in PERCENTILES:
            entry[f"p{p}_s"] = float(np.percentile(times, p)) if times else None
        out.append(entry)
    return out


def _rate(k: int, n: int) -> str:
    return f"{k}/{n} ({100.0 * k / n:.1f} %)" if n else "–"


def _f(v: float | None, digits: int = 3) -> str:
    return "–" if v is None else f"{v:.{digits}f}"


def family_table(summary: Sequence[dict[str, Any]]) -> str:
    """The Markdown table of :func:`family_summary`."""
    head = ("| world family | planner | runs | solved (feasible) | correct no_path | p50 s | p90 s | p99 s | max s "
            "| expansions (median) | travel ÷ bound | travel ÷ witness |")
    lines = [head, "|---" * (head.count("|") - 1) + "|"]
    for s in summary:
        lines.append(
            f"| {s['world_family']} | `{s['planner']}` | {s['runs']} | {_rate(s['solved'], s['feasible'])} "
            f"| {_rate(s['no_path'], s['infeasible'])} | {_f(s['p50_s'])} | {_f(s['p90_s'])} | {_f(s['p99_s'])} "
            f"| {_f(s['max_s'])} | {_f(s['expansions'], 0)} | {_f(s['travel_ratio'])} | {_f(s['witness_ratio'])} |")
    return "\n".join(lines)
