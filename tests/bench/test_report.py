"""CSV, summary, Markdown and the OMPL benchmark log, on hand-made rows."""

from __future__ import annotations

import importlib.util
import sqlite3
from pathlib import Path
from typing import Any

import pytest

from drina.bench.report import (
    LOG_RUN_PROPERTIES,
    markdown_report,
    ompl_log_text,
    read_csv,
    summarize,
    targets,
    write_csv,
    write_ompl_logs,
)
from drina.bench.runner import RUN_FIELDS
from drina.bench.specs import parse_specs

META = {"drina": "0.1.0", "hostname": "host", "started": "2025-01-01T10:00:00", "command": "drina bench x",
        "time_limit": 30.0, "seed": 1, "cpu": "CPU", "cores": 2, "memory_gb": 8, "platform": "Linux"}


def _row(scenario: str, planner: str, rep: int, **kw: Any) -> dict[str, Any]:
    family = "ompl" if planner.startswith("ompl:") else "drina"
    name = planner.split(":")[1] if family == "ompl" else planner.split(":")[0]
    row = {k: "" for k in RUN_FIELDS}
    row.update(scenario=scenario, planner=planner, family=family, name=name, rep=rep, seed=1 + rep, time_limit=30.0,
               wall_s=1.0)
    row.update(kw)
    return row


def _rows() -> list[dict[str, Any]]:
    rows = []
    for rep, (t, exp) in enumerate([(1.0, 200), (2.0, 400), (10.0, 1000)]):
        rows.append(_row("gap", "paper", rep, status="solved", solved=True, time_s=t, expansions=exp,
                         us_per_expansion=1e6 * t / exp, us_per_expansion_search=1e6 * t / exp, module_travel=100.0 + rep,
                         travel_ratio=(100.0 + rep) / 50.0, lower_bound=50.0, peak_rss_mb=40.0, plan_mem_mb=2.0,
                         path_states=11, verified=True, paper_g=80.0, solution_length=60.0))
        rows.append(_row("gap", "fast", rep, status="solved", solved=True, time_s=0.01, expansions=500,
                         us_per_expansion=20.0, us_per_expansion_search=10.0, module_travel=90.0, travel_ratio=1.8,
                         lower_bound=50.0, peak_rss_mb=170.0, plan_mem_mb=1.5, path_states=12, verified=True))
        rows.append(_row("gap", "ompl:RRTConnect", rep, status="limit_reached" if rep else "solved", solved=rep == 0,
                         time_s=30.0 if rep else 3.0, solve_s=30.0 if rep else 2.5, simplify_s=0.0 if rep else 0.5,
                         ompl_status=4 if rep else 6, graph_states=1000, state_checks=5000, motion_checks=4000,
                         module_travel=300.0 if rep == 0 else "", path_states=40 if rep == 0 else "", peak_rss_mb=50.0))
    rows.append(_row("none", "paper", 0, status="no_path", solved=False, time_s=0.02, expansions=0))
    rows.append(_row("none", "ompl:RRTConnect", 0, status="limit_reached", solved=False, time_s=30.0, ompl_status=4))
    rows.append(_row("none", "fast", 0, status="killed", solved=False, time_s=40.0))
    return rows


SPECS = parse_specs(["paper", "fast", "ompl:RRTConnect"])


def test_csv_round_trip(tmp_path: Path) -> None:
    rows = _rows()
    path = write_csv(rows, tmp_path / "r.csv")
    back = read_csv(path)
    assert list(back[0].keys()) == list(RUN_FIELDS)
    assert len(back) == len(rows)
    assert [r["planner"] for r in back] == [r["planner"] for r in rows]
    assert float(back[0]["time_s"]) == 1.0


def test_summary_medians_and_ratios() -> None:
    s = {(x["scenario"], x["planner"]): x for x in summarize(_rows())}
    paper, fast, rrt = s[("gap", "paper")], s[("gap", "fast")], s[("gap", "ompl:RRTConnect")]
    assert paper["time_s"] == 2.0 and paper["expansions"] == 400
    assert paper["us_per_expansion"] == 5000.0  # 1e6 s per 200 ... per 1000: all 5000 us
    assert fast["per_exp_vs_paper"] == pytest.approx(5000.0 / 20.0)
    assert fast["per_exp_vs_paper_search"] == pytest.approx(5000.0 / 10.0)
    assert paper["module_travel"] == 101.0
    assert (rrt["solved"], rrt["runs"]) == (1, 3)
    assert rrt["module_travel"] == 300.0  # over the one solved run only
    assert rrt["time_s"] == 30.0 and rrt["per_exp_vs_paper"] is None
    assert s[("none", "paper")]["statuses"] == {"no_path": 1}


def test_targets_state_met_and_not_met() -> None:
    rows = _rows()
    text = "\n".join(targets(summarize(rows)))
    assert "`fast` vs `paper` on gap, target ×300: total time: 5,000 µs ÷ 20.0 µs = ×250 (NOT met)" in text
    assert "search only: 5,000 µs ÷ 10.0 µs = ×500 (met)" in text
    assert "success on gap: `fast` 3/3 vs best OMPL 33%" in text
    assert "none: every OMPL planner failed" in text and "no_path" in text
    for r in rows:
        if r["planner"] == "fast" and r["scenario"] == "gap":
            r["us_per_expansion"] = 10.0
    assert "total time: 5,000 µs ÷ 10.0 µs = ×500 (met)" in "\n".join(targets(summarize(rows)))


