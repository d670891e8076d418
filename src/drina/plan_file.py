"""Reading and checking plan files (format ``drina-plan/1``): every field a reader uses, typed and bounded.

A plan file may come from anyone, so nothing in it is trusted: it is read
with the safe JSON reader (size cap, depth limit, no duplicated keys, no NaN),
its robot and its states are checked (finite numbers in range, one angle per
module, segments inside the states) and its size (states x modules) is
estimated against the memory cap before any array is built.  Every problem is
an :class:`~drina.errors.InputError` naming the file and the field.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from drina import memory_budget
from drina.errors import InputError
from drina.robot import Robot
from drina.safe_yaml import load_json

#: Ranges of a plan file's numbers.
MODULES = (2, 64)
SIDE = 1e5
COORDINATE = 1e7
ANGLE = 1e6
#: Bytes of memory a state of n modules takes once read and drawn (corners, centres, costs), per module.
STATE_BYTES_PER_MODULE = 400.0
#: Bytes of memory a byte of plan-file JSON takes while parsed (Python lists of floats).
JSON_BYTES_PER_BYTE = 12.0


def _err(problem: str, field: str) -> InputError:
    return InputError(problem, field=field)


def _real(v: Any, field: str, bound: float) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise _err(f"must be a number, got {type(v).__name__}", field)
    if isinstance(v, float) and not math.isfinite(v):
        raise _err(f"must be a finite number, got {v!r}", field)
    if not -bound <= v <= bound:
        raise _err(f"must be in [{-bound:g}, {bound:g}]", field)
    return float(v)


def _index(v: Any, field: str, low: int, high: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise _err(f"must be an integer, got {type(v).__name__}", field)
    if not low <= v <= high:
        raise _err(f"must be an integer from {low} to {high}, got {v if abs(v) < 10**15 else 'a huge number'}", field)
    return int(v)


def _text(data: dict, key: str) -> str:
    v = data.get(key, "")
    if v is None:
        return ""
    if not isinstance(v, str):
        raise _err(f"must be text, got {type(v).__name__}", key)
    return v


def read_robot(r: Any) -> Robot:
    """The plan's robot: modules in MODULES, a positive side, hinge names."""
    if not isinstance(r, dict):
        raise _err("must be a mapping {modules, side, hinges}", "robot")
    for key in ("modules", "side"):
        if key not in r:
            raise _err("missing required field", f"robot.{key}")
    n = _index(r["modules"], "robot.modules", *MODULES)
    side = _real(r["side"], "robot.side", SIDE)
    if side <= 0:
        raise _err("must be positive", "robot.side")
    hinges = r.get("hinges") or ()
    if not isinstance(hinges, list) or not all(isinstance(h, str) for h in hinges):
        raise _err("must be a list of 'adjacent' / 'diagonal'", "robot.hinges")
    return Robot(n, side, tuple(hinges))


def _entry(item: Any, field: str, keys: tuple[str, ...], shape: str) -> None:
    """A list entry of a plan file must be a mapping holding ``keys``; else the error names the first missing one."""
    if not isinstance(item, dict):
        raise _err(f"must be a mapping {shape}", field)
    for key in keys:
        if key not in item:
            raise _err("missing required field", f"{field}.{key}")


