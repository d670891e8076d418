"""Small worlds for drina simulate: coarse grids (5 cm, 45 degrees) so that a run takes a fraction of a second."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
import yaml

import drina


def scenario(**changes: Any) -> dict:
    """A corridor 160 x 80 cm, the O-shaped robot from the left to the right, nothing known in the way."""
    data: dict[str, Any] = {
        "format": "drina-scenario/1",
        "name": "sim",
        "robot": {"modules": 4, "side": 10},
        "map": {"size": [160, 80], "resolution": 5, "inflation": 2, "obstacles": []},
        "start": {"x": 30, "y": 40, "shape": "O"},
        "goals": [{"x": 130, "y": 40, "shape": "O"}],
        "planner": {"angle_step": 45, "weight": 3, "time_limit": 20},
        "sensor": {"range": 30},
    }
    for key, value in changes.items():
        if key in ("unknown_obstacles", "moving_obstacles", "obstacles"):
            data["map"][key] = value
        else:
            data[key] = value
    return data


def write(tmp_path: Path, data: dict, name: str = "sim.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(json.loads(json.dumps(data)), default_flow_style=None, sort_keys=False))
    return path


@pytest.fixture
def load(tmp_path: Path):  # noqa: ANN201 - a factory of problems
    def make(**changes: Any) -> drina.Problem:
        return drina.load_scenario(write(tmp_path, scenario(**changes)))

    return make