def test_markdown_has_one_line_per_scenario_and_planner() -> None:
    md = markdown_report(_rows(), META, ["a note"])
    table = [ln for ln in md.splitlines() if ln.startswith("| ")]
    assert len(table) == 1 + 6  # header + 2 scenarios x 3 planners
    assert "| gap | `paper` | 3/3 | solved 3 | 2.00 | 400 | 5,000 | 5,000 | ×1.00 / ×1.00 |" in md
    assert "| gap | `ompl:RRTConnect` | 1/3 | limit 2, solved 1 |" in md
    assert "Command: `drina bench x`" in md and "- a note" in md


def test_log_follows_the_grammar(read_log: Any) -> None:
    rows = _rows()
    text = ompl_log_text("gap", rows, SPECS, META, properties={"modules": 4, "resolution": 5.0})
    log = read_log(text)
    assert log["library"] == "drina" and log["experiment"] == "drina-bench-gap"
    assert log["experiment_properties"] == {"modules": ("INTEGER", 4.0), "resolution": ("REAL", 5.0)}
    assert (log["hostname"], log["seed"], log["time_limit"], log["runs_per_planner"]) == ("host", 1, 30.0, 3)
    assert log["enums"]["status"][6] == "Exact solution" and len(log["enums"]["status"]) == 10
    names = [p["name"] for p in log["planners"]]
    assert names == ["drina_paper", "drina_fast", "geometric_RRTConnect"]
    for p in log["planners"]:
        assert [n for n, _ in p["properties"]] == sorted(n for n, _ in LOG_RUN_PROPERTIES)
        assert len(p["runs"]) == 3
    paper, _fast, rrt = log["planners"]
    assert [r["time"] for r in paper["runs"]] == [1.0, 2.0, 10.0]
    assert [r["solved"] for r in rrt["runs"]] == [1.0, 0.0, 0.0]
    assert [r["status"] for r in rrt["runs"]] == [6.0, 4.0, 4.0]
    assert rrt["runs"][0]["time"] == 2.5 and rrt["runs"][0]["simplification time"] == 0.5
    assert rrt["runs"][1]["module travel"] is None
    assert paper["runs"][0]["solution segments"] == 10.0
    assert paper["common"]["engine"] == "paper" and rrt["common"]["planner"] == "RRTConnect"


def test_log_of_failures(read_log: Any) -> None:
    log = read_log(ompl_log_text("none", _rows(), SPECS, META))
    by = {p["name"]: p["runs"][0] for p in log["planners"]}
    assert by["drina_paper"]["status"] == 9.0  # Infeasible: no_path
    assert by["drina_fast"]["status"] == 7.0  # Crash: killed at the hard limit
    assert by["geometric_RRTConnect"]["status"] == 4.0  # Timeout
    assert "experiment_properties" in log and log["experiment_properties"] == {}


def test_the_reader_rejects_broken_logs(read_log: Any) -> None:
    good = ompl_log_text("gap", _rows(), SPECS, META)
    read_log(good)
    broken = [
        good.replace("Experiment drina-bench-gap", "Experiment drina bench gap"),
        good.replace(" seconds per run", " s per run"),
        good.replace("1 enum type", "one enum type"),
        good.replace("; \n", ";\n", 1),
        good.replace("3 runs\n", "4 runs\n", 1),
        good.rstrip("\n"),
        good.replace("\n.\n", "\n", 1),
    ]
    for text in broken:
        with pytest.raises(AssertionError):
            read_log(text)


def _ompl_stats_module() -> Any:
    """OMPL's own log parser (ompl/_benchmark_statistics.py), loaded without OMPL's compiled bindings."""
    spec = importlib.util.find_spec("ompl")
    if spec is None or not spec.submodule_search_locations:
        pytest.skip("ompl is not installed")
    path = Path(list(spec.submodule_search_locations)[0]) / "_benchmark_statistics.py"
    if not path.is_file():
        pytest.skip("this ompl has no _benchmark_statistics.py")
    mod_spec = importlib.util.spec_from_file_location("_drina_test_ompl_stats", path)
    assert mod_spec and mod_spec.loader
    mod = importlib.util.module_from_spec(mod_spec)
    mod_spec.loader.exec_module(mod)
    return mod


def test_ompl_benchmark_statistics_reads_the_logs(tmp_path: Path) -> None:
    stats = _ompl_stats_module()
    paths = write_ompl_logs(_rows(), SPECS, META, tmp_path / "ompl", properties={"gap": {"modules": 4}})
    db = tmp_path / "bench.db"
    stats.readBenchmarkLog(str(db), [str(p) for p in paths], False)
    stats.computeViews(str(db), False)
    con = sqlite3.connect(db)
    exps = con.execute("SELECT name, timelimit, runcount, version, hostname FROM experiments ORDER BY id").fetchall()
    assert exps == [("drina-bench-gap", 30.0, 3, "drina 0.1.0", "host"), ("drina-bench-none", 30.0, 1, "drina 0.1.0", "host")]
    assert con.execute("SELECT modules FROM experiments WHERE name = 'drina-bench-gap'").fetchone() == (4,)
    configs = [r[0] for r in con.execute("SELECT name FROM plannerConfigs ORDER BY id")]
    assert configs == ["drina_paper", "drina_fast", "geometric_RRTConnect"]
    runs = con.execute(
        "SELECT plannerConfigs.name, runs.time, runs.solved, runs.status, runs.module_travel FROM runs "
        "JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id JOIN experiments ON runs.experimentid = experiments.id "
        "WHERE experiments.name = 'drina-bench-gap' ORDER BY runs.id"
    ).fetchall()
    assert len(runs) == 9
    assert runs[0] == ("drina_paper", 1.0, 1, 6, 100.0)
    assert runs[7][0] == "geometric_RRTConnect" and runs[7][2:4] == (0, 4) and runs[7][4] is None
    best = con.execute("SELECT * FROM bestPlannerConfigs").fetchall()
    assert len(best) == 3
