"""``drina show``: a scenario drawn before planning (map, inflation, poses), and why a pose would be refused."""

from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image

from drina.cli import main
from drina.scenario import load_scenario
from drina.viz.show import pose_problems, scenario_title, show_scenario


def test_show_draws_the_map_and_the_poses(tmp_path: Path) -> None:
    out = show_scenario("narrow-gap", tmp_path / "map.png")
    img = np.asarray(Image.open(out).convert("RGB"))
    assert img.shape[0] > 300 and img.shape[1] > 600
    assert (np.abs(img.astype(int) - [74, 74, 74]).sum(axis=2) < 30).any()  # obstacle grey drawn
    assert (np.abs(img.astype(int) - [200, 200, 200]).sum(axis=2) < 30).any()  # the inflation band
    assert scenario_title(load_scenario("narrow-gap")).startswith("narrow-gap: scenario (not planned)\n160 x 80 cm")


def test_show_names_a_pose_the_planner_would_refuse(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    scenario = {"format": "drina-scenario/1", "robot": {"modules": 4, "side": 10},
                "map": {"size": [120, 80], "obstacles": [[[55, 0], [65, 0], [65, 15], [55, 15]]]},
                "start": {"x": 30, "y": 40, "shape": "O"}, "goals": [{"x": 60, "y": 12, "shape": "O"}]}
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(scenario))
    assert pose_problems(load_scenario(path)) == ["goal collides: module 1 hits an obstacle (with its inflation)"]
    assert main(["show", str(path), "-o", str(tmp_path / "s.svg")]) == 0
    assert "goal collides" in capsys.readouterr().out
    assert (tmp_path / "s.svg").read_text().lstrip().startswith("<?xml")
    assert main(["show", str(path), "-o", str(path)]) == 2  # never over its input
    assert main(["show", str(path), "-o", str(tmp_path / "s.gif")]) == 2
    assert yaml.safe_load(path.read_text()) == scenario
