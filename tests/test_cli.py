"""drina plan on the shipped scenarios, and its exit codes."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

import drina
from drina.cli import main
from drina.scenario import scenario_path
from drina.validate import validate_plan


def run(*args):
    return subprocess.run([sys.executable, "-m", "drina.cli", *args], capture_output=True, text=True)


@pytest.mark.parametrize("name,code", [("open-space", 0), ("narrow-gap", 0), ("no-path", 1)])
def test_shipped_scenarios(tmp_path, name, code):
    out = tmp_path / "plan.json"
    r = run("plan", name, "-o", str(out))
    assert r.returncode == code, r.stderr
    d = json.loads(out.read_text())
    assert d["format"] == "drina-plan/1" and d["scenario"] == name
    if code == 0:
        assert d["status"] == "solved"
        assert validate_plan(d, drina.load_scenario(name)) == []
    else:
        assert d["status"] == "no_path"
    assert r.stderr == ""  # not a terminal: no progress output


def test_overrides(tmp_path):
    out = tmp_path / "p.json"
    assert main(["plan", "narrow-gap", "-o", str(out), "--max-expansions", "3", "--quiet"]) == 1
    d = json.loads(out.read_text())
    assert d["status"] == "limit_reached" and d["stats"]["expansions"] <= 3


def test_resolution_and_angle_step_overrides(tmp_path):
    out = tmp_path / "p.json"
    code = main(["plan", "open-space", "-o", str(out), "--resolution", "2", "--angle-step", "15", "--quiet"])
    assert code == 0
    d = json.loads(out.read_text())
    assert d["stats"]["resolution"] == 2 and d["stats"]["angle_step"] == 15
    assert all(abs(b["x"] - a["x"]) in (0, 2) for a, b in zip(d["states"], d["states"][1:]))


@pytest.mark.parametrize("args", [["plan", "open-space", "--time-limit", "0"], ["plan", "open-space", "--weight", "x"],
                                  ["plan", "nowhere-such"], ["frobnicate"]])
def test_bad_arguments_exit_2(tmp_path, args):
    r = run(*args, "-o", str(tmp_path / "p.json")) if args[0] == "plan" else run(*args)
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr
    assert not (tmp_path / "p.json").exists()


def test_python_api_three_lines(tmp_path):
    plan = drina.plan(drina.load_scenario("open-space"))
    plan.save(tmp_path / "open-space.plan.json")
    assert json.loads((tmp_path / "open-space.plan.json").read_text())["status"] == "solved"


def test_engine_options_on_the_command_line(tmp_path):
    out = tmp_path / "p.json"
    code = main(["plan", "open-space", "-o", str(out), "--quiet", "--anytime", "--time-limit", "2",
                 "--set", "successors=single", "--set", "shortcut=false"])
    assert code == 0
    d = json.loads(out.read_text())
    seg = d["stats"]["segments"][0]
    assert seg["successors"] == "single" and seg["anytime"] is True
    assert "shortcut" not in seg  # shortcut=false was read as a boolean, not as the word "false"
    assert validate_plan(d, drina.load_scenario("open-space")) == []


@pytest.mark.parametrize("args,says", [(["--set", "frobnicate=1"], "frobnicate"), (["--set", "weight"], "KEY=VALUE"),
                                       (["--engine", "paper", "--anytime"], "anytime"),
                                       (["--set", "successors=spiral"], "spiral")])
def test_bad_engine_options_exit_2(tmp_path, args, says):
    r = run("plan", "open-space", "-o", str(tmp_path / "p.json"), *args)
    assert r.returncode == 2, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr and says in r.stderr
    assert not (tmp_path / "p.json").exists()


@pytest.mark.parametrize("option,field", [("weight: abc", "planner.weight"),
                                          ("anytime: maybe", "planner.anytime"),
                                          ("shortcut: 3", "planner.shortcut"),
                                          ("max_memory_gb: 0", "planner.max_memory_gb"),
                                          ("successors: sometimes", "planner.successors"),
                                          ("refine: true", "planner.refine"),
                                          ("engine: paper, weight: -2", "planner.weight"),
                                          ("engine: paper, weight: abc", "planner.weight")])
def test_bad_engine_options_in_a_scenario_name_the_file_and_field(tmp_path, option, field):
    text = (scenario_path("paper-fig6-n2")).read_text()
    assert "planner:" not in text  # the shipped scenarios run the engine's defaults
    bad = tmp_path / "bad.yaml"
    bad.write_text(text + f"planner: {{angle_step: 5, {option}}}\n")
    r = run("plan", str(bad), "-o", str(tmp_path / "p.json"))
    assert r.returncode == 2, r.stderr
    line = r.stderr.strip()
    assert len(line.splitlines()) == 1 and "Traceback" not in line
    assert "bad.yaml" in line and field in line
    assert not (tmp_path / "p.json").exists()


# -- one error path for every command (issue 22) -------------------------------------------------------------------
def _command(monkeypatch, run):
    from drina import cli

    monkeypatch.setitem(cli.COMMANDS, "boom", ("a command that fails", lambda p: None, run))


def test_an_internal_error_is_one_line_and_debug_shows_the_traceback(monkeypatch, capsys):
    def run(args):
        raise RuntimeError("kaput\nsecond line")

    _command(monkeypatch, run)
    assert main(["boom"]) == 3
    err = capsys.readouterr().err
    assert err.splitlines() == ["drina: internal error: RuntimeError: kaput (run again with --debug for the traceback)"]
    assert main(["boom", "--debug"]) == 3
    err = capsys.readouterr().err
    assert "Traceback (most recent call last)" in err and err.strip().endswith("drina: internal error: RuntimeError: kaput")


def test_a_refused_input_prints_one_line_even_after_warnings(monkeypatch, capsys):
    import warnings

    import numpy as np

    from drina.errors import InputError

    def run(args):
        np.float64(1.0) / np.float64(0.0)  # a numpy RuntimeWarning
        warnings.warn("something odd", UserWarning, stacklevel=1)
        raise InputError("is wrong", field="x", file="f.yaml")

    _command(monkeypatch, run)
    assert main(["boom"]) == 2
    assert capsys.readouterr().err.splitlines() == ["drina: error: f.yaml: x: is wrong"]


def test_warnings_of_a_run_that_goes_on_are_shown(monkeypatch, capsys):
    import warnings

    def run(args):
        warnings.warn("something odd", UserWarning, stacklevel=1)
        return 0

    _command(monkeypatch, run)
    assert main(["boom"]) == 0
    assert "something odd" in capsys.readouterr().err


def test_a_closed_pipe_is_quiet(tmp_path):
    r = subprocess.run(f"{sys.executable} -m drina.cli scenarios | head -1", shell=True, capture_output=True, text=True)
    assert r.stdout.count("\n") == 1 and r.stderr == ""


def test_plan_checks_its_output_before_the_search(tmp_path, capsys):
    import yaml

    scenario = tmp_path / "s.yaml"
    text = (scenario_path("open-space")).read_text()
    scenario.write_text(text)
    for out, problem in ((scenario, "one of the command's inputs"), (tmp_path, "is a folder"),
                         (tmp_path / "no" / "p.json", "does not exist"), (Path("/dev/full"), "not a regular file")):
        assert main(["plan", str(scenario), "-o", str(out), "--max-expansions", "1"]) == 2
        err = capsys.readouterr().err
        assert len(err.splitlines()) == 1 and problem in err and str(out) in err
    assert scenario.read_text() == text
    d = yaml.safe_load(text)
    d["name"] = "../../x"
    scenario.write_text(yaml.safe_dump(d))
    assert main(["plan", str(scenario), "--resolution", "1e308"]) == 2
    assert "--resolution: must be in (0, 80]" in capsys.readouterr().err


def test_the_default_plan_name_comes_from_the_scenario_file(tmp_path, monkeypatch):
    import yaml

    d = yaml.safe_load(scenario_path("open-space").read_text())
    d["name"] = "../../x"
    work = tmp_path / "a" / "b"
    work.mkdir(parents=True)
    (work / "room.yaml").write_text(yaml.safe_dump(d))
    monkeypatch.chdir(work)
    assert main(["plan", "room.yaml", "--quiet", "--max-expansions", "1"]) == 1
    assert sorted(p.name for p in work.iterdir()) == ["room.plan.json", "room.yaml"]
    assert not list(tmp_path.glob("*.json"))


@pytest.mark.parametrize("flag,value,problem", [
    ("--angle-step", "0.001", r"must be in [0.01, 360]"), ("--time-limit", "1e308", "must be in (0, 1e+07]"),
    ("--max-expansions", "9" * 30, "30 digits"), ("--max-memory-gb", "0.001", "from 0.01 to 1024"),
])
def test_planning_flags_out_of_range_name_the_flag(tmp_path, capsys, flag, value, problem):
    assert main(["plan", "open-space", "-o", str(tmp_path / "p.json"), flag, value]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"drina: error: {flag}: ") and problem in err and len(err.splitlines()) == 1
    assert not (tmp_path / "p.json").exists()


def test_max_memory_gb_is_the_budget_s_for_every_engine(tmp_path, capsys):
    out = tmp_path / "p.json"
    assert main(["plan", "open-space", "-o", str(out), "--engine", "paper", "--max-memory-gb", "2", "-q",
                 "--max-expansions", "1"]) == 1
    assert "ignored_options" not in json.loads(out.read_text())["stats"]
    assert main(["plan", "open-space", "-o", str(out), "--resolution", "0.05", "--max-memory-gb", "0.05"]) == 2
    assert "map.resolution: a grid of 2401 x 1601 positions" in capsys.readouterr().err


def test_scenarios_lists_each_with_its_first_sentence(capsys):
    assert main(["scenarios"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == len(drina.shipped_scenarios())
    name, summary, path = lines[0].split("\t")
    assert name == "narrow-gap" and summary.startswith("A shape change to pass a narrow gap") and path.endswith(".yaml")


def test_a_scenario_given_as_a_plan_gets_a_hint(tmp_path, capsys):
    assert main(["plot", str(scenario_path("narrow-gap")), "-o", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "is a scenario, not a plan file" in err and "drina plan" in err
    assert not (tmp_path / "x.png").exists()
