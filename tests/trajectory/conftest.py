"""Real plans to smooth and time: two shipped scenarios, planned once per session."""

from __future__ import annotations

import pytest

import drina
from drina.plan import Plan


def _planned(name: str, **options: object) -> tuple[Plan, drina.Problem]:
    problem = drina.load_scenario(name)
    plan = drina.plan(problem, **options)
    assert plan.solved, plan.message
    return plan, problem


@pytest.fixture(scope="session")
def narrow_gap() -> tuple[Plan, drina.Problem]:
    """O -> I -> O through a 16 cm gap, on a coarse lattice (5 cm, 45 degrees): big corners to round."""
    return _planned("narrow-gap")


@pytest.fixture(scope="session")
def case1() -> tuple[Plan, drina.Problem]:
    """The paper's case 1 (1 cm, 5 degrees) at weight 3: staircases and needless hinge reversals to remove."""
    return _planned("paper-case1", weight=3.0)


@pytest.fixture(scope="session")
def case1_file(case1: tuple[Plan, drina.Problem], tmp_path_factory: pytest.TempPathFactory):  # noqa: ANN201
    """The case-1 plan as a file (its ``source`` names the shipped scenario)."""
    path = tmp_path_factory.mktemp("plans") / "case1.plan.json"
    case1[0].save(path)
    return path


@pytest.fixture(scope="session")
def exported(case1_file, tmp_path_factory: pytest.TempPathFactory):  # noqa: ANN001, ANN201
    """``drina export`` of the case-1 plan to CSV, JSON and MCAP: {suffix: path}."""
    from drina.cli import main

    folder = tmp_path_factory.mktemp("exports")
    out = {}
    for suffix in ("csv", "json", "mcap"):
        out[suffix] = folder / f"case1.{suffix}"
        assert main(["export", str(case1_file), "-o", str(out[suffix]), "-q"]) == 0
    return out
