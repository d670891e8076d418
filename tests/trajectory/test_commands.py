"""``drina export``: exit codes and one-line errors; limits from the scenario."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from drina.cli import main
from drina.scenario import scenario_path


def _run(capsys: pytest.CaptureFixture, *argv: str) -> tuple[int, str]:
    code = main(["export", *argv])
    err = capsys.readouterr().err
    return code, err


def _one_line_error(err: str, *words: str) -> None:
    assert err.count("\n") == 1 and err.startswith("drina: error: ") and "Traceback" not in err
    for w in words:
        assert w in err


def _edited(case1_file: Path, tmp_path: Path, change) -> Path:  # noqa: ANN001
    data = json.loads(case1_file.read_text())
    change(data)
    path = tmp_path / "edited.plan.json"
    path.write_text(json.dumps(data))
    return path


def test_a_plan_that_is_not_solved_exits_2(case1_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    def unsolved(d: dict) -> None:
        d.update(status="limit_reached", states=[], segments=[])
    plan = _edited(case1_file, tmp_path, unsolved)
    code, err = _run(capsys, str(plan), "-o", str(tmp_path / "t.csv"))
    assert code == 2
    _one_line_error(err, "limit_reached", "--partial", "status")
    code, err = _run(capsys, str(plan), "-o", str(tmp_path / "t.csv"), "--partial")
    assert code == 2
    _one_line_error(err, "no states")
    assert not (tmp_path / "t.csv").exists()


def test_a_partial_leg_needs_partial(case1_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    def partial(d: dict) -> None:
        d["stats"]["segments"] = [{"goal": 0, "status": "limit_reached"}]
    plan = _edited(case1_file, tmp_path, partial)
    code, err = _run(capsys, str(plan), "-o", str(tmp_path / "t.json"))
    assert code == 2
    _one_line_error(err, "goal 0", "--partial")
    assert _run(capsys, str(plan), "-o", str(tmp_path / "t.json"), "--partial", "-q") == (0, "")
    assert json.loads((tmp_path / "t.json").read_text())["format"] == "drina-trajectory/1"


def test_bad_suffix_and_overwriting_the_plan(case1_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    code, err = _run(capsys, str(case1_file), "-o", str(tmp_path / "t.txt"))
    assert code == 2
    _one_line_error(err, "--output", ".txt")
    code, err = _run(capsys, str(case1_file), "-o", str(case1_file.with_suffix(".json")))
    assert code == 2
    _one_line_error(err, "overwrite")


def _scenario_with(tmp_path: Path, **limits: float) -> Path:
    data = yaml.safe_load(scenario_path("paper-case1").read_text())
    data["robot"]["limits"] = limits
    path = tmp_path / "limited.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize("field", ["speed", "hinge_rate"])
def test_limits_that_cannot_be_met_exit_2(field: str, case1_file: Path, tmp_path: Path,
                                         capsys: pytest.CaptureFixture) -> None:
    scenario = _scenario_with(tmp_path, **{field: 0})
    code, err = _run(capsys, str(case1_file), "-o", str(tmp_path / "t.csv"), "--scenario", str(scenario))
    assert code == 2
    _one_line_error(err, f"robot.limits.{field}", "limited.yaml")


def test_the_scenarios_limits_are_kept(case1_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    scenario = _scenario_with(tmp_path, speed=8, hinge_rate=12)
    out = tmp_path / "slow.csv"
    assert _run(capsys, str(case1_file), "-o", str(out), "--scenario", str(scenario), "-q", "--rate", "10")[0] == 0
    with open(out, newline="") as f:
        r = csv.reader(f)
        header = next(r)
        rows = np.array([[float(v) for v in row] for row in r])
    col = {name: rows[:, k] for k, name in enumerate(header)}
    speeds = np.max([np.hypot(col[f"m{i}_vx"], col[f"m{i}_vy"]) for i in range(1, 5)], axis=0)
    assert 7.5 < speeds.max() <= 8 + 1e-5
    assert np.abs(np.diff(col["q3"]) / np.diff(col["t"])).max() <= 12 * 1.001
    assert np.diff(col["t"])[:-1] == pytest.approx(0.1, abs=1e-6)
