"""A sample of generated worlds (a few seconds' worth): every plan is what the world expects, and valid."""

from __future__ import annotations

from pathlib import Path

import pytest

import drina
from drina.problem import Limits
from drina.validate import validate_plan

WORLDS = sorted((Path(__file__).parent / "worlds").glob("*.yaml"))


@pytest.mark.parametrize("path", WORLDS, ids=[p.stem for p in WORLDS])
def test_the_default_answers_what_the_world_expects_with_a_valid_plan(path: Path) -> None:
    problem = drina.load_scenario(path).with_settings(limits=Limits(60.0, 10**8))
    assert problem.expect in ("solved", "no_path") and problem.world_family
    plan = drina.plan(problem)
    assert plan.status == problem.expect, plan.message
    if plan.solved:
        assert validate_plan(plan, problem) == []
        assert plan.stats["expansions"] <= problem.limits.max_expansions
