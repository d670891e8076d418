"""Plans to draw: one really planned (open-space, once per session) and synthetic ones built directly."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import drina
from drina.plan import Plan


@pytest.fixture(scope="session")
def open_space_problem() -> drina.Problem:
    return drina.load_scenario("open-space")


@pytest.fixture(scope="session")
def planned(open_space_problem: drina.Problem) -> Plan:
    """A real plan of the shipped open-space scenario (a few seconds with the paper engine)."""
    plan = drina.plan(open_space_problem)
    assert plan.solved, plan.message
    return plan


@pytest.fixture(scope="session")
def plan_file(planned: Plan, tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("plans") / "open-space.plan.json"
    planned.save(path)
    return path


def synthetic_plan(states: int = 60, *, goals: int = 2, scenario: str = "narrow-gap") -> Plan:
    """A plan that drives the four-module robot along y = 40 while it turns: not collision-checked, for drawing only."""
    problem = drina.load_scenario(scenario)
    robot = problem.robot
    t = np.linspace(0.0, 1.0, states)
    xs = 30.0 + 100.0 * t
    ys = 40.0 + 5.0 * np.sin(2 * np.pi * t)
    o = np.array(robot.shapes["O"])
    i_shape = np.array(robot.shapes["I"])
    mix = np.sin(np.pi * t)[:, None]
    qs = o[None, :] * (1 - mix) + i_shape[None, :] * mix
    bounds = np.linspace(0, states - 1, goals + 1).round().astype(int)
    segments = [(g, int(bounds[g]), int(bounds[g + 1])) for g in range(goals)]
    return Plan(
        scenario=problem.name,
        status="solved",
        robot=robot,
        xs=xs,
        ys=ys,
        qs=qs,
        segments=segments,
        stats={"engine": "synthetic", "time_s": 0.5, "expansions": 1},
        source=str(Path(problem.source).resolve()),
    )


@pytest.fixture
def synthetic() -> Plan:
    return synthetic_plan()
