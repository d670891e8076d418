"""Declared engine options: one declaration read by the engines, the facade, scenarios and the docs."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

import drina
from drina.baseline.search import BaselineEngine
from drina.errors import InputError
from drina.planner import accepted_options
from drina.search.fast_options import FastOptions
from drina.search.options import Capabilities, declared, options_table, validated
from drina.search.paper import PaperEngine

DOCS = Path(__file__).resolve().parents[2] / "docs" / "engines.md"


def _first_option_table(text: str) -> list[str]:
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("| option |"))
    end = next((i for i in range(start, len(lines)) if not lines[i].startswith("|")), len(lines))
    return lines[start:end]


def test_the_docs_option_table_is_the_declaration() -> None:
    assert _first_option_table(DOCS.read_text()) == options_table(FastOptions)


def test_the_fast_engine_has_at_most_eight_documented_options() -> None:
    assert len(declared(FastOptions)) <= 8
    assert all(info.meaning and "\n" not in info.meaning for info in declared(FastOptions))


def test_every_engine_declares_frozen_options_and_capabilities() -> None:
    from drina.search.fast import FastEngine

    for cls in (FastEngine, PaperEngine, BaselineEngine):
        assert dataclasses.is_dataclass(cls.Options) and cls.Options.__dataclass_params__.frozen
        assert isinstance(cls.capabilities, Capabilities)
        with pytest.raises(dataclasses.FrozenInstanceError):
            cls.Options().__setattr__(dataclasses.fields(cls.Options)[0].name, None)
    assert FastEngine.capabilities.anytime and not PaperEngine.capabilities.anytime
    assert not BaselineEngine.capabilities.proves_no_path


def test_the_facade_and_scenarios_read_the_declaration() -> None:
    assert accepted_options(drina.ENGINES["fast"]) == {f.name for f in dataclasses.fields(FastOptions)}
    assert accepted_options(drina.ENGINES["paper"]) == {"weight"}


@pytest.mark.parametrize(("values", "field", "says"), [
    ({"weight": 0}, "planner.weight", "(0, 1e+06]"),
    ({"weight": True}, "planner.weight", "got True"),
    ({"weight": 10**400}, "planner.weight", "an integer of 401 digits"),
    ({"weight": float("nan")}, "planner.weight", "got nan"),
    ({"heuristic": "Modules"}, "planner.heuristic", "known: modules, paper"),
    ({"anytime": 1}, "planner.anytime", "true or false"),
    ({"max_memory_gb": -1.0}, "planner.max_memory_gb", "(0, 1e+06]"),
    ({"refine": True}, "planner.refine", "the engine takes: weight, heuristic"),
])
def test_validation_names_the_field_and_the_range(values: dict, field: str, says: str) -> None:
    with pytest.raises(InputError) as err:
        validated(FastOptions, values)
    assert err.value.field == field and says in str(err.value)


def test_valid_values_are_kept_with_their_declared_type() -> None:
    opts = validated(FastOptions, {"weight": 2, "successors": "diagonal", "anytime": True})
    assert opts.weight == 2.0 and isinstance(opts.weight, float)
    assert (opts.successors, opts.anytime, opts.cost) == ("diagonal", True, "travel")
