"""Real plans to smooth and time: two shipped scenarios, planned once per session."""

from __future__ import annotations

import pytest

import drina
from drina.plan import Plan


def _planned(name: str) -> tuple[Plan, drina.Problem]:
    problem = drina.load_scenario(name)
    plan = drina.plan(problem)
    assert plan.solved, plan.message
    return plan, problem


@pytest.fixture(scope="session")
def narrow_gap() -> tuple[Plan, drina.Problem]:
    """O -> I -> O through a 16 cm gap, on a coarse lattice (5 cm, 45 degrees): big corners to round."""
    return _planned("narrow-gap")


@pytest.fixture(scope="session")
def case1() -> tuple[Plan, drina.Problem]:
    """The paper's case 1 (1 cm, 5 degrees): staircases and hinge reversals to remove."""
    return _planned("paper-case1")
