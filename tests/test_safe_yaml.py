"""The safe YAML and JSON readers: aliases, duplicated keys, non-UTF-8 bytes, depth, size."""

import pytest

from drina.errors import InputError
from drina.safe_yaml import MAX_DEPTH, json_depth, load_json, load_yaml, parse_json, parse_yaml


@pytest.mark.parametrize("text,problem", [
    ("a: 1\nb: 2\na: 3\n", "duplicated key 'a' at line 3"),
    ("a: &x [1]\nb: *x\n", "anchors"),
    ("b: *x\n", "alias"),
    ("a: {x: 1}\n<<: {y: 2}\n", "merge keys"),
    ("a: " + "[" * (MAX_DEPTH + 1) + "]" * (MAX_DEPTH + 1) + "\n", f"nested deeper than {MAX_DEPTH}"),
    ("a: [1, 2\n", "malformed YAML"),
    ("? [1, 2]\n: x\n", "plain value"),
])
def test_yaml_refusals_name_the_file(text, problem):
    with pytest.raises(InputError, match=problem) as err:
        parse_yaml(text, file="s.yaml")
    assert str(err.value).startswith("s.yaml: ") and "\n" not in str(err.value)


def test_yaml_that_is_fine_reads_as_safe_load_does():
    assert parse_yaml("a: [1, 2.5, x]\nb: {c: null}\n") == {"a": [1, 2.5, "x"], "b": {"c": None}}
    deepest = MAX_DEPTH - 1  # inside the top-level mapping: MAX_DEPTH levels in all, the limit itself
    assert parse_yaml("a: " + "[" * deepest + "]" * deepest + "\n")


def test_files_that_are_not_utf8_or_too_large(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_bytes("name: caf\xe9\n".encode("latin-1"))
    with pytest.raises(InputError, match=r"not UTF-8 text \(byte 0xe9 at offset 9\)"):
        load_yaml(f)
    f.write_text("a: 1\n" * 100)
    with pytest.raises(InputError, match="MB drina reads"):
        load_yaml(f, max_bytes=50)
    with pytest.raises(InputError, match="cannot read"):
        load_yaml(tmp_path / "none.yaml")


@pytest.mark.parametrize("text,problem", [
    ('{"a": 1, "a": 2}', "duplicated key 'a'"),
    ('{"a": NaN}', "NaN is not a JSON number"),
    ('{"a": -Infinity}', "-Infinity is not a JSON number"),
    ("[" * 100000, f"nested deeper than {MAX_DEPTH}"),
    ("1" * 5000, "not valid JSON"),
    ('{"a": 1', "not valid JSON"),
])
def test_json_refusals(text, problem):
    with pytest.raises(InputError, match=problem):
        parse_json(text, file="p.json")


def test_json_depth_skips_strings(tmp_path):
    assert json_depth('{"a": "[[[[{{", "b": [[1]], "c": "\\"]]"}') == 3
    f = tmp_path / "p.json"
    f.write_text('{"a": [1, {"b": "x"}]}')
    assert load_json(f, max_bytes=100) == {"a": [1, {"b": "x"}]}
    with pytest.raises(InputError, match="MB drina reads"):
        load_json(f, max_bytes=10)
