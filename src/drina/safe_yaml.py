"""Reading the YAML and JSON files people hand to drina, safely.

Every reader here refuses, with one :class:`~drina.errors.InputError` naming
the file, what the plain ``yaml.safe_load`` / ``json.loads`` would accept or
choke on: a file larger than a size cap, bytes that are not UTF-8, YAML
aliases and anchors (the "billion laughs" bomb expands a few hundred bytes to
gigabytes), duplicated mapping keys (the second silently won), and nesting
deeper than :data:`MAX_DEPTH` (a RecursionError otherwise).  Other commands
(generate, export, show, ...) should read their inputs through these too.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import yaml

from drina.errors import InputError

#: How deep mappings and lists may nest (drina's own formats need fewer than 10 levels).
MAX_DEPTH = 64
#: The largest YAML file read, in bytes (a scenario is a few kB; obstacle lists a few MB).
MAX_YAML_BYTES = 32 * 1024 * 1024


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader without aliases, without duplicated keys and with a depth limit."""

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise _Refused("YAML aliases (*name) are not accepted", event.start_mark)
        event = self.peek_event()
        if getattr(event, "anchor", None) is not None:
            raise _Refused("YAML anchors (&name) are not accepted", event.start_mark)
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise _Refused(f"nested deeper than {MAX_DEPTH} levels", event.start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        seen: set = set()
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                raise _Refused("YAML merge keys (<<) are not accepted", key_node.start_mark)
            key = self.construct_object(key_node, deep=True)
            try:
                duplicate = key in seen
                seen.add(key)
            except TypeError:
                raise _Refused("a mapping key must be a plain value", key_node.start_mark) from None
            if duplicate:
                raise _Refused(f"duplicated key {key!r}", key_node.start_mark)
        return super().construct_mapping(node, deep=deep)


class _Refused(Exception):
    def __init__(self, problem: str, mark: Any) -> None:
        super().__init__(problem)
        self.problem = problem
        self.mark = mark


def _where(mark: Any) -> str:
    return f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""


def read_text(path: str | Path, *, max_bytes: int = MAX_YAML_BYTES, field: str = "") -> str:
    """A file's text, strictly UTF-8, refused above ``max_bytes``."""
    path = Path(path)
    try:
        size = path.stat().st_size
        if size > max_bytes:
            raise InputError(f"the file is {size / 1e6:.1f} MB, more than the {max_bytes / 1e6:.0f} MB drina reads",
                             field=field, file=str(path))
        with open(path, "rb") as fh:
            raw = fh.read(max_bytes + 1)
    except OSError as exc:
        raise InputError(f"cannot read the file: {exc.strerror or exc}", field=field, file=str(path)) from None
    if len(raw) > max_bytes:
        raise InputError(f"the file is larger than the {max_bytes / 1e6:.0f} MB drina reads", field=field, file=str(path))
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset {exc.start})",
                         field=field, file=str(path)) from None


def parse_yaml(text: str, *, file: str = "", field: str = "") -> Any:
    """Parse YAML text with the rules of this module."""
    try:
        return yaml.load(text, Loader=_Loader)  # noqa: S506 - _Loader is a SafeLoader
    except _Refused as exc:
        raise InputError(f"{exc.problem}{_where(exc.mark)}", field=field, file=file) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        what = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise InputError(f"malformed YAML{_where(mark)}: {what}", field=field, file=file) from None
    except RecursionError:  # a construct deeper than Python's stack, whatever its kind
        raise InputError(f"nested deeper than {MAX_DEPTH} levels", field=field, file=file) from None


def load_yaml(path: str | Path, *, max_bytes: int = MAX_YAML_BYTES, field: str = "") -> Any:
    """Read and parse a YAML file safely (see the module's doc); errors name ``path`` (and ``field``)."""
    return parse_yaml(read_text(path, max_bytes=max_bytes, field=field), file=str(path), field=field)


_JSON_STRING = re.compile(r'"(?:[^"\\]|\\.)*"')


def json_depth(text: str) -> int:
    """How deep the arrays and objects of a JSON text nest (strings skipped)."""
    bare = _JSON_STRING.sub("", text)
    depth = deepest = 0
    for ch in re.findall(r"[\[\]{}]", bare):
        depth += 1 if ch in "[{" else -1
        deepest = max(deepest, depth)
    return deepest


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict:
    out: dict = {}
    for k, v in pairs:
        if k in out:
            raise _Refused(f"duplicated key {k!r}", None)
        out[k] = v
    return out


def _no_constant(name: str) -> float:
    raise _Refused(f"{name} is not a JSON number", None)


def parse_json(text: str, *, file: str = "") -> Any:
    """Parse JSON text: depth at most :data:`MAX_DEPTH`, no duplicated keys, no NaN / Infinity."""
    if json_depth(text) > MAX_DEPTH:
        raise InputError(f"nested deeper than {MAX_DEPTH} levels", file=file)
    try:
        return json.loads(text, object_pairs_hook=_no_duplicates, parse_constant=_no_constant)
    except _Refused as exc:
        raise InputError(exc.problem, file=file) from None
    except json.JSONDecodeError as exc:
        raise InputError(f"not valid JSON ({exc.msg}, line {exc.lineno})", file=file) from None
    except (ValueError, RecursionError) as exc:  # e.g. an integer longer than Python converts
        raise InputError(f"not valid JSON ({str(exc).splitlines()[0]})", file=file) from None


def load_json(path: str | Path, *, max_bytes: int) -> Any:
    """Read and parse a JSON file safely; refused above ``max_bytes``."""
    return parse_json(read_text(path, max_bytes=max_bytes), file=str(path))
