"""Planner specs and the order of a benchmark's runs."""

from __future__ import annotations

import pytest

from drina.bench.runner import BenchPlan
from drina.bench.specs import parse_spec, parse_specs
from drina.errors import InputError


def test_drina_specs() -> None:
    s = parse_spec("fast")
    assert (s.family, s.name, s.options, s.label) == ("drina", "fast", {}, "fast")
    s = parse_spec("fast:w=2,h=modules")
    assert s.options == {"weight": 2, "heuristic": "modules"}
    assert parse_spec("fast:weight=2.5,anytime=true").options == {"weight": 2.5, "anytime": True}
    assert parse_spec("fast:a=true,s=diagonal").options == {"anytime": True, "successors": "diagonal"}
    assert parse_spec("paper").options == {}
    assert parse_spec("baseline-energy").name == "baseline-energy"


def test_ompl_specs() -> None:
    assert parse_spec("ompl:RRTConnect").name == "RRTConnect"
    assert parse_spec("ompl:rrtconnect").name == "RRTConnect"
    assert parse_spec("ompl:RRT*").name == "RRTstar"
    assert parse_spec("OMPL:bit*").name == "BITstar"
    s = parse_spec("ompl:PRMstar:run=budget,simplify=0")
    assert (s.family, s.name, s.options) == ("ompl", "PRMstar", {"run": "budget", "simplify": 0})
    assert s.is_ompl


@pytest.mark.parametrize(
    "text",
    [
        "", "fast w=2", "fast:w", "fast:w=", "fast:w=0", "fast:w=-1", "fast:w=abc", "fast:w=2,w=3",
        "fast:w=2,weight=3", "fast:w=2:h=paper", "9fast", "ompl", "ompl:", "ompl:Foo", "ompl:RRTstar:run=forever",
        "ompl:RRTstar:bogus=1", "ompl:RRTstar:simplify=2", "ompl:RRTstar:range=0", "ompl:RRTstar:run=first:x",
    ],
)
def test_bad_specs_are_input_errors(text: str) -> None:
    with pytest.raises(InputError) as exc:
        parse_spec(text)
    assert exc.value.field == "planners"


def test_spec_lists() -> None:
    specs = parse_specs(["fast paper", "ompl:RRTConnect"])
    assert [s.text for s in specs] == ["fast", "paper", "ompl:RRTConnect"]
    with pytest.raises(InputError):
        parse_specs(["fast", "fast"])
    with pytest.raises(InputError):
        parse_specs(["  "])


def test_log_names_are_single_words_and_distinct() -> None:
    names = [parse_spec(t).log_name() for t in ("fast", "fast:w=2", "fast:h=paper", "paper", "ompl:RRTstar",
                                                 "ompl:RRTstar:run=budget")]
    assert all(len(n.split()) == 1 for n in names)
    assert len(set(names)) == len(names)
    assert parse_spec("ompl:BITstar").log_name() == "geometric_BITstar"


def test_tasks_order_reps_and_seeds() -> None:
    specs = parse_specs(["fast", "paper", "ompl:RRTConnect"])
    bench = BenchPlan(["a", "b"], specs, reps=3, ompl_reps=1, time_limit=7.0, seed=10)
    tasks = bench.tasks()
    assert len(tasks) == 2 * (3 + 3 + 1)
    first = [(t.scenario, t.planner, t.rep) for t, _ in tasks[:4]]
    assert first == [("a", "fast", 0), ("a", "paper", 0), ("a", "ompl:RRTConnect", 0), ("a", "fast", 1)]
    assert all(t.seed == 10 + t.rep and t.time_limit == 7.0 for t, _ in tasks)
    assert sum(1 for t, s in tasks if s.is_ompl) == 2
