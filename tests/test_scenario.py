"""Bad input: each gets a one-line error naming the file, the field and the problem (exit code 2)."""

import copy
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image

from drina.errors import InputError
from drina.planner import check_problem
from drina.scenario import load_scenario, shipped_scenarios

GOOD = {
    "format": "drina-scenario/1",
    "name": "small",
    "robot": {"modules": 4, "side": 10},
    "map": {
        "size": [120, 80],
        "resolution": 1,
        "inflation": 2,
        "obstacles": [[[55, 0], [65, 0], [65, 15], [55, 15]]],
    },
    "start": {"x": 30, "y": 40, "shape": "O"},
    "goals": [{"x": 70, "y": 40, "shape": "O"}],
    "planner": {"time_limit": 10, "max_expansions": 1000},
}


def write(tmp_path: Path, data, name="s.yaml") -> Path:
    p = tmp_path / name
    p.write_text(data if isinstance(data, str) else yaml.safe_dump(data))
    return p


def mutate(path_value):
    """Copy GOOD and set (or delete, for value ...) one dotted field."""
    d = copy.deepcopy(GOOD)
    for dotted, value in path_value:
        node = d
        keys = dotted.split(".")
        for k in keys[:-1]:
            node = node[int(k)] if isinstance(node, list) else node[k]
        last = keys[-1]
        if value is ...:
            del node[last]
        elif isinstance(node, list):
            node[int(last)] = value
        else:
            node[last] = value
    return d


CASES = [
    # (id, scenario text or mutation, field in message, problem in message)
    ("malformed-yaml", "format: drina-scenario/1\nrobot: {modules: 4, side: 10\n", "", "malformed YAML"),
    ("not-a-mapping", "- just\n- a list\n", "", "must be a mapping"),
    ("missing-field", [("start", ...)], "start", "missing required field"),
    ("unknown-field", [("robot.colour", "red")], "robot.colour", "unknown field"),
    ("unknown-top-field", [("speed", 3)], "speed", "unknown field"),
    ("wrong-format", [("format", "drina-scenario/9")], "format", "must be 'drina-scenario/1'"),
    ("wrong-number-of-angles", [("start", {"x": 30, "y": 40, "q": [90, 0, -135]})], "start.q", "needs 4 angles"),
    ("angle-out-of-range", [("start", {"x": 30, "y": 40, "q": [90, 0, 135, 135]})], "start.q", "outside its joint range"),
    ("unknown-shape", [("goals.0.shape", "W")], "goals[0].shape", "unknown shape 'W'"),
    ("q-and-shape", [("start.q", [90, 0, -135, -135])], "start", "either q"),
    ("start-in-collision", [("start.x", 60), ("start.y", 12)], "start", "collides"),
    ("goal-self-colliding", [("goals.0", {"x": 70, "y": 40, "q": [0, -180, -135, -135]})], "goals[0]", "self-collides"),
    ("start-outside-map", [("start.x", 500)], "start", "outside the map"),
    ("goal-at-boundary", [("goals.0.x", 6)], "goals[0]", "map boundary"),
    ("non-polygon-obstacle", [("map.obstacles", [[[0, 0], [10, 10]]])], "map.obstacles[0]", "at least 3"),
    ("degenerate-obstacle", [("map.obstacles", [[[0, 0], [10, 10], [20, 20]]])], "map.obstacles[0]", "enclose no area"),
    ("self-crossing-obstacle", [("map.obstacles", [[[0, 0], [10, 10], [10, 0], [0, 10]]])], "map.obstacles[0]",
     "not a simple polygon"),
    ("obstacle-not-a-list", [("map.obstacles", [5])], "map.obstacles[0]", "list of [x, y]"),
    ("missing-image", [("map.image", {"file": "nowhere.png"})], "map.image.file", "image file not found"),
    ("missing-ros-map", [("map.ros_map", "nowhere.yaml")], "map.ros_map", "not found"),
    ("non-numeric", [("start.x", "left")], "start.x", "must be a number"),
    ("nan", [("start.y", float("nan"))], "start.y", "finite"),
    ("nan-angle", [("start", {"x": 30, "y": 40, "q": [90, 0, float("nan"), -135]})], "start.q[2]", "finite"),
    ("bool-is-not-a-number", [("robot.side", True)], "robot.side", "must be a number"),
    ("zero-side", [("robot.side", 0)], "robot.side", "positive"),
    ("negative-resolution", [("map.resolution", -1)], "map.resolution", "positive"),
    ("zero-time-limit", [("planner.time_limit", 0)], "planner.time_limit", "positive"),
    ("zero-expansions", [("planner.max_expansions", 0)], "planner.max_expansions", "at least 1"),
    ("one-module", [("robot.modules", 1)], "robot.modules", "at least 2"),
    ("bad-hinge", [("robot.hinges", ["adjacent", "sideways", "diagonal"])], "robot.hinges[1]", "adjacent"),
    ("hinge-count", [("robot.hinges", ["adjacent"])], "robot.hinges", "needs 3 entries"),
    ("no-goals", [("goals", [])], "goals", "non-empty"),
    ("goal-off-grid", [("goals.0.x", 70.5)], "goals[0]", "off the grid"),
    ("goal-angle-off-lattice", [("goals.0", {"x": 70, "y": 40, "shape": "O", "heading": 92})], "goals[0]",
     "multiple of the angle step"),
    ("angle-step-not-dividing-360", [("planner.angle_step", 7)], "planner.angle_step", "divide 360"),
    ("negative-inflation", [("map.inflation", -2)], "map.inflation", ">= 0"),
    ("bad-size", [("map.size", [100])], "map.size", "[width, height]"),
]


