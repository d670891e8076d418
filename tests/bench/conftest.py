"""Shared pieces of the bench tests: the tiny scenario and a strict reader of OMPL benchmark logs."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest

TINY = Path(__file__).parent / "data" / "tiny.yaml"

_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_INT = r"[-+]?\d+"
_DATA = re.compile(rf"^(?:{_NUM}|inf|nan|)$")
TYPES = ("BOOLEAN", "INTEGER", "REAL", "ENUM")


class LogError(AssertionError):
    pass


def parse_ompl_log(text: str) -> dict[str, Any]:
    """Read an OMPL benchmark log line by line against the EBNF of OMPL's doc/markdown/benchmark.md.

    Written from the grammar (not from OMPL's parser); fails with the line
    number on the first line that does not fit.  ``status ENUM`` (written by
    OMPL's own Benchmark class, though the EBNF lists only BOOLEAN, INTEGER and
    REAL) is accepted.
    """
    if not text.endswith("\n"):
        raise LogError("the log must end with a newline (EOL)")
    lines = text[:-1].split("\n")
    pos = 0

    def peek() -> str:
        if pos >= len(lines):
            raise LogError("unexpected end of the log")
        return lines[pos]

    def take(pattern: str, what: str) -> re.Match[str]:
        nonlocal pos
        line = peek()
        m = re.fullmatch(pattern, line)
        if m is None:
            raise LogError(f"line {pos + 1}: expected {what}, got {line!r}")
        pos += 1
        return m

    def multi_line() -> list[str]:
        nonlocal pos
        take(r"<<<\|", "'<<<|'")
        body = []
        while peek() != "|>>>":
            body.append(peek())
            pos += 1
        pos += 1
        if not body:
            raise LogError(f"line {pos}: a multi_line_string needs at least one string")
        return body

    out: dict[str, Any] = {}
    m = re.fullmatch(r"(\S+) version (\S+)", peek())
    if m:
        out["library"], out["version"] = m.group(1), m.group(2)
        pos += 1
    out["experiment"] = take(r"Experiment (\S+)", "'Experiment <name>'").group(1)
    out["experiment_properties"] = {}
    m = re.fullmatch(r"(\d+) experiment properties", peek())
    if m:
        pos += 1
        for _ in range(int(m.group(1))):
            p = take(rf"(\S+) (\S+) = ({_NUM})", "'<name> <type> = <num>'")
            out["experiment_properties"][p.group(1)] = (p.group(2), float(p.group(3)))
    out["hostname"] = take(r"Running on (\S+)", "'Running on <host>'").group(1)
    out["date"] = take(r"Starting at (.+)", "'Starting at <date>'").group(1)
    out["setup"] = multi_line()
    out["cpuinfo"] = multi_line() if peek() == "<<<|" else None
    out["seed"] = int(take(rf"({_INT}) is the random seed", "'<int> is the random seed'").group(1))
    out["time_limit"] = float(take(rf"({_NUM}) seconds per run", "'<float> seconds per run'").group(1))
    out["memory_limit"] = float(take(rf"({_NUM}) MB per run", "'<float> MB per run'").group(1))
    m = re.fullmatch(rf"({_INT}) runs per planner", peek())
    if m:
        out["runs_per_planner"] = int(m.group(1))
        pos += 1
    out["total_time"] = float(take(rf"({_NUM}) seconds spent to collect the data", "total time").group(1))
    out["enums"] = {}
    m = re.fullmatch(rf"({_NUM}) enum type", peek())
    if m:
        pos += 1
        for _ in range(int(float(m.group(1)))):
            e = take(r"([^|\s]+)((?:\|[^|]+)+)", "'<enum>|<value>|...'")
            out["enums"][e.group(1)] = e.group(2)[1:].split("|")
    n_planners = int(take(r"(\d+) planners", "'<int> planners'").group(1))
    planners = []
    for _ in range(n_planners):
        pl: dict[str, Any] = {"name": take(r"(\S+)", "a planner name without whitespace").group(1)}
        k = int(take(r"(\d+) common properties", "'<int> common properties'").group(1))
        pl["common"] = dict(take(r"(.+?) = (.*)", "'<name> = <value>'").groups() for _ in range(k))
        p = int(take(r"(\d+) properties for each run", "'<int> properties for each run'").group(1))
        props = []
        for _ in range(p):
            m = take(rf"(.+) ({'|'.join(TYPES)})", "'<property name> <type>'")
            props.append((m.group(1), m.group(2)))
        pl["properties"] = props
        r = int(take(r"(\d+) runs", "'<int> runs'").group(1))
        runs = []
        for _ in range(r):
            line = peek()
            if not line.endswith("; "):
                raise LogError(f"line {pos + 1}: a run_measurement must end with '; ', got {line!r}")
            fields = line[:-2].split("; ")
            if len(fields) != p:
                raise LogError(f"line {pos + 1}: {len(fields)} values for {p} properties")
            for (name, kind), v in zip(props, fields, strict=True):
                if not _DATA.match(v):
                    raise LogError(f"line {pos + 1}: {name} = {v!r} is not num, inf, nan or empty")
                if kind == "BOOLEAN" and v not in ("", "0", "1"):
                    raise LogError(f"line {pos + 1}: BOOLEAN {name} = {v!r}")
                if kind in ("INTEGER", "ENUM") and v and not re.fullmatch(_INT, v):
                    raise LogError(f"line {pos + 1}: {kind} {name} = {v!r}")
            runs.append({name: (None if v == "" else float(v)) for (name, _), v in zip(props, fields, strict=True)})
            pos += 1
        pl["runs"] = runs
        m = re.fullmatch(r"(\d+) progress properties for each run", peek())
        if m:
            raise LogError(f"line {pos + 1}: progress properties are not expected from drina bench")
        take(r"\.", "'.' ending the planner's data")
        planners.append(pl)
    if pos != len(lines):
        raise LogError(f"line {pos + 1}: text after the last planner: {lines[pos]!r}")
    out["planners"] = planners
    return out


@pytest.fixture
def tiny_scenario() -> Path:
    return TINY


@pytest.fixture
def read_log() -> Any:
    """The strict log reader, :func:`parse_ompl_log`."""
    return parse_ompl_log
