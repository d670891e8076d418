"""Raster maps as users have them: pixel size, negate, threshold, a size from the image, ROS poses, snapping."""

import copy
import warnings

import numpy as np
import pytest
import yaml
from PIL import Image

import drina
from drina.errors import InputError, MapWarning
from drina.planner import check_problem
from drina.validate import validate_plan

BASE = {
    "format": "drina-scenario/1",
    "robot": {"modules": 4, "side": 10},
    "map": {"resolution": 1, "inflation": 2},
    "start": {"x": 30, "y": 40, "shape": "O"},
    "goals": [{"x": 70, "y": 40, "shape": "O"}],
    "planner": {"time_limit": 20, "max_expansions": 200000},
}


def scenario(tmp_path, map_fields=None, **top):
    d = copy.deepcopy(BASE)
    d["map"].update(map_fields or {})
    d.update(top)
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(d))
    return path


def room(tmp_path, *, light_walls=False, shape=(80, 120), name="room.png"):
    """A 120 x 80 px image: free, one block at the bottom (columns 55..65, 15 rows)."""
    img = np.full(shape, 255, dtype=np.uint8)
    img[shape[0] - 15:, 55:65] = 0
    if light_walls:
        img = 255 - img
    Image.fromarray(img).save(tmp_path / name)
    return name


def test_the_image_gives_the_map_its_size_and_its_pixel_size(tmp_path):
    room(tmp_path)
    world = drina.load_scenario(scenario(tmp_path, {"image": {"file": "room.png", "resolution": 0.5}})).world
    assert (world.width, world.height) == (60.0, 40.0)
    assert [o.bounds for o in world.obstacles] == [(27.5, 0.0, 32.5, 7.5)]
    assert world.raster == "map.image" and world.raster_occupied == pytest.approx(150 / 9600)


def test_a_size_that_differs_from_the_image_is_warned_of(tmp_path):
    room(tmp_path)
    path = scenario(tmp_path, {"image": {"file": "room.png"}, "size": [100, 80]})
    with pytest.warns(MapWarning, match="map.size 100 x 80 differs from map.image's extent 120 x 80"):
        assert drina.load_scenario(path).world.width == 100
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        drina.load_scenario(scenario(tmp_path, {"image": {"file": "room.png"}, "size": [120, 80]}))


def test_negate_and_threshold(tmp_path):
    room(tmp_path, light_walls=True)
    world = drina.load_scenario(scenario(tmp_path, {"image": {"file": "room.png", "negate": True}})).world
    assert [o.bounds for o in world.obstacles] == [(55.0, 0.0, 65.0, 15.0)]
    img = np.full((80, 120), 200, dtype=np.uint8)  # light grey everywhere, a darker grey block
    img[65:, 55:65] = 150
    Image.fromarray(img).save(tmp_path / "grey.png")
    assert not drina.load_scenario(scenario(tmp_path, {"image": {"file": "grey.png"}})).world.obstacles
    world = drina.load_scenario(scenario(tmp_path, {"image": {"file": "grey.png", "threshold": 180}})).world
    assert [o.bounds for o in world.obstacles] == [(55.0, 0.0, 65.0, 15.0)]


@pytest.mark.parametrize(("fields", "field", "problem"), [
    ({"negate": 1}, "map.image.negate", "must be true or false"),
    ({"threshold": 300}, "map.image.threshold", "must be in [0, 255]"),
    ({"resolution": 0}, "map.image.resolution", "must be positive"),
    ({"size": ...}, "map.image", "lies left of or below"),
])
def test_bad_image_fields(tmp_path, fields, field, problem):
    room(tmp_path)
    image = {"file": "room.png", **{k: v for k, v in fields.items() if v is not ...}}
    if "size" in fields:
        image["origin"] = [-200, 0]
    with pytest.raises(InputError, match=f"{field}: .*{problem}".replace("[", r"\[")):
        drina.load_scenario(scenario(tmp_path, {"image": image}))


def test_an_inverted_image_gets_a_hint(tmp_path):
    room(tmp_path, light_walls=True)
    problem = drina.load_scenario(scenario(tmp_path, {"image": {"file": "room.png"}}))
    with pytest.raises(InputError, match=r"start: the pose collides.*is the image inverted\? 98 % of map.image's"):
        check_problem(problem)
    no_hint = drina.load_scenario(scenario(tmp_path, {"size": [120, 80], "obstacles": [[[0, 0], [60, 0], [60, 60]]]}))
    with pytest.raises(InputError) as err:
        check_problem(no_hint)
    assert "inverted" not in err.value.problem