def problem_error(tmp_path, spec) -> InputError:
    path = write(tmp_path, spec if isinstance(spec, str) else mutate(spec))
    with pytest.raises(InputError) as info:
        check_problem(load_scenario(path))
    return info.value


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_reported_with_file_field_and_problem(tmp_path, case):
    _, spec, field, problem = case
    err = problem_error(tmp_path, spec)
    msg = str(err)
    assert "\n" not in msg
    assert msg.startswith(str(tmp_path / "s.yaml") + ": ")
    assert field in msg, msg
    if field:
        assert err.field == field, msg
    assert problem in msg, msg


def test_good_scenario_loads(tmp_path):
    problem = load_scenario(write(tmp_path, GOOD))
    check_problem(problem)
    assert problem.robot.modules == 4
    assert problem.goals[0].q == (90.0, 0.0, -135.0, -135.0)
    assert problem.limits.max_expansions == 1000


def test_angles_equal_modulo_360(tmp_path):
    d = mutate([("goals.0", {"x": 70, "y": 40, "q": [450, -360, -135, 225]})])
    problem = load_scenario(write(tmp_path, d))
    assert problem.goals[0].q == (90.0, 0.0, -135.0, -135.0)


@pytest.mark.parametrize("name", shipped_scenarios())
def test_shipped_scenarios_load(name):
    check_problem(load_scenario(name))


def test_cli_bad_input_exits_2_with_one_line_and_no_plan(tmp_path):
    path = write(tmp_path, mutate([("start.x", "left")]))
    out = tmp_path / "plan.json"
    r = subprocess.run([sys.executable, "-m", "drina.cli", "plan", str(path), "-o", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "start.x" in lines[0] and str(path) in lines[0]
    assert "Traceback" not in r.stderr
    assert not out.exists()


def test_image_map(tmp_path):
    img = np.full((80, 120), 255, dtype=np.uint8)
    img[80 - 15:, 55:65] = 0  # rows counted from the top: the bottom 15 rows
    Image.fromarray(img).save(tmp_path / "room.png")
    d = mutate([("map.obstacles", ...), ("map.image", {"file": "room.png"})])
    problem = load_scenario(write(tmp_path, d))
    (poly,) = problem.world.obstacles
    assert poly.bounds == (55.0, 0.0, 65.0, 15.0)


def test_ros_map_is_converted_from_metres(tmp_path):
    # 60 x 40 pixels of 2 cm (0.02 m): a 120 x 80 cm map; one occupied block.
    img = np.full((40, 60), 254, dtype=np.uint8)
    img[40 - 8:, 27:33] = 0
    img[0:2, 0:2] = 205  # unknown: treated as an obstacle
    Image.fromarray(img).save(tmp_path / "room.pgm")
    (tmp_path / "room.yaml").write_text(
        "image: room.pgm\nresolution: 0.02\norigin: [-1.0, -0.5, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    d = mutate([("map.obstacles", ...), ("map.size", ...), ("map.ros_map", "room.yaml")])
    problem = load_scenario(write(tmp_path, d))
    assert (problem.world.width, problem.world.height) == (120.0, 80.0)
    bounds = sorted(p.bounds for p in problem.world.obstacles)
    assert bounds == [(0.0, 76.0, 4.0, 80.0), (54.0, 0.0, 66.0, 16.0)]


def test_planner_fields_are_the_engine_s_own(tmp_path):
    """Whatever options the engine has (split, direction, ... today), a scenario may set exactly those."""
    from drina.planner import ENGINES, accepted_options

    for option in sorted(accepted_options(ENGINES["fast"]) - {"max_memory_gb"}):  # that one is checked here too
        assert load_scenario(write(tmp_path, mutate([("planner", {option: True})]))).options == {option: True}
    with pytest.raises(InputError, match=r"allowed for engine 'paper': angle_step, engine, max_expansions, "
                                         r"max_memory_gb, snap, time_limit, weight\)") as err:
        load_scenario(write(tmp_path, mutate([("planner", {"engine": "paper", "split": True})])))
    assert err.value.field == "planner.split"
    with pytest.raises(InputError, match="unknown engine 'warp-drive'") as err:
        load_scenario(write(tmp_path, mutate([("planner", {"engine": "warp-drive"})])))
    assert str(err.value).startswith(str(tmp_path / "s.yaml") + ": planner.engine: ")
