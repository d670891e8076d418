"""The world package stands below the search: nothing in drina.world imports drina.search."""

from __future__ import annotations

import ast
from pathlib import Path

import drina.world


def test_world_does_not_import_search() -> None:
    root = Path(drina.world.__file__).parent
    found = []
    for path in sorted(root.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else []
            if isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            found += [f"{path.name}: {m}" for m in names if m == "drina.search" or m.startswith("drina.search.")]
    assert not found, found