def ros_map(tmp_path, mode="trinary", *, alpha=False):
    """60 x 40 px of 2 cm; a black block, an unknown (205) corner and a mid-grey (150) strip."""
    grey = np.full((40, 60), 254, dtype=np.uint8)
    grey[32:, 27:33] = 0
    grey[0:2, 0:2] = 205
    grey[10:12, 40:50] = 150
    if alpha:
        a = np.full(grey.shape, 255, dtype=np.uint8)
        a[10:11, 40:50] = 128
        Image.fromarray(np.dstack([grey, a]), "LA").save(tmp_path / "room.png")
    else:
        Image.fromarray(grey).save(tmp_path / "room.png")
    (tmp_path / "room.yaml").write_text(f"image: room.png\nresolution: 0.02\norigin: [-1.0, -0.5, 0.0]\nmode: {mode}\n")
    return "room.yaml"


def test_ros_modes(tmp_path):
    def bounds(**kw):
        path = scenario(tmp_path, {"ros_map": ros_map(tmp_path, **kw)})
        return sorted(o.bounds for o in drina.load_scenario(path).world.obstacles)

    block, corner, strip = (54.0, 0.0, 66.0, 16.0), (0.0, 76.0, 4.0, 80.0), (80.0, 56.0, 100.0, 60.0)
    assert bounds() == sorted([block, corner, strip])  # trinary: in between is unknown
    assert bounds(mode="scale") == [block]  # scale: in between is a cost, not an obstacle
    assert bounds(mode="scale", alpha=True) == [block, (80.0, 58.0, 100.0, 60.0)]  # ... unless not opaque
    with pytest.raises(InputError, match="mode raw is not supported"):
        bounds(mode="raw")


def test_ros_poses_in_metres(tmp_path):
    ref = ros_map(tmp_path)
    start, goal = {"x": -0.7, "y": -0.1, "shape": "O"}, {"x": -0.3, "y": -0.1, "shape": "O"}
    problem = drina.load_scenario(scenario(tmp_path, {"ros_map": ref}, start=start, goals=[goal], pose_frame="ros_map"))
    assert (problem.start.x, problem.start.y, problem.goals[0].x) == (30.0, 40.0, 70.0)
    with pytest.raises(InputError, match="pose_frame: ros_map poses need a map.ros_map"):
        drina.load_scenario(scenario(tmp_path, {"size": [120, 80]}, pose_frame="ros_map"))
    with pytest.raises(InputError, match="pose_frame: must be one of drina, ros_map"):
        drina.load_scenario(scenario(tmp_path, {"size": [120, 80]}, pose_frame="metres"))


def test_snap_moves_a_goal_to_the_nearest_valid_state_and_without_it_the_error_names_it(tmp_path):
    walls = {"size": [120, 80], "obstacles": [[[55, 0], [65, 0], [65, 15], [55, 15]]]}
    off = [{"x": 70.4, "y": 40, "q": [92, 0, -135, -135]}]
    with pytest.raises(InputError, match=r"goals\[0\]: x = 70.4 is off the grid.*nearest valid lattice state is "
                                         r"\{x: 70, y: 40, q: \[90, 0, -135, -135\]\}"):
        check_problem(drina.load_scenario(scenario(tmp_path, walls, goals=off)))
    hit = [{"x": 60, "y": 12, "shape": "O"}]
    with pytest.raises(InputError, match=r"goals\[0\]: the pose collides.*nearest valid lattice state is \{x: 60, y: 22"):
        check_problem(drina.load_scenario(scenario(tmp_path, walls, goals=hit)))
    planner = {**BASE["planner"], "snap": True}
    problem = drina.load_scenario(scenario(tmp_path, walls, goals=hit + off, planner=planner))
    plan = drina.plan(problem)
    assert plan.status == "solved"
    assert plan.stats["snapped"] == ["goals[0] snapped to {x: 60, y: 22, q: [90, 0, -135, -135]}",
                                     "goals[1] snapped to {x: 70, y: 40, q: [90, 0, -135, -135]}"]
    assert validate_plan(plan, problem) == []
    with pytest.raises(InputError, match="planner.snap: must be true or false"):
        drina.load_scenario(scenario(tmp_path, walls, planner={"snap": "yes"}))


def test_snap_moves_a_colliding_start(tmp_path):
    walls = {"size": [120, 80], "obstacles": [[[55, 0], [65, 0], [65, 15], [55, 15]]]}
    problem = drina.load_scenario(scenario(tmp_path, walls, start={"x": 61, "y": 13, "shape": "O"}))
    plan = drina.plan(problem, snap=True)
    assert plan.status == "solved" and plan.stats["snapped"][0].startswith("start snapped to {x: 61, y: 22")
    assert validate_plan(plan, plan.problem) == []
