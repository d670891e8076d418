"""Planner specs for ``drina bench``: short strings that name a planner and its options.

Grammar (no spaces inside a spec; specs are separated by spaces)::

    spec    ::= engine [":" options]                  drina engines: fast, paper, ...
              | "ompl:" planner [":" options]         OMPL peers: RRTConnect, RRTstar, BITstar, PRMstar,
                                                      KPIECE1, BKPIECE1, LBKPIECE1, BiEST, STRIDE
    options ::= key "=" value ("," key "=" value)*

Examples: ``fast``, ``fast:w=2``, ``fast:w=2,h=modules``, ``paper``,
``ompl:RRTConnect``, ``ompl:RRT*:run=budget``.

Keys for drina engines (short forms in brackets): ``weight`` (w), ``heuristic``
(h), ``cost`` (c), ``successors`` (s), ``anytime`` (a), ``direction`` (d); they are passed to
:func:`drina.plan` as engine options and override the scenario's own
``planner`` options.  Keys for OMPL planners: ``run`` (``first``: stop at the
first exact solution, the default; ``budget``: use the whole time budget, as
OMPL's own benchmark does for optimising planners), ``simplify`` (1, the
default: shortcut the path with OMPL's PathSimplifier in the time left; 0: no)
and ``range`` (the planners' extension range, state-space units).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

from drina.cli import option_value
from drina.errors import InputError

#: Short option names accepted for drina engines.
DRINA_KEYS = {"w": "weight", "h": "heuristic", "c": "cost", "s": "successors", "a": "anytime"}
#: The OMPL planners drina bench knows, by canonical name, with accepted aliases.
OMPL_PLANNERS = {
    "RRTConnect": ("rrtconnect",),
    "RRTstar": ("rrtstar", "rrt*"),
    "BITstar": ("bitstar", "bit*"),
    "PRMstar": ("prmstar", "prm*"),
    "KPIECE1": ("kpiece", "kpiece1"),
    "BKPIECE1": ("bkpiece", "bkpiece1"),
    "LBKPIECE1": ("lbkpiece", "lbkpiece1"),
    "BiEST": ("biest",),
    "STRIDE": ("stride",),
}
OMPL_KEYS = {"run": ("first", "budget"), "simplify": (0, 1), "range": None}
#: Planners run by default when ``--planners`` is not given (drina engines that are not installed are skipped).
DEFAULT_DRINA = ("fast", "fast:w=2", "fast:h=paper", "fast:w=1,h=paper", "paper")
DEFAULT_OMPL = ("ompl:RRTConnect", "ompl:RRTstar", "ompl:BITstar", "ompl:PRMstar")

_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_*.-]*$")


@dataclass(frozen=True)
class PlannerSpec:
    """One planner configuration of a benchmark.

    ``family`` is ``"drina"`` or ``"ompl"``; ``name`` the drina engine or the
    OMPL planner (canonical spelling); ``options`` the parsed ``key=value``
    pairs (drina keys expanded to their long names).
    """

    text: str
    family: str
    name: str
    options: dict[str, Any] = field(default_factory=dict)

    @property
    def label(self) -> str:
        """The spec as written (shown in tables)."""
        return self.text

    @property
    def is_ompl(self) -> bool:
        return self.family == "ompl"

    def log_name(self) -> str:
        """The planner's name in an OMPL benchmark log (no whitespace; OMPL's own are ``geometric_<Name>``)."""
        opts = "".join(f"_{k}={_fmt(v)}" for k, v in sorted(self.options.items()))
        base = f"geometric_{self.name}" if self.is_ompl else f"drina_{self.name}"
        return base + opts


def _fmt(v: Any) -> str:
    if isinstance(v, float) and v == int(v):
        return str(int(v))
    return str(v).lower() if isinstance(v, bool) else str(v)


def _bad(spec: str, what: str) -> InputError:
    return InputError(f"planner spec {spec!r}: {what}", field="planners")


def _options(text: str, spec: str) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for part in text.split(","):
        if "=" not in part:
            raise InputError(f"planner spec {spec!r}: option {part!r} is not key=value", field="planners")
        key, _, val = part.partition("=")
        key, val = key.strip(), val.strip()
        if not key or not val:
            raise InputError(f"planner spec {spec!r}: option {part!r} is not key=value", field="planners")
        if key in out:
            raise InputError(f"planner spec {spec!r}: option {key!r} given twice", field="planners")
        out[key] = option_value(val)
    return out


def parse_spec(text: str) -> PlannerSpec:
    """Parse one planner spec (see the module docstring); raise InputError naming what is wrong."""
    spec = text.strip()
    if not spec or any(c.isspace() for c in spec):
        raise InputError(f"planner spec {text!r} must be one word such as fast:w=2 or ompl:RRTConnect", field="planners")
    parts = spec.split(":")
    head = parts[0]
    if head.lower() == "ompl":
        if len(parts) < 2 or not parts[1]:
            known = ", ".join(OMPL_PLANNERS)
            raise _bad(spec, f"name the OMPL planner, e.g. ompl:RRTConnect (known: {known})")
        if len(parts) > 3:
            raise InputError(f"planner spec {spec!r}: too many ':' parts", field="planners")
        name = _ompl_name(parts[1], spec)
        opts = _options(parts[2], spec) if len(parts) == 3 else {}
        for k, v in opts.items():
            if k not in OMPL_KEYS:
                raise _bad(spec, f"unknown OMPL option {k!r} (known: {', '.join(OMPL_KEYS)})")
            allowed = OMPL_KEYS[k]
            if allowed is not None and v not in allowed:
                choices = ", ".join(str(a) for a in allowed)
                raise InputError(f"planner spec {spec!r}: {k} must be one of {choices}, got {v!r}", field="planners")
            if k == "range" and (isinstance(v, (bool, str)) or not v > 0):
                raise InputError(f"planner spec {spec!r}: range must be a positive number, got {v!r}", field="planners")
        return PlannerSpec(spec, "ompl", name, opts)
    if not _NAME.match(head):
        raise InputError(f"planner spec {spec!r}: {head!r} is not an engine name", field="planners")
    if len(parts) > 2:
        raise _bad(spec, "too many ':' parts (options go after one ':', separated by ',')")
    raw = _options(parts[1], spec) if len(parts) == 2 else {}
    opts = {DRINA_KEYS.get(k, k): v for k, v in raw.items()}
    if len(opts) != len(raw):
        raise InputError(f"planner spec {spec!r}: an option is given twice (short and long name)", field="planners")
    if "weight" in opts:
        w = opts["weight"]
        if isinstance(w, (bool, str)) or not w > 0:
            raise InputError(f"planner spec {spec!r}: weight must be a positive number, got {w!r}", field="planners")
    return PlannerSpec(spec, "drina", head, opts)


def _ompl_name(text: str, spec: str) -> str:
    low = text.lower()
    for name, aliases in OMPL_PLANNERS.items():
        if low == name.lower() or low in aliases:
            return name
    known = ", ".join(OMPL_PLANNERS)
    raise InputError(f"planner spec {spec!r}: unknown OMPL planner {text!r} (known: {known})", field="planners")


def parse_specs(items: list[str]) -> list[PlannerSpec]:
    """Parse specs given as separate words or as space-separated lists; duplicates are an error."""
    specs: list[PlannerSpec] = []
    seen: set[str] = set()
    for item in items:
        for word in item.split():
            s = parse_spec(word)
            if s.text in seen:
                raise InputError(f"planner spec {s.text!r} is given twice", field="planners")
            seen.add(s.text)
            specs.append(s)
    if not specs:
        raise InputError("no planner specs given", field="planners")
    return specs
