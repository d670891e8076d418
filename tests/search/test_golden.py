"""Golden tests: the default search's expansions and module travel on fixed worlds, pinned.

As Nav2 Smac's tests pin expansion counts (``EXPECT_EQ(num_it, 2414)``), a
change of the default search's behaviour shows here in review, without
timing anything.  The search's course does not depend on the machine's
speed (its turns and probations are counted in work, not seconds), so the
counts are exact.  When a change is meant to alter them, update the table
with the new figures and say why in the commit.

The generated worlds are kept as files (``worlds/``), so that a new release of
the geometry library cannot change them; ``worlds/README.md`` says where each
came from.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import drina
from drina.problem import Limits
from drina.validate import validate_plan

WORLDS = Path(__file__).parent / "worlds"

#: scenario (shipped name or file in worlds/) -> (status, expansions, module travel, the search that won)
GOLDEN: dict[str, tuple[str, int, float | None, str]] = {
    "narrow-gap": ("solved", 39, 663.383, "forward"),
    "paper-case1": ("solved", 217, 546.914, "forward"),
    "paper-fig5c": ("solved", 2919, 2619.844, "forward"),
    "paper-fig6-n5": ("solved", 391, 897.931, "forward"),
    "no-path": ("no_path", 0, None, ""),
    "nook-goal": ("solved", 1944, 387.423, "reverse"),
    "tube": ("solved", 81, 167.831, "forward"),
    "tube-hard": ("solved", 22337, 456.223, "reverse"),
    "waypoints": ("solved", 218, 338.765, "forward"),
    "chain-8": ("solved", 25, 152.0, "forward"),
    "infeasible": ("no_path", 0, None, ""),
}


def _problem(name: str) -> drina.Problem:
    path = WORLDS / f"{name}.yaml"
    problem = drina.load_scenario(path if path.exists() else name)
    # limits that never bind: the figures are the search's own, not the machine's
    return problem.with_settings(limits=Limits(600.0, 10**8))


@pytest.mark.parametrize("name", sorted(GOLDEN))
def test_the_default_search_is_unchanged(name: str) -> None:
    status, expansions, travel, search = GOLDEN[name]
    problem = _problem(name)
    plan = drina.plan(problem)
    assert plan.status == status, plan.message
    assert plan.stats["expansions"] == expansions
    if travel is not None:
        assert plan.cost["module_travel"] == pytest.approx(travel, abs=1e-3)
        assert plan.stats["segments"][-1]["search"] == search
        assert validate_plan(plan, problem, sample_mm=2.0) == []
