"""Engine options and capabilities, declared (the way OMPL declares a planner's parameters).

An engine's options are a frozen dataclass whose fields are made by
:func:`option`: a type (the annotation), a default, a range or a set of
choices, and one line saying what it means.  :func:`validated` checks a
mapping of options against that declaration, in one place, and names the
field (``planner.<name>``) in every error; the planner facade, a scenario's
``planner:`` section and the CLI's ``--set`` all read the same declaration
(:func:`option_names`).

An engine's :class:`Capabilities` say what its results promise.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, TypeVar

from drina.errors import InputError

#: The largest number an engine option may take (a weight of 1e308 makes every f infinite).
MAX_OPTION = 1e6


@dataclass(frozen=True)
class Capabilities:
    """What an engine's results promise."""

    #: With weight 1 (and, for the fast engine, the paper's heuristic and cost) its first path is a cheapest one.
    optimal_at_unit_weight: bool
    #: It can go on improving its path until the time limit (the ``anytime`` option).
    anytime: bool
    #: An exhausted search (or an unreachable module) ends with ``no_path``: a proof that there is none.
    proves_no_path: bool


@dataclass(frozen=True)
class OptionInfo:
    """One declared option, as the docs and the error messages show it."""

    name: str
    type: type
    default: Any
    meaning: str
    choices: tuple[str, ...] | None
    low: float | None
    high: float | None
    open_low: bool

    def shown_range(self) -> str:
        """The accepted values, as the docs table and errors show them."""
        if self.type is bool:
            return "true, false"
        if self.choices is not None:
            return ", ".join(self.choices)
        left = "(" if self.open_low else "["
        return f"{left}{self.low:g}, {self.high:g}]"


def option(default: Any, meaning: str, *, choices: tuple[str, ...] | None = None, low: float = 0.0,
           high: float = MAX_OPTION, open_low: bool = False) -> Any:
    """A declared option field: its default, one line of meaning, and its choices (strings) or range (numbers)."""
    return dataclasses.field(default=default, metadata={"meaning": meaning, "choices": choices, "low": low,
                                                       "high": high, "open_low": open_low})


T = TypeVar("T")


def declared(options_class: type) -> list[OptionInfo]:
    """The options a dataclass made with :func:`option` declares, in declaration order."""
    hints = {f.name: f.type for f in dataclasses.fields(options_class)}
    kinds = {"float": float, "bool": bool, "str": str, "int": int}
    out = []
    for f in dataclasses.fields(options_class):
        md = f.metadata
        kind = hints[f.name] if isinstance(hints[f.name], type) else kinds[str(hints[f.name])]
        numeric = kind in (int, float)
        out.append(OptionInfo(f.name, kind, f.default, md["meaning"], md["choices"],
                              md["low"] if numeric else None, md["high"] if numeric else None, md["open_low"]))
    return out


def option_names(options_class: type) -> set[str]:
    """The names of the declared options."""
    return {f.name for f in dataclasses.fields(options_class)}


def validated(options_class: type[T], values: Mapping[str, Any]) -> T:
    """``options_class`` made from ``values`` (defaults for the rest), each checked against its declaration.

    Raises :class:`InputError` naming ``planner.<name>`` for an unknown
    option, a value of the wrong type, outside its range or not one of its
    choices.
    """
    infos = {i.name: i for i in declared(options_class)}
    unknown = sorted(set(values) - set(infos))
    if unknown:
        raise InputError(f"no such option (the engine takes: {', '.join(infos)})", field=f"planner.{unknown[0]}")
    return options_class(**{name: _checked(infos[name], value) for name, value in values.items()})


def _checked(info: OptionInfo, value: Any) -> Any:
    field = f"planner.{info.name}"
    if info.type is bool:
        if not isinstance(value, bool):
            raise InputError(f"must be true or false, got {_shown(value)}", field=field)
        return value
    if info.choices is not None:
        if value not in info.choices:
            raise InputError(f"unknown {info.name} {_shown(value)} (known: {', '.join(info.choices)})", field=field)
        return value
    assert info.low is not None and info.high is not None
    # (compared before any conversion: a huge integer compares exactly, and NaN compares false)
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) \
        and info.low <= value <= info.high and not (info.open_low and value == info.low)
    if not ok:
        raise InputError(f"must be a number in {info.shown_range()}, got {_shown(value)}", field=field)
    return info.type(value)


def _shown(value: Any) -> str:
    """A value for an error message (a huge integer by its size, not its digits)."""
    if isinstance(value, int) and not isinstance(value, bool) and len(str(value)) > 20:
        return f"an integer of {len(str(value))} digits"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def options_table(options_class: type) -> list[str]:
    """The declared options as a Markdown table (the one docs/engines.md shows, checked by the tests)."""
    rows = ["| option | default | values | meaning |", "|---|---|---|---|"]
    for i in declared(options_class):
        default = str(i.default).lower() if isinstance(i.default, bool) else f"{i.default:g}" \
            if isinstance(i.default, float) else str(i.default)
        rows.append(f"| `{i.name}` | `{default}` | {i.shown_range()} | {i.meaning} |")
    return rows