def read_states(states: Any, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``xs``, ``ys``, ``qs`` of the plan's states (each ``{x, y, q: [n angles], ...}``)."""
    if not isinstance(states, list):
        raise _err(f"must be a list of states, got {type(states).__name__}", "states")
    xs, ys, qs = np.empty(len(states)), np.empty(len(states)), np.empty((len(states), n))
    for i, s in enumerate(states):
        f = f"states[{i}]"
        _entry(s, f, ("x", "y", "q"), "{x, y, q, modules}")
        xs[i] = _real(s["x"], f"{f}.x", COORDINATE)
        ys[i] = _real(s["y"], f"{f}.y", COORDINATE)
        q = s["q"]
        if not isinstance(q, list) or len(q) != n:
            raise _err(f"must be a list of {n} angles (one per module of the plan's robot)", f"{f}.q")
        qs[i] = [_real(a, f"{f}.q[{j}]", ANGLE) for j, a in enumerate(q)]
    return xs, ys, qs


def read_segments(segments: Any, n_states: int) -> list[tuple[int, int, int]]:
    """``(goal, first_state, last_state)`` of each segment, inside the states and in order."""
    if not isinstance(segments, list):
        raise _err(f"must be a list of segments, got {type(segments).__name__}", "segments")
    out = []
    last = max(n_states - 1, 0)
    for i, seg in enumerate(segments):
        f = f"segments[{i}]"
        _entry(seg, f, ("goal", "first_state", "last_state"), "{goal, first_state, last_state}")
        if not n_states:
            raise _err("a plan without states has no segments", f)
        goal = _index(seg["goal"], f"{f}.goal", 0, 10**9)
        a = _index(seg["first_state"], f"{f}.first_state", 0, last)
        b = _index(seg["last_state"], f"{f}.last_state", a, last)
        out.append((goal, a, b))
    return out


def plan_fields(data: Any, *, max_memory_gb: float = memory_budget.DEFAULT_MAX_MEMORY_GB) -> dict[str, Any]:
    """The checked fields of a plan file's JSON object, as :class:`drina.plan.Plan`'s keyword arguments."""
    from drina.plan import PLAN_FORMAT

    if not isinstance(data, dict):
        raise InputError("a plan file holds a JSON object")
    if data.get("format") != PLAN_FORMAT:
        shown = repr(data.get("format"))[:60]
        raise _err(f"expected format {PLAN_FORMAT!r}, got {shown}", "format")
    robot = read_robot(data.get("robot"))
    states = data.get("states", [])
    count = len(states) if isinstance(states, list) else 0
    memory_budget.check(count * robot.modules * STATE_BYTES_PER_MODULE, field="states", limit_gb=max_memory_gb,
                        what=f"{count} states of {robot.modules} modules")
    xs, ys, qs = read_states(states, robot.modules)
    segments = read_segments(data.get("segments", []), len(xs))
    stats = data.get("stats", {})
    if stats is None:
        stats = {}
    if not isinstance(stats, dict):
        raise _err(f"must be a mapping, got {type(stats).__name__}", "stats")
    return {
        "scenario": _text(data, "scenario"),
        "status": _text(data, "status"),
        "robot": robot,
        "xs": xs,
        "ys": ys,
        "qs": qs,
        "segments": segments,
        "message": _text(data, "message"),
        "stats": dict(stats),
        "source": _text(data, "source"),
    }


def _looks_like_a_scenario(path: Path) -> bool:
    """Whether ``path`` starts like a drina scenario (YAML with ``format: drina-scenario/...``)."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(4096)
    except OSError:
        return False
    return b"drina-scenario/" in head or path.suffix.lower() in (".yaml", ".yml")


def read_plan_file(path: str | Path, *, max_memory_gb: float = memory_budget.DEFAULT_MAX_MEMORY_GB) -> dict[str, Any]:
    """Read a plan file safely: its size against the memory cap first, then the JSON, then every field."""
    path = Path(path)
    cap = int(max_memory_gb * 1e9 / JSON_BYTES_PER_BYTE)
    try:
        size = path.stat().st_size
    except OSError as exc:
        raise InputError(f"cannot read plan: {exc.strerror}", file=str(path)) from None
    memory_budget.check(size * JSON_BYTES_PER_BYTE, what=f"reading a plan file of {size / 1e6:.0f} MB", field="",
                        file=str(path), limit_gb=max_memory_gb)
    try:
        data = load_json(path, max_bytes=cap)
    except InputError as exc:
        if _looks_like_a_scenario(path):
            raise InputError(f"is a scenario, not a plan file: plan it first (drina plan {path.name} -o PLAN.json), "
                             "or draw the map alone with drina show", file=str(path)) from None
        raise exc
    try:
        return plan_fields(data, max_memory_gb=max_memory_gb)
    except InputError as exc:
        raise exc.located(file=str(path)) from None
