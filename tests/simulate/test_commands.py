"""drina simulate on the command line: exit codes, one line for bad input, the plan file it writes."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

import drina
from drina.cli import main
from drina.plan import Plan
from drina.simulate.check import run_problems
from tests.simulate.conftest import scenario, write

WALL = [[80, 0], [90, 0], [90, 50], [80, 50]]
BOX = [[60, 30], [70, 30], [70, 50], [60, 50]]


def test_a_run_writes_a_plan_file_of_what_was_driven(tmp_path, capsys):
    path = write(tmp_path, scenario(unknown_obstacles=[WALL]))
    out = tmp_path / "any name.json"  # -o takes any file name
    assert main(["simulate", str(path), "-o", str(out), "--time-limit", "5"]) == 0
    err = capsys.readouterr().err
    assert "sensed map.unknown_obstacles[0]" in err and "replanned" in err and "reached goal 1 of 1" in err
    data = json.loads(out.read_text())
    assert data["format"] == "drina-plan/1" and data["status"] == "solved"
    assert data["stats"]["replans"] >= 1 and len(data["stats"]["replan_s"]) == data["stats"]["replans"]
    assert {e["event"] for e in data["stats"]["events"]} >= {"planned", "sensed", "replanned", "reached"}
    assert run_problems(data, drina.load_scenario(path), sample_mm=2.0) == []
    plan = Plan.load(out)  # a plan file like any other: the viewer and the plotter read it
    assert len(plan) == len(data["states"])


def test_a_sealed_way_exits_1_with_the_reason(tmp_path, capsys):
    path = write(tmp_path, scenario(unknown_obstacles=[[[80, 0], [90, 0], [90, 80], [80, 80]]]))
    out = tmp_path / "run.plan.json"
    assert main(["simulate", str(path), "-o", str(out), "--quiet"]) == 1
    assert capsys.readouterr().out == ""
    data = json.loads(out.read_text())
    assert data["status"] == "no_path" and data["message"].startswith("no path remains")


@pytest.mark.parametrize("changes,field", [
    ({"moving_obstacles": [{"polygon": BOX}]}, "map.moving_obstacles[0]"),
    ({"sensor": {"range": -5}}, "sensor.range"),
    ({"unknown_obstacles": [[[25, 35], [35, 35], [35, 45], [25, 45]]]}, "map.unknown_obstacles[0]"),
])
def test_bad_input_is_one_line_naming_the_file_and_the_field(tmp_path, capsys, changes, field):
    path = write(tmp_path, scenario(**changes))
    out = tmp_path / "run.plan.json"
    assert main(["simulate", str(path), "-o", str(out)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and str(path) in lines[0] and f": {field}: " in lines[0]
    assert not out.exists()


def test_the_output_is_never_an_input(tmp_path, capsys):
    path = write(tmp_path, scenario())
    before = path.read_text()
    assert main(["simulate", str(path), "-o", str(path)]) == 2
    assert "never writes over an input" in capsys.readouterr().err
    assert path.read_text() == before


def test_no_traceback_from_a_process(tmp_path):
    path = write(tmp_path, scenario(moving_obstacles=[{"polygon": BOX}]))
    r = subprocess.run([sys.executable, "-m", "drina.cli", "simulate", str(path), "-o", str(tmp_path / "r.json")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.strip() == (f"drina: error: {path}: map.moving_obstacles[0]: needs either a velocity [vx, vy] "
                                "or a path of [x, y, t] points, got neither")
