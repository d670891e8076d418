"""Hostile and broken input (issue 22): every case exits 2 with one stderr line naming the file, and writes nothing.

Hypothesis mutates valid scenarios, ROS maps and plan files field by field
(each mutation is one the format forbids: a non-number for a number, a number
far out of its range, a list for a name, ...); a corpus holds the kinds the
issue lists; the memory bombs run in a subprocess under an address-space limit.
"""

from __future__ import annotations

import copy
import json
import math
import resource
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from drina.cli import main
from drina.plan import Plan
from drina.robot import Robot

SCENARIO = {
    "format": "drina-scenario/1",
    "name": "small",
    "robot": {"modules": 4, "side": 10, "hinges": ["adjacent", "adjacent", "diagonal"]},
    "map": {"size": [120, 80], "resolution": 1, "inflation": 2,
            "obstacles": [[[55, 0], [65, 0], [65, 15], [55, 15]]]},
    "start": {"x": 30, "y": 40, "shape": "O"},
    "goals": [{"x": 70, "y": 40, "shape": "O", "heading": 90}],
    "planner": {"time_limit": 10, "max_expansions": 1000, "angle_step": 5},
}
ROS = {"image": "room.pgm", "resolution": 0.05, "origin": [0.0, 0.0, 0.0], "negate": 0,
       "occupied_thresh": 0.65, "free_thresh": 0.196}
FUZZ = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


