"""Reading and checking scenario files (format ``drina-scenario/1``, see docs/formats.md).

Every problem is reported as an :class:`~drina.errors.InputError` naming the
file, the field (dotted, e.g. ``goals[1].q``) and what is wrong.
"""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from drina.errors import InputError
from drina.problem import Limits, Pose, Problem
from drina.robot import Robot
from drina.trajectory.limits import parse_drive
from drina.world.map import Map
from drina.world.raster import image_obstacles, ros_map_obstacles

SCENARIO_FORMAT = "drina-scenario/1"

#: A scenario's optional ``expect``: what a correct planner answers ("" when the file does not say).
EXPECTATIONS = ("", "solved", "no_path")

#: Planner fields a scenario may set besides the limits and the angle step;
#: they are passed to the engine as options.
ENGINE_OPTIONS = {"engine", "weight", "heuristic", "cost", "successors", "anytime", "angle_weight", "align_weight",
                  "straight_queue", "straight_weight", "lazy_steps", "shortcut", "refine", "max_memory_gb"}


def shipped_scenarios() -> list[str]:
    """Names of the scenarios that ship with drina (loadable by name)."""
    root = resources.files("drina") / "scenarios"
    return sorted(p.name[:-5] for p in root.iterdir() if p.name.endswith(".yaml"))


