"""drina reproduce end to end on the quick subset, and the report's checks of the paper's claims."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from drina.cli import main
from drina.reproduce import CSV_COLUMNS, QUICK_CASES, Result, paper_cases, run_all
from drina.reproduce_report import check_claims, render

REQUIRED = ("case", "method", "solved", "module_travel", "time_s", "expansions")


def test_shipped_paper_scenarios_are_all_there():
    names = paper_cases()
    expected = [f"paper-case{i}" for i in range(1, 7)] + ["paper-fig5a", "paper-fig5b", "paper-fig5c"] + [
        f"paper-fig6-n{n}" for n in (2, 3, 5)]
    assert sorted(names) == sorted(expected)
    assert set(QUICK_CASES) <= set(names)


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("reproduce")
    assert main(["reproduce", "--out", str(out), "--quick", "--jobs", "1"]) == 0
    return out


def test_quick_run_writes_the_table(quick_run: Path):
    rows = list(csv.DictReader(open(quick_run / "results.csv")))
    assert tuple(rows[0].keys()) == CSV_COLUMNS and set(REQUIRED) <= set(rows[0])
    assert [(r["case"], r["method"]) for r in rows] == [
        (c, m) for c in QUICK_CASES for m in ("drina", "baseline", "baseline-energy")]
    by = {(r["case"], r["method"]): r for r in rows}
    for case in QUICK_CASES:
        d = by[(case, "drina")]
        assert d["solved"] == "true" and d["valid"] == "true" and float(d["module_travel"]) > 0
        assert int(d["expansions"]) > 0 and float(d["time_s"]) > 0
    for case in ("paper-case3", "paper-case6"):  # no room to reconfigure standing still
        assert by[(case, "baseline")]["solved"] == "false" and by[(case, "baseline")]["status"] == "no_path"
    b = by[("paper-fig6-n2", "baseline")]
    assert b["solved"] == "true" and b["valid"] == "true"
    for r in rows:
        plan = json.loads((quick_run / r["plan"]).read_text())
        assert plan["format"] == "drina-plan/1" and plan["status"] == r["status"]
        if r["figure"]:
            assert (quick_run / r["figure"]).stat().st_size > 1000


def test_quick_run_writes_the_report(quick_run: Path):
    text = (quick_run / "report.md").read_text()
    assert "## Table I, reproduced" in text
    assert "| paper-case3 | DRiNA* | yes |" in text and "| paper-case3 | baseline | no |" in text
    assert "than DRiNA*" in text  # the energy comparison of the case both solve
    assert "figures/paper-case6--drina.png" in text
    assert "## Where we differ from the paper" in text


def test_parallel_run_gives_the_same_answers(tmp_path: Path):
    cases = ["paper-fig6-n2", "paper-case3"]
    results = run_all(cases, tmp_path, methods=("baseline",), jobs=2, figures=False)
    assert [(r.case, r.solved) for r in results] == [("paper-fig6-n2", True), ("paper-case3", False)]
    assert (tmp_path / "plans" / "paper-case3--baseline.json").is_file()


def _result(case: str, method: str, solved: bool, travel: float | None = None, status: str = "") -> Result:
    return Result(case, method, solved, travel, 1.0, 10, status or ("solved" if solved else "no_path"),
                  valid=True if solved else None, ref_path=100.0 if solved else None)


def test_claims_flag_what_does_not_hold():
    results = [
        _result("paper-case1", "drina", True, 700.0),
        _result("paper-case1", "baseline", True, 800.0),  # the paper: existing methods fail here
        _result("paper-case2", "drina", True, 900.0),
        _result("paper-case2", "baseline", True, 850.0),  # cheaper than DRiNA*
        _result("paper-case3", "drina", False, status="limit_reached"),
        _result("paper-case3", "baseline", False),
    ]
    claims = {c.text: c for c in check_claims(results)}
    assert not claims["paper-case1: the predefined-pattern method (baseline) fails"].ok
    assert "found a path" in claims["paper-case1: the predefined-pattern method (baseline) fails"].reason
    assert claims["paper-case2: the predefined-pattern method (baseline) finds a path"].ok
    cost = claims["paper-case2: DRiNA*'s module travel is lower than baseline's"]
    assert not cost.ok and "cheaper" in cost.reason
    assert claims["paper-case1: DRiNA*'s module travel is lower than baseline's"].ok
    assert not claims["paper-case3: DRiNA* finds a path"].ok
    assert "limit" in claims["paper-case3: DRiNA* finds a path"].reason
    text = render(results, elapsed=1.0, jobs=1)
    assert "paper-case2: DRiNA*'s module travel is lower than baseline's: not reproduced." in text
    assert "the baseline used 5.6 % less than DRiNA*" in text