def leaves(node, path=()):
    """Every (path, value) of a nested dict / list whose value is a number or a string."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield from leaves(v, (*path, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from leaves(v, (*path, i))
    else:
        yield path, node


def replaced(data, path, value):
    d = copy.deepcopy(data)
    node = d
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    return d


#: Values no number field takes: other types, NaN / inf, and magnitudes far beyond every documented range.
not_a_number = st.one_of(
    st.text(max_size=5).filter(lambda s: not s.strip().lstrip("-").replace(".", "").isdigit()),
    st.lists(st.integers(), max_size=2), st.just({}), st.none(), st.booleans(),
    st.sampled_from([math.nan, math.inf, -math.inf]),
    st.integers(min_value=10**20, max_value=10**400), st.integers(min_value=-(10**400), max_value=-(10**20)),
    st.floats(min_value=1e14, max_value=1e308), st.floats(min_value=-1e308, max_value=-1e14),
)
#: Values no text field takes.
not_a_text = st.one_of(st.lists(st.integers(), max_size=2), st.dictionaries(st.text(max_size=3), st.integers(), max_size=2))


def hostile(value):
    return not_a_number if isinstance(value, (int, float)) and not isinstance(value, bool) else not_a_text


def assert_refused(capsys, argv, file: Path, out: Path) -> str:
    """``drina ARGV`` exits 2 with exactly one stderr line naming ``file``, and ``out`` is not written."""
    code = main([str(a) for a in argv])
    err = capsys.readouterr().err
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("drina: error: ") and str(file) in lines[0], err
    assert "Traceback" not in err
    assert not out.exists()
    return lines[0]


def write_yaml(path: Path, data) -> Path:
    path.write_text(yaml.safe_dump(data, allow_unicode=True))
    return path


# -- hypothesis: scenarios, ROS maps and plan files mutated field by field ----------------------------------------
@FUZZ
@given(data=st.data())
def test_a_mutated_scenario_field_is_refused(tmp_path_factory, capsys, data):
    tmp = tmp_path_factory.mktemp("s")
    path, value = data.draw(st.sampled_from(list(leaves(SCENARIO))), label="field")
    bad = data.draw(hostile(value), label="value")
    if path == ("name",) and isinstance(bad, (int, float)):
        return  # a number is a valid name
    f = write_yaml(tmp / "s.yaml", replaced(SCENARIO, path, bad))
    assert_refused(capsys, ["plan", f, "-o", tmp / "p.json", "-q"], f, tmp / "p.json")


def ros_files(tmp: Path, meta: dict) -> Path:
    img = np.full((40, 60), 254, dtype=np.uint8)
    img[10:20, 10:20] = 0
    from PIL import Image

    Image.fromarray(img).save(tmp / "room.pgm")
    write_yaml(tmp / "room.yaml", meta)
    scenario = replaced(SCENARIO, ("map",), {"ros_map": "room.yaml", "resolution": 1})
    return write_yaml(tmp / "s.yaml", scenario)


@FUZZ
@given(data=st.data())
def test_a_mutated_ros_map_field_is_refused(tmp_path_factory, capsys, data):
    tmp = tmp_path_factory.mktemp("r")
    path, value = data.draw(st.sampled_from(list(leaves(ROS))), label="field")
    f = ros_files(tmp, replaced(ROS, path, data.draw(hostile(value), label="value")))
    line = assert_refused(capsys, ["plan", f, "-o", tmp / "p.json", "-q"], tmp / "room.yaml", tmp / "p.json")
    assert "map.ros_map" in line


def plan_data() -> dict:
    robot = Robot(4, 10.0, ("adjacent", "adjacent", "diagonal"))
    q = np.array([[90.0, 0.0, -135.0, -135.0]] * 3)
    plan = Plan("open-space", "solved", robot, np.array([30.0, 31.0, 32.0]), np.array([40.0] * 3), q, [(0, 0, 2)])
    return plan.to_dict()


#: The plan-file fields a reader relies on (costs and module corners are recomputed, stats' contents are free).
PLAN_CHECKED = ("format", "scenario", "status", "message", "robot", "states", "segments")


@FUZZ
@given(data=st.data())
def test_a_mutated_plan_file_field_is_refused(tmp_path_factory, capsys, data):
    tmp = tmp_path_factory.mktemp("p")
    good = plan_data()
    fields = [(p, v) for p, v in leaves(good) if p[0] in PLAN_CHECKED and p[2:3] != ("modules",)]
    assert (("robot", "modules"), 4) in fields
    fields += [(("stats",), {})]
    path, value = data.draw(st.sampled_from(fields), label="field")
    bad = data.draw(st.one_of(st.text(), st.lists(st.integers()), st.integers()) if path == ("stats",) else hostile(value),
                    label="value")
    f = tmp / "p.plan.json"
    f.write_text(json.dumps(replaced(good, path, bad), allow_nan=True))
    assert_refused(capsys, ["view", f, "-o", tmp / "v.html", "-q"], f, tmp / "v.html")


# -- the corpus: the kinds of the issue ---------------------------------------------------------------------------
def text_case(text: str | bytes):
    return lambda tmp: (tmp / "s.yaml").write_bytes(text if isinstance(text, bytes) else text.encode())


def field_case(path, value):
    return lambda tmp: write_yaml(tmp / "s.yaml", replaced(SCENARIO, path, value))


GOOD_TEXT = yaml.safe_dump(SCENARIO)
SCENARIO_CORPUS = {
    "duplicated-map": text_case(GOOD_TEXT + "map: {size: [10, 10]}\n"),
    "alias": text_case("x: &a [1, 2]\n" + GOOD_TEXT.replace("name: small", "name: *a")),
    "latin-1": text_case(GOOD_TEXT.replace("small", "caf\xe9").encode("latin-1")),
    "deep-nesting": text_case(GOOD_TEXT + "description: " + "[" * 3000 + "]" * 3000 + "\n"),
    "400-digits": field_case(("map", "size", 0), int("9" * 400)),
    "1e308-step": field_case(("planner", "angle_step"), 1e308),
    "name-list": field_case(("name",), ["a", "b"]),
    "angle-step-1e12": field_case(("planner", "angle_step"), 1e12),
    "angle-step-1e-9": field_case(("planner", "angle_step"), 1e-9),
    "modules-1e9": field_case(("robot", "modules"), 10**9),
    "resolution-1e8": field_case(("map", "resolution"), 1e8),
    # a leg on a big map is prepared in a window about it (drina.search.window), so a huge map is refused when the
    # mission needs all of it: here from one corner of a 200 m floor at 1 cm to the other
    "huge-map": lambda tmp: write_yaml(tmp / "s.yaml", replaced(replaced(SCENARIO, ("map", "size"), [20000, 20000]),
                                                                ("goals", 0, "x"), 19970)),
    "warp-drive": field_case(("planner",), {"engine": "warp-drive"}),
    "unknown-option": field_case(("planner",), {"no_such_option": True}),
    "max-memory-nonsense": field_case(("planner",), {"max_memory_gb": -1}),
}


@pytest.mark.parametrize("case", sorted(SCENARIO_CORPUS))
def test_corpus_scenario_is_refused(tmp_path, capsys, case):
    SCENARIO_CORPUS[case](tmp_path)
    f = tmp_path / "s.yaml"
    assert_refused(capsys, ["plan", f, "-o", tmp_path / "p.json", "-q"], f, tmp_path / "p.json")


ROS_CORPUS = {
    "occupied-2": {"occupied_thresh": 2},
    "free-above-occupied": {"free_thresh": 0.8, "occupied_thresh": 0.6},
    "origin-empty": {"origin": []},
    "origin-one": {"origin": [1.0]},
    "origin-nan": {"origin": [float("nan"), 0.0, 0.0]},
    "yaw-nan": {"origin": [0.0, 0.0, float("nan")]},
    "resolution-string": {"resolution": "0.05"},
    "mode-raw": {"mode": "raw"},
    "mode-unknown": {"mode": "fancy"},
    "negate-2": {"negate": 2},
}


@pytest.mark.parametrize("case", sorted(ROS_CORPUS))
def test_corpus_ros_map_is_refused(tmp_path, capsys, case):
    f = ros_files(tmp_path, {**ROS, **ROS_CORPUS[case]})
    assert_refused(capsys, ["plan", f, "-o", tmp_path / "p.json", "-q"], tmp_path / "room.yaml", tmp_path / "p.json")


def test_a_latin_1_ros_map_is_refused(tmp_path, capsys):
    f = ros_files(tmp_path, ROS)
    (tmp_path / "room.yaml").write_bytes(yaml.safe_dump(ROS).encode() + "# caf\xe9\n".encode("latin-1"))
    line = assert_refused(capsys, ["plan", f, "-o", tmp_path / "p.json"], tmp_path / "room.yaml", tmp_path / "p.json")
    assert "not UTF-8" in line


def plan_case(change):
    def make(tmp: Path) -> None:
        d = plan_data()
        change(d)
        (tmp / "p.plan.json").write_text(json.dumps(d))
    return make


PLAN_CORPUS = {
    "stats-list": plan_case(lambda d: d.update(stats=[1, 2])),
    "stats-string": plan_case(lambda d: d.update(stats="fast")),
    "segment-past-states": plan_case(lambda d: d.update(segments=[{"goal": 0, "first_state": 0, "last_state": 99}])),
    "modules-1e9": plan_case(lambda d: d["robot"].update(modules=10**9)),
    "nan-state": plan_case(lambda d: d["states"][1].update(x=float("nan"))),
    "inf-state": plan_case(lambda d: d["states"][1].update(y=float("inf"))),
    "short-q": plan_case(lambda d: d["states"][0].update(q=[0, 0])),
    "duplicated-key": lambda tmp: (tmp / "p.plan.json").write_text('{"format": "drina-plan/1", "format": "x"}'),
    "deep": lambda tmp: (tmp / "p.plan.json").write_text("[" * 200000 + "]" * 200000),
    "latin-1": lambda tmp: (tmp / "p.plan.json").write_bytes(json.dumps(plan_data()).replace("open-space", "caf\xe9")
                                                                .encode("latin-1")),
    "not-an-object": lambda tmp: (tmp / "p.plan.json").write_text("[1, 2]"),
}


@pytest.mark.parametrize("case", sorted(PLAN_CORPUS))
@pytest.mark.parametrize("command,suffix", [("view", ".html"), ("plot", ".png")])
def test_corpus_plan_file_is_refused(tmp_path, capsys, case, command, suffix):
    PLAN_CORPUS[case](tmp_path)
    f = tmp_path / "p.plan.json"
    assert_refused(capsys, [command, f, "-o", tmp_path / f"out{suffix}", "-q"], f, tmp_path / f"out{suffix}")


# -- memory bombs: refused in a subprocess whose address space is capped -------------------------------------------
ADDRESS_SPACE = 3 * 1024**3  # numba and LLVM map about 1 GB; every bomb here would pass 3 GB by far


def _capped() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (ADDRESS_SPACE, ADDRESS_SPACE))


def png_header_bomb(path: Path, width: int, height: int) -> None:
    """A PNG that declares ``width`` x ``height`` grey pixels (its data is cut short: a reader must refuse it first)."""
    def chunk(kind: bytes, body: bytes) -> bytes:
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    data = zlib.compress(b"\0" * (width + 1) * 4)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", data) + chunk(b"IEND", b""))


def _alias_bomb(tmp: Path) -> list:
    levels = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    levels += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, 10)]
    (tmp / "s.yaml").write_text("\n".join(levels) + "\n" + GOOD_TEXT.replace("name: small", "name: *a9"))
    return ["plan", tmp / "s.yaml", "-o", tmp / "out.json"]


def _map_bomb(tmp: Path) -> list:
    write_yaml(tmp / "s.yaml", replaced(replaced(SCENARIO, ("map", "size"), [1e6, 1e6]), ("map", "resolution"), 0.01))
    return ["plan", tmp / "s.yaml", "-o", tmp / "out.json"]


def _png_bomb(tmp: Path) -> list:
    png_header_bomb(tmp / "bomb.png", 30000, 30000)
    write_yaml(tmp / "s.yaml", replaced(SCENARIO, ("map", "image"), {"file": "bomb.png"}))
    return ["plan", tmp / "s.yaml", "-o", tmp / "out.json"]


def _ros_bomb(tmp: Path) -> list:
    png_header_bomb(tmp / "room.pgm", 20000, 20000)  # a PNG under a .pgm name: Pillow reads it by content
    write_yaml(tmp / "room.yaml", ROS)
    write_yaml(tmp / "s.yaml", replaced(SCENARIO, ("map",), {"ros_map": "room.yaml"}))
    return ["plan", tmp / "s.yaml", "-o", tmp / "out.json"]


def _plan_modules_bomb(tmp: Path) -> list:
    d = plan_data()
    d["robot"]["modules"] = 10**9
    d["states"] = [dict(s, q=[0] * 10) for s in d["states"]]
    (tmp / "p.plan.json").write_text(json.dumps(d))
    return ["view", tmp / "p.plan.json", "-o", tmp / "out.html"]


def _plan_states_bomb(tmp: Path) -> list:
    d = plan_data()
    d["states"] = d["states"][:1] * 100_000  # a 15 MB plan file: about 0.2 GB once parsed, over a 0.1 GB cap
    (tmp / "p.plan.json").write_text(json.dumps(d))
    return ["view", tmp / "p.plan.json", "-o", tmp / "out.html", "--max-memory-gb", "0.1"]


def _figure_bomb(tmp: Path) -> list:
    (tmp / "p.plan.json").write_text(json.dumps(plan_data()))
    return ["plot", tmp / "p.plan.json", "-o", tmp / "out.png", "--dpi", "100000"]


BOMBS = {"alias": _alias_bomb, "map-1e6-at-0.01": _map_bomb, "png-30000x30000": _png_bomb, "ros-20000x20000": _ros_bomb,
         "plan-modules-1e9": _plan_modules_bomb, "plan-100k-states": _plan_states_bomb, "plot-dpi": _figure_bomb}


@pytest.mark.skipif(sys.platform != "linux", reason="RLIMIT_AS caps the address space on Linux only")
@pytest.mark.parametrize("case", sorted(BOMBS))
def test_a_memory_bomb_is_refused_within_bounded_memory(tmp_path, case):
    argv = [str(a) for a in BOMBS[case](tmp_path)]
    out = argv[argv.index("-o") + 1]
    file = out if case == "plot-dpi" else argv[1]  # a picture too large for its flags: the line names the picture
    r = subprocess.run([sys.executable, "-m", "drina.cli", *argv], capture_output=True, text=True, timeout=120,
                       preexec_fn=_capped)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and file in lines[0], r.stderr
    assert not Path(out).exists()


def _image_bytes(kind: str) -> bytes:
    import io

    from PIL import Image

    a = np.full((12, 16), 250, dtype=np.uint8)
    a[3:7, 4:9] = 0
    buf = io.BytesIO()
    img = Image.fromarray(a) if kind != "png16" else Image.fromarray(a.astype(np.uint16) * 257)
    img.save(buf, format="PPM" if kind == "pgm" else "PNG")
    return buf.getvalue()


@FUZZ
@given(kind=st.sampled_from(["png", "png16", "pgm"]), data=st.data())
def test_a_corrupted_image_is_read_or_refused_in_one_line(tmp_path_factory, capsys, kind, data):
    tmp = tmp_path_factory.mktemp("i")
    raw = bytearray(_image_bytes(kind))
    for _ in range(data.draw(st.integers(1, 4), label="flips")):
        raw[data.draw(st.integers(0, len(raw) - 1), label="at")] = data.draw(st.integers(0, 255), label="byte")
    cut = data.draw(st.integers(8, len(raw)), label="length")
    (tmp / "room.img").write_bytes(bytes(raw[:cut]))
    f = write_yaml(tmp / "s.yaml", replaced(replaced(SCENARIO, ("map", "image"), {"file": "room.img"}),
                                            ("map", "obstacles"), []))
    code = main(["plan", str(f), "-o", str(tmp / "p.json"), "-q", "--max-expansions", "1", "--engine", "paper"])
    err = capsys.readouterr().err
    assert code in (1, 2), err  # a readable image plans (stopped after one expansion), or it is refused
    if code == 2:
        assert len(err.strip().splitlines()) == 1 and str(f) in err and not (tmp / "p.json").exists(), err