def scenario_path(name_or_path: str | Path) -> Path:
    """A file path for a scenario given by path or by shipped name."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.exists():
        return p
    shipped = resources.files("drina") / "scenarios" / f"{name_or_path}.yaml"
    if shipped.is_file():
        return Path(str(shipped))
    return p


def load_scenario(name_or_path: str | Path) -> Problem:
    """Read a scenario file (or a shipped scenario by name) into a Problem."""
    path = scenario_path(name_or_path)
    file = str(path)
    if not path.is_file():
        known = ", ".join(shipped_scenarios())
        raise InputError(f"no such scenario file or shipped scenario (shipped: {known})", file=file)
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read the file: {exc}", file=file) from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        what = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise InputError(f"malformed YAML{where}: {what}", file=file) from None
    try:
        return parse_scenario(data, base=path.parent, source=file)
    except InputError as exc:
        raise exc.located(file=file) from None


def parse_scenario(data: Any, *, base: Path = Path("."), source: str = "") -> Problem:
    """Build a Problem from a scenario mapping (already parsed from YAML)."""
    root = _mapping(data, "")
    _fields(root, "", required={"format", "robot", "map", "start", "goals"},
            optional={"name", "planner", "description", "expect", "world_family"})
    if root["format"] != SCENARIO_FORMAT:
        raise InputError(f"must be {SCENARIO_FORMAT!r}, got {root['format']!r}", field="format")
    robot = _robot(root["robot"])
    drive = parse_drive(root["robot"].get("limits"), root["robot"].get("wheels"))
    world = _map(root["map"], base)
    planner = _mapping(root.get("planner", {}) or {}, "planner")
    _fields(planner, "planner", required=set(), optional={"time_limit", "max_expansions", "angle_step"} | ENGINE_OPTIONS)
    limits = Limits(
        time_limit=_number(planner.get("time_limit", Limits.time_limit), "planner.time_limit", positive=True),
        max_expansions=_integer(planner.get("max_expansions", Limits.max_expansions), "planner.max_expansions", minimum=1),
    )
    angle_step = _number(planner.get("angle_step", 5.0), "planner.angle_step", positive=True)
    options = {k: planner[k] for k in ENGINE_OPTIONS if k in planner}
    start = _pose(root["start"], "start", robot)
    goals_raw = root["goals"]
    if not isinstance(goals_raw, list) or not goals_raw:
        raise InputError("must be a non-empty list of poses", field="goals")
    goals = tuple(_pose(g, f"goals[{i}]", robot) for i, g in enumerate(goals_raw))
    name = root.get("name", Path(source).stem if source else "scenario")
    expect = root.get("expect", "")
    if expect not in EXPECTATIONS:
        raise InputError(f"must be one of {', '.join(e for e in EXPECTATIONS if e)}, got {expect!r}", field="expect")
    family = root.get("world_family", "")
    if not isinstance(family, str):
        raise InputError(f"must be a word, got {family!r}", field="world_family")
    return Problem(robot, world, start, goals, limits, angle_step, str(name), source, options, expect=expect,
                   world_family=family, drive=drive)


# -- pieces ---------------------------------------------------------------------
def _mapping(v: Any, field: str) -> dict:
    if not isinstance(v, dict):
        what = "the file" if not field else "this field"
        raise InputError(f"{what} must be a mapping (key: value), got {type(v).__name__}", field=field)
    return v


def _fields(d: dict, field: str, *, required: set[str], optional: set[str]) -> None:
    prefix = f"{field}." if field else ""
    for k in d:
        if k not in required | optional:
            allowed = ", ".join(sorted(required | optional))
            raise InputError(f"unknown field (allowed here: {allowed})", field=f"{prefix}{k}")
    for k in sorted(required):
        if k not in d:
            raise InputError("missing required field", field=f"{prefix}{k}")


def _number(v: Any, field: str, *, positive: bool = False, nonnegative: bool = False) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise InputError(f"must be a number, got {v!r}", field=field)
    if not math.isfinite(v):
        raise InputError(f"must be a finite number, got {v!r}", field=field)
    if positive and v <= 0:
        raise InputError(f"must be positive, got {v!r}", field=field)
    if nonnegative and v < 0:
        raise InputError(f"must be >= 0, got {v!r}", field=field)
    return float(v)


def _integer(v: Any, field: str, *, minimum: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        if isinstance(v, float) and math.isfinite(v) and v == int(v):
            v = int(v)
        else:
            raise InputError(f"must be an integer, got {v!r}", field=field)
    if v < minimum:
        raise InputError(f"must be at least {minimum}, got {v}", field=field)
    return int(v)


def _robot(v: Any) -> Robot:
    d = _mapping(v, "robot")
    _fields(d, "robot", required={"modules", "side"}, optional={"hinges", "joint_limits", "shapes", "limits", "wheels"})
    modules = _integer(d["modules"], "robot.modules", minimum=2)
    side = _number(d["side"], "robot.side", positive=True)
    hinges = d.get("hinges") or ()
    if not isinstance(hinges, (list, tuple)):
        raise InputError("must be a list of 'adjacent' / 'diagonal'", field="robot.hinges")
    limits = d.get("joint_limits") or []
    if not isinstance(limits, list) or any(not isinstance(r, list) or len(r) != 2 for r in limits):
        raise InputError("must be a list of [lo, hi] pairs, one per hinge", field="robot.joint_limits")
    for i, r in enumerate(limits):
        for j, val in enumerate(r):
            _number(val, f"robot.joint_limits[{i}][{j}]")
    shapes_raw = _mapping(d.get("shapes", {}) or {}, "robot.shapes")
    shapes = {}
    for name, q in shapes_raw.items():
        if not isinstance(q, list):
            raise InputError("must be a list of angles", field=f"robot.shapes.{name}")
        shapes[str(name)] = tuple(_number(a, f"robot.shapes.{name}") for a in q)
    return Robot(modules, side, tuple(hinges), tuple(tuple(r) for r in limits), shapes)


def _map(v: Any, base: Path) -> Map:
    d = _mapping(v, "map")
    _fields(d, "map", required=set(), optional={"size", "resolution", "inflation", "obstacles", "image", "ros_map"})
    resolution = _number(d.get("resolution", 1.0), "map.resolution", positive=True)
    inflation = _number(d.get("inflation", 2.0), "map.inflation", nonnegative=True)
    obstacles = []
    size = None
    if "ros_map" in d:
        ref = d["ros_map"]
        if not isinstance(ref, str):
            raise InputError("must be the path of a ROS map_server YAML file", field="map.ros_map")
        polys, size, _origin = ros_map_obstacles(base / ref)
        obstacles.extend(polys)
    if "size" in d:
        s = d["size"]
        if not isinstance(s, list) or len(s) != 2:
            raise InputError("must be [width, height]", field="map.size")
        size = (_number(s[0], "map.size[0]", positive=True), _number(s[1], "map.size[1]", positive=True))
    if size is None:
        raise InputError("missing required field (or give a ros_map)", field="map.size")
    raw = d.get("obstacles", []) or []
    if not isinstance(raw, list):
        raise InputError("must be a list of polygons", field="map.obstacles")
    for i, poly in enumerate(raw):
        f = f"map.obstacles[{i}]"
        if not isinstance(poly, list):
            raise InputError("must be a list of [x, y] vertices", field=f)
        for j, pt in enumerate(poly):
            if not isinstance(pt, list) or len(pt) != 2:
                raise InputError(f"vertex {j} must be [x, y]", field=f)
            _number(pt[0], f"{f}[{j}][0]")
            _number(pt[1], f"{f}[{j}][1]")
        obstacles.append(Map.polygon(poly, field=f))
    if "image" in d:
        img = _mapping(d["image"], "map.image")
        _fields(img, "map.image", required={"file"}, optional={"origin"})
        if not isinstance(img["file"], str):
            raise InputError("must be a file path", field="map.image.file")
        origin = img.get("origin", [0, 0])
        if not isinstance(origin, list) or len(origin) != 2:
            raise InputError("must be [x, y]", field="map.image.origin")
        ox = _number(origin[0], "map.image.origin[0]")
        oy = _number(origin[1], "map.image.origin[1]")
        obstacles.extend(image_obstacles(base / img["file"], resolution, (ox, oy)))
    return Map(size[0], size[1], tuple(obstacles), resolution, inflation)


def _pose(v: Any, field: str, robot: Robot) -> Pose:
    d = _mapping(v, field)
    _fields(d, field, required={"x", "y"}, optional={"q", "shape", "heading"})
    x = _number(d["x"], f"{field}.x")
    y = _number(d["y"], f"{field}.y")
    if ("q" in d) == ("shape" in d):
        raise InputError("give either q (all angles) or shape (a name), not both or neither", field=field)
    if "q" in d:
        if "heading" in d:
            raise InputError("heading goes with shape; with q, q1 is the heading", field=f"{field}.heading")
        q = d["q"]
        if not isinstance(q, list):
            raise InputError(f"must be a list of {robot.modules} angles", field=f"{field}.q")
        for i, a in enumerate(q):
            _number(a, f"{field}.q[{i}]")
        return Pose(x, y, robot.check_angles(q, field=f"{field}.q"))
    heading = _number(d["heading"], f"{field}.heading") if "heading" in d else None
    try:
        return Pose(x, y, robot.shape(str(d["shape"]), heading))
    except InputError as exc:
        exc.field = f"{field}.shape"
        raise exc from None
