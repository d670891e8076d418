"""``drina bench`` end to end on the tiny scenario: CSV, Markdown and OMPL log; bad input."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from drina.bench.report import read_csv
from drina.bench.runner import cpu_times, steal_share
from drina.cli import EXIT_BAD_INPUT, main
from drina.errors import InputError
from drina.planner import plan
from drina.scenario import load_scenario


def test_tiny_bench_paper_end_to_end(tiny_scenario: Path, tmp_path: Path, read_log: Any) -> None:
    out = tmp_path / "out"
    code = main(["bench", str(tiny_scenario), "--planners", "paper", "--reps", "1", "--time-limit", "20",
                 "--out", str(out), "-q"])
    assert code == 0
    rows = read_csv(out / "results.csv")
    assert len(rows) == 1
    r = rows[0]
    reference = plan(load_scenario(tiny_scenario), engine="paper")
    assert (r["scenario"], r["planner"], r["status"], r["solved"], r["verified"]) == ("tiny", "paper", "solved", "True", "True")
    assert int(r["expansions"]) == reference.stats["expansions"] > 0
    assert float(r["module_travel"]) == pytest.approx(reference.cost["module_travel"], abs=1e-5)
    assert 0 < float(r["time_s"]) < 20
    assert float(r["us_per_expansion"]) == pytest.approx(1e6 * float(r["time_s"]) / int(r["expansions"]), rel=1e-3)
    assert 5 < float(r["peak_rss_mb"]) < 2000
    bound = float(r["lower_bound"])
    assert 0 < bound <= float(r["module_travel"]) + 1e-6
    assert float(r["travel_ratio"]) == pytest.approx(float(r["module_travel"]) / bound, rel=1e-5)
    md = (out / "results.md").read_text()
    assert "| tiny | `paper` | 1/1 | solved 1 |" in md
    assert "--planners paper" in md
    log = read_log((out / "ompl" / "tiny.log").read_text())
    assert [p["name"] for p in log["planners"]] == ["drina_paper"]
    run = log["planners"][0]["runs"][0]
    assert run["solved"] == 1.0 and run["expansions"] == float(r["expansions"])
    assert log["experiment_properties"]["modules"] == ("INTEGER", 2.0)
    meta = json.loads((out / "meta.json").read_text())
    assert meta["runs"] == 1 and meta["cores"] >= 1
    if Path("/proc/stat").exists():
        assert 0.0 <= meta["cpu_steal"] <= 1.0
        assert "CPU steal" in md
        assert 0.0 <= float(r["cpu_steal"]) <= 1.0


def test_steal_share_is_the_steal_column_over_all_time() -> None:
    before = [100, 0, 50, 800, 0, 0, 0, 50, 0, 0]
    after = [300, 0, 100, 1000, 0, 0, 0, 250, 0, 0]  # +200 user, +50 system, +200 idle, +200 steal
    assert steal_share(before, after) == pytest.approx(200 / 650, abs=1e-3)
    assert steal_share(None, after) is None
    assert steal_share(before, before) is None
    times = cpu_times()
    assert times is None or (len(times) >= 4 and all(v >= 0 for v in times))


@pytest.mark.parametrize(
    "argv",
    [
        ["bench", "no-such-scenario"],
        ["bench", "TINY", "--planners", "nosuchengine"],
        ["bench", "TINY", "--planners", "ompl:Foo"],
        ["bench", "TINY", "--planners", "fast:w=0"],
        ["bench", "TINY", "--reps", "0"],
    ],
)
def test_bad_input_exits_2(argv: list[str], tiny_scenario: Path, tmp_path: Path) -> None:
    argv = [str(tiny_scenario) if a == "TINY" else a for a in argv] + ["--out", str(tmp_path / "o"), "-q"]
    with pytest.raises(SystemExit) as exc:
        raise SystemExit(main(argv))
    assert exc.value.code == EXIT_BAD_INPUT
    assert not (tmp_path / "o" / "results.csv").exists()


def test_a_requested_ompl_spec_without_ompl_stops_before_any_run(monkeypatch: pytest.MonkeyPatch, tiny_scenario: Path,
                                                                   tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    import drina.bench.commands as commands

    monkeypatch.setattr(commands, "ompl_importable", lambda python=None: False)
    with pytest.raises(InputError, match="drina\\[ompl\\]"):
        commands.choose_specs(["paper", "ompl:RRTConnect"], False, [])
    out = tmp_path / "o"
    code = main(["bench", str(tiny_scenario), "--planners", "fast", "ompl:KPIECE1", "--out", str(out), "-q"])
    err = capsys.readouterr().err.strip()
    assert code == EXIT_BAD_INPUT and not out.exists()
    assert len(err.splitlines()) == 1 and "ompl:KPIECE1" in err and "pip install 'drina[ompl]'" in err
    notes: list[str] = []
    defaults = commands.choose_specs(None, False, notes)  # the defaults leave OMPL out, with a note
    assert defaults and not any(s.is_ompl for s in defaults)
    assert "paper" in [s.text for s in defaults] and len(notes) == 1 and "drina[ompl]" in notes[0]


def test_an_ompl_planner_the_bindings_lack_stops_before_any_run(monkeypatch: pytest.MonkeyPatch) -> None:
    import drina.bench.commands as commands

    monkeypatch.setattr(commands, "ompl_importable", lambda python=None: True)
    monkeypatch.setattr(commands, "ompl_planners_missing", lambda names, python=None: [n for n in names if n == "STRIDE"])
    assert [s.name for s in commands.choose_specs(["fast", "ompl:KPIECE1"], False, [])] == ["fast", "KPIECE1"]
    with pytest.raises(InputError, match="no Python binding for STRIDE"):
        commands.choose_specs(["fast", "ompl:STRIDE"], False, [])


def test_a_spec_option_its_engine_does_not_take_fails_before_any_run() -> None:
    import drina.bench.commands as commands

    with pytest.raises(InputError, match="takes no option frobnicate"):
        commands.choose_specs(["fast", "fast:a=true,frobnicate=1"], False, [])
    with pytest.raises(InputError, match="engine 'paper' takes no option anytime"):
        commands.choose_specs(["paper:a=true"], False, [])
    assert [s.text for s in commands.choose_specs(["fast:a=true,shortcut=false", "paper:w=2"], False, [])] == \
        ["fast:a=true,shortcut=false", "paper:w=2"]
