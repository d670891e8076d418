"""The per-world-family table: success over feasible worlds, correct no_path over infeasible ones, percentiles."""

from __future__ import annotations

import pytest

from drina.bench.world_families import family_summary, family_table


def _row(fam, expect, status, time_s, travel_ratio=None, witness_ratio=None, planner="fast"):
    return {"world_family": fam, "planner": planner, "expect": expect, "status": status,
            "solved": status == "solved", "correct": status == expect, "time_s": time_s, "expansions": 10,
            "travel_ratio": travel_ratio, "witness_ratio": witness_ratio}


def test_rates_and_percentiles_per_family_and_planner():
    rows = [_row("tube", "solved", "solved", t, 1.2, 0.8) for t in (0.1, 0.2, 0.3)]
    rows.append(_row("tube", "solved", "limit_reached", 10.0))
    rows += [_row("infeasible", "no_path", "no_path", 0.01), _row("infeasible", "no_path", "limit_reached", 10.0)]
    rows.append(_row("tube", "solved", "solved", 0.5, planner="fast:w=2"))
    rows.append({"world_family": "", "planner": "fast", "status": "solved", "time_s": 1.0})  # not a family: left out
    out = {(s["world_family"], s["planner"]): s for s in family_summary(rows)}
    tube = out[("tube", "fast")]
    assert (tube["runs"], tube["feasible"], tube["solved"], tube["infeasible"]) == (4, 4, 3, 0)
    assert tube["p50_s"] == pytest.approx(0.25) and tube["max_s"] == 10.0
    assert tube["travel_ratio"] == pytest.approx(1.2) and tube["witness_ratio"] == pytest.approx(0.8)
    inf = out[("infeasible", "fast")]
    assert (inf["feasible"], inf["infeasible"], inf["no_path"]) == (0, 2, 1)
    assert out[("tube", "fast:w=2")]["runs"] == 1 and len(out) == 3
    table = family_table(family_summary(rows))
    assert "| tube | `fast` | 4 | 3/4 (75.0 %) | – |" in table
    assert "| infeasible | `fast` | 2 | – | 1/2 (50.0 %) |" in table


def test_no_family_no_table():
    assert family_summary([{"planner": "fast", "status": "solved", "time_s": 1.0}]) == []
