"""Reading and checking scenario files (format ``drina-scenario/1``, see docs/formats.md).

Every problem is reported as an :class:`~drina.errors.InputError` naming the
file, the field (dotted, e.g. ``goals[1].q``) and what is wrong.
"""

from __future__ import annotations

import math
import warnings
from importlib import resources
from pathlib import Path
from typing import Any

from drina.errors import InputError, MapWarning
from drina.problem import Limits, Pose, Problem
from drina.robot import Robot
from drina.safe_yaml import load_yaml
from drina.trajectory.limits import parse_drive
from drina.world.map import Map
from drina.world.raster import DEFAULT_THRESHOLD, Raster, image_obstacles, read_ros_meta, ros_map_obstacles

SCENARIO_FORMAT = "drina-scenario/1"

#: A scenario's optional ``expect``: what a correct planner answers ("" when the file does not say).
EXPECTATIONS = ("", "solved", "no_path")

#: Planner fields of the scenario itself; every other ``planner:`` field must be an option of the engine
#: (``planner.engine``, else the default engine), as its own signature says (:func:`planner_fields`).
SCENARIO_PLANNER_FIELDS = {"time_limit", "max_expansions", "angle_step", "engine", "max_memory_gb", "snap"}

#: Sane ranges of the scenario's numbers (the error names the range).
COORDINATE = (-1e7, 1e7)  # positions and vertices (cm): 100 km
ANGLE = (-3600.0, 3600.0)  # degrees
SIZE = (0.0, 1e7)  # map sides (cm)
SIDE = (0.0, 1e5)  # module side (cm)
INFLATION = (0.0, 1e5)
MODULES = (2, 64)
TIME_LIMIT = (0.0, 1e7)  # seconds (four months)
MAX_EXPANSIONS = (1, 10**13)
NAME_LENGTH = 200


def planner_fields(engine: Any) -> tuple[set[str] | None, str]:
    """The ``planner:`` fields a scenario may set for ``engine`` (None: any), and the engine's name.

    The engine's options are read from its own signature
    (:func:`drina.planner.accepted_options`), so that this check and the engine
    never disagree about which options exist.
    """
    from drina.planner import DEFAULT_ENGINE, ENGINES, accepted_options

    name = engine if engine is not None else DEFAULT_ENGINE
    if not isinstance(name, str) or name not in ENGINES:
        raise InputError(f"unknown engine {name!r} (known: {', '.join(sorted(ENGINES))})", field="planner.engine")
    options = accepted_options(ENGINES[name])
    return (None if options is None else SCENARIO_PLANNER_FIELDS | options), name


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


def scenario_summary(path: str | Path, width: int = 100) -> str:
    """A scenario file's first sentence: of its ``description``, else of its opening comment ("" if neither)."""
    try:
        text = Path(path).read_text(encoding="utf-8", errors="replace")[:20_000]
    except OSError:
        return ""
    words = []
    for line in text.splitlines():
        if line.startswith("description:"):
            words = [line.split(":", 1)[1].strip().strip("'\"")]
            break
        if line.startswith("#"):
            words.append(line.lstrip("#").strip())
        elif words:
            break
    import re

    first = re.split(r"(?<!Fig)(?<!Eq)\.\s+(?=[A-Z])", " ".join(w for w in words if w))[0].rstrip(".")
    return first if len(first) <= width else first[: width - 3].rstrip() + "..."


def load_scenario(name_or_path: str | Path) -> Problem:
    """Read a scenario file (or a shipped scenario by name) into a Problem."""
    path = scenario_path(name_or_path)
    file = str(path)
    if not path.is_file():
        known = ", ".join(shipped_scenarios())
        raise InputError(f"no such scenario file or shipped scenario (shipped: {known})", file=file)
    data = load_yaml(path)
    try:
        return parse_scenario(data, base=path.parent, source=file)
    except InputError as exc:
        raise exc.located(file=file) from None


def parse_scenario(data: Any, *, base: Path = Path("."), source: str = "") -> Problem:
    """Build a Problem from a scenario mapping (already parsed from YAML)."""
    root = _mapping(data, "")
    _fields(root, "", required={"format", "robot", "map", "start", "goals"},
            optional={"name", "planner", "description", "expect", "world_family", "pose_frame", "sensor"})
    if root["format"] != SCENARIO_FORMAT:
        raise InputError(f"must be {SCENARIO_FORMAT!r}, got {root['format']!r}", field="format")
    robot = _robot(root["robot"])
    drive = parse_drive(root["robot"].get("limits"), root["robot"].get("wheels"))
    planner = _mapping(root.get("planner", {}) or {}, "planner")
    from drina.memory_budget import max_memory_gb

    limit_gb = max_memory_gb(planner.get("max_memory_gb"))
    inputs = [source] if source else []
    world, ros_origin = _map(root["map"], base, limit_gb, inputs)
    _planner_fields(planner)
    if not isinstance(planner.get("snap", False), bool):
        raise InputError(f"must be true or false, got {_shown(planner['snap'])}", field="planner.snap")
    limits = Limits(
        time_limit=_number(planner.get("time_limit", Limits.time_limit), "planner.time_limit", positive=True,
                           within=TIME_LIMIT),
        max_expansions=_integer(planner.get("max_expansions", Limits.max_expansions), "planner.max_expansions",
                                within=MAX_EXPANSIONS),
    )
    from drina.planner import ANGLE_STEP_RANGE

    angle_step = _number(planner.get("angle_step", 5.0), "planner.angle_step", within=ANGLE_STEP_RANGE)
    options = {k: v for k, v in planner.items() if k not in {"time_limit", "max_expansions", "angle_step"}}
    start = _pose(root["start"], "start", robot)
    goals_raw = root["goals"]
    if not isinstance(goals_raw, list) or not goals_raw:
        raise InputError("must be a non-empty list of poses", field="goals")
    goals = tuple(_pose(g, f"goals[{i}]", robot) for i, g in enumerate(goals_raw))
    start, goals = _in_map_frame(root.get("pose_frame", "drina"), ros_origin, start, goals)
    name = _name(root.get("name", Path(source).stem if source else "scenario"))
    if "description" in root and not isinstance(root["description"], (str, type(None))):
        raise InputError(f"must be text, got {type(root['description']).__name__}", field="description")
    expect = root.get("expect", "")
    if expect not in EXPECTATIONS:
        raise InputError(f"must be one of {', '.join(e for e in EXPECTATIONS if e)}, got {_shown(expect)}",
                         field="expect")
    family = root.get("world_family", "")
    if not isinstance(family, str) or len(family) > NAME_LENGTH:
        raise InputError(f"must be a word, got {_shown(family)}", field="world_family")
    from drina.simulate.fields import parse_surroundings

    surroundings = parse_surroundings(root["map"], root.get("sensor"), robot, world, start)
    return Problem(robot, world, start, goals, limits, angle_step, name, source, options, expect=expect,
                   world_family=family, drive=drive, inputs=tuple(inputs), surroundings=surroundings)


def _planner_fields(planner: dict) -> None:
    """Refuse an unknown engine, and a ``planner:`` field that is neither the scenario's nor an option of the engine."""
    from drina.planner import ENGINES

    engine = planner.get("engine")
    if engine is not None and (not isinstance(engine, str) or engine not in ENGINES):
        raise InputError(f"unknown engine {_shown(engine)} (known: {', '.join(sorted(ENGINES))})", field="planner.engine")
    if set(planner) - SCENARIO_PLANNER_FIELDS:  # only then is the engine's signature read (the fast one imports numba)
        allowed, name = planner_fields(engine)
        if allowed is not None:
            _fields(planner, "planner", required=set(), optional=allowed, what=f"for engine {name!r}")


def _name(v: Any) -> str:
    """The free-text name: text (or a number) of at most NAME_LENGTH characters, no control characters."""
    if isinstance(v, bool) or not isinstance(v, (str, int, float)):
        raise InputError(f"must be text, got {type(v).__name__}", field="name")
    text = str(v)
    if len(text) > NAME_LENGTH:
        raise InputError(f"must be at most {NAME_LENGTH} characters, got {len(text)}", field="name")
    if any(ord(c) < 32 or ord(c) == 127 for c in text):
        raise InputError("must not contain control characters (line breaks, tabs, escapes)", field="name")
    return text


# -- pieces ---------------------------------------------------------------------
def _mapping(v: Any, field: str) -> dict:
    if not isinstance(v, dict):
        what = "the file" if not field else "this field"
        raise InputError(f"{what} must be a mapping (key: value), got {type(v).__name__}", field=field)
    return v


def _fields(d: dict, field: str, *, required: set[str], optional: set[str], what: str = "here") -> None:
    prefix = f"{field}." if field else ""
    for k in d:
        if not isinstance(k, str):
            raise InputError(f"a field name must be text, got {k!r}", field=field)
        if k not in required | optional:
            allowed = ", ".join(sorted(required | optional))
            raise InputError(f"unknown field (allowed {what}: {allowed})", field=f"{prefix}{k}")
    for k in sorted(required):
        if k not in d:
            raise InputError("missing required field", field=f"{prefix}{k}")


def _shown(v: Any) -> str:
    """A value for an error message, never 400 digits long."""
    text = repr(v) if not isinstance(v, int) or abs(v) < 10**15 else f"an integer of {len(str(abs(v)))} digits"
    return text if len(text) <= 60 else text[:57] + "..."


def _number(v: Any, field: str, *, positive: bool = False, nonnegative: bool = False,
            within: tuple[float, float] = COORDINATE) -> float:
    """A finite number in ``within`` (and > 0 if ``positive``, >= 0 if ``nonnegative``)."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise InputError(f"must be a number, got {_shown(v)}", field=field)
    if isinstance(v, float) and not math.isfinite(v):
        raise InputError(f"must be a finite number, got {v!r}", field=field)
    if positive and v <= 0:
        raise InputError(f"must be positive, got {_shown(v)}", field=field)
    if nonnegative and v < 0:
        raise InputError(f"must be >= 0, got {_shown(v)}", field=field)
    lo, hi = within
    if not lo <= v <= hi:
        low = "0" if lo == 0 and positive else f"{lo:g}"
        bracket = "(" if lo == 0 and positive else "["
        raise InputError(f"must be in {bracket}{low}, {hi:g}], got {_shown(v)}", field=field)
    return float(v)


def _integer(v: Any, field: str, *, within: tuple[int, int]) -> int:
    """A whole number in ``within`` (a float such as 4.0 is taken)."""
    if isinstance(v, bool) or not isinstance(v, int):
        if isinstance(v, float) and math.isfinite(v) and v == int(v):
            v = int(v)
        else:
            raise InputError(f"must be an integer, got {_shown(v)}", field=field)
    lo, hi = within
    if v < lo:
        raise InputError(f"must be at least {lo}, got {_shown(v)}", field=field)
    if v > hi:
        raise InputError(f"must be at most {hi:g} (the range is {lo} to {hi:g}), got {_shown(v)}", field=field)
    return int(v)


def _robot(v: Any) -> Robot:
    d = _mapping(v, "robot")
    _fields(d, "robot", required={"modules", "side"}, optional={"hinges", "joint_limits", "shapes", "limits", "wheels"})
    modules = _integer(d["modules"], "robot.modules", within=MODULES)
    side = _number(d["side"], "robot.side", positive=True, within=SIDE)
    hinges = d.get("hinges") or ()
    if not isinstance(hinges, (list, tuple)) or not all(isinstance(h, str) for h in hinges):
        raise InputError("must be a list of 'adjacent' / 'diagonal'", field="robot.hinges")
    limits = d.get("joint_limits") or []
    if not isinstance(limits, list) or any(not isinstance(r, list) or len(r) != 2 for r in limits):
        raise InputError("must be a list of [lo, hi] pairs, one per hinge", field="robot.joint_limits")
    for i, r in enumerate(limits):
        for j, val in enumerate(r):
            _number(val, f"robot.joint_limits[{i}][{j}]", within=ANGLE)
    shapes_raw = _mapping(d.get("shapes", {}) or {}, "robot.shapes")
    shapes = {}
    for name, q in shapes_raw.items():
        if not isinstance(q, list):
            raise InputError("must be a list of angles", field=f"robot.shapes.{name}")
        if len(q) != modules:
            raise InputError(f"must be a list of {modules} angles, got {len(q)}", field=f"robot.shapes.{name}")
        shapes[str(name)] = tuple(_number(a, f"robot.shapes.{name}", within=ANGLE) for a in q)
    return Robot(modules, side, tuple(hinges), tuple(tuple(r) for r in limits), shapes)


def _map(v: Any, base: Path, limit_gb: float, inputs: list[str]) -> tuple[Map, tuple[float, float] | None]:
    """The map and its ROS origin (cm; None without a ros_map); the files it reads are appended to ``inputs``."""
    d = _mapping(v, "map")
    _fields(d, "map", required=set(), optional={"size", "resolution", "inflation", "obstacles", "image", "ros_map",
                                                "unknown_obstacles", "moving_obstacles"})
    resolution = _number(d.get("resolution", 1.0), "map.resolution", positive=True, within=SIZE)
    inflation = _number(d.get("inflation", 2.0), "map.inflation", nonnegative=True, within=INFLATION)
    obstacles: list = []
    rasters: list[tuple[str, Raster, tuple[float, float]]] = []  # (field, raster, its lower-left corner)
    ros_origin = None
    if "ros_map" in d:
        ref = d["ros_map"]
        if not isinstance(ref, str):
            raise InputError("must be the path of a ROS map_server YAML file", field="map.ros_map")
        ros, ros_origin = ros_map_obstacles(base / ref, max_memory_gb=limit_gb)
        inputs += [str(base / ref), str((base / ref).parent / read_ros_meta(base / ref)["image"])]
        rasters.append(("map.ros_map", ros, (0.0, 0.0)))
    size = _size(d["size"]) if "size" in d else None
    obstacles.extend(_obstacles(d.get("obstacles", []) or []))
    if "image" in d:
        rasters.append(_image(d["image"], base, resolution, limit_gb, inputs))
    size = _size_of_rasters(size, rasters)
    if resolution > min(size):
        raise InputError(f"must be in (0, {min(size):g}] (at most the map's smaller side), got {resolution:g}",
                         field="map.resolution")
    for _field, raster, _corner in rasters:
        obstacles.extend(raster.obstacles)
    main = max(rasters, key=lambda r: r[1].occupied, default=None)
    world = Map(size[0], size[1], tuple(obstacles), resolution, inflation,
                raster=main[0] if main else "", raster_occupied=main[1].occupied if main else 0.0)
    return world, ros_origin


def _size(s: Any) -> tuple[float, float]:
    if not isinstance(s, list) or len(s) != 2:
        raise InputError("must be [width, height]", field="map.size")
    return (_number(s[0], "map.size[0]", positive=True, within=SIZE),
            _number(s[1], "map.size[1]", positive=True, within=SIZE))


def _size_of_rasters(size: tuple[float, float] | None, rasters: list[tuple[str, Raster, tuple[float, float]]],
                     ) -> tuple[float, float]:
    """``map.size``, else the rasters' extent (the first one's, from the map's corner); warn when the two disagree."""
    for name, raster, (ox, oy) in rasters:
        far = (ox + raster.extent[0], oy + raster.extent[1])
        if size is None:
            if min(far) <= 0:
                raise InputError("the image lies left of or below the map's corner: give map.size", field=name)
            size = far
        elif any(abs(a - b) > 1e-6 * max(1.0, abs(b)) for a, b in zip(size, far, strict=True)):
            warnings.warn(f"map.size {size[0]:g} x {size[1]:g} differs from {name}'s extent {far[0]:g} x {far[1]:g} "
                          "(from the map's corner): the map is map.size, the image is cut or padded with free space",
                          MapWarning, stacklevel=2)
    if size is None:
        raise InputError("missing required field (or give an image or a ros_map)", field="map.size")
    return size


def _obstacles(raw: Any, field: str = "map.obstacles") -> list:
    if not isinstance(raw, list):
        raise InputError("must be a list of polygons", field=field)
    out = []
    for i, poly in enumerate(raw):
        f = f"{field}[{i}]"
        if not isinstance(poly, list):
            raise InputError("must be a list of [x, y] vertices", field=f)
        for j, pt in enumerate(poly):
            if not isinstance(pt, list) or len(pt) != 2:
                raise InputError(f"vertex {j} must be [x, y]", field=f)
            _number(pt[0], f"{f}[{j}][0]")
            _number(pt[1], f"{f}[{j}][1]")
        out.append(Map.polygon(poly, field=f))
    return out


def _image(v: Any, base: Path, resolution: float, limit_gb: float, inputs: list[str],
           ) -> tuple[str, Raster, tuple[float, float]]:
    """``map.image``: its file, origin, pixel size (``resolution``), ``negate`` and ``threshold``."""
    img = _mapping(v, "map.image")
    _fields(img, "map.image", required={"file"}, optional={"origin", "resolution", "negate", "threshold"})
    if not isinstance(img["file"], str):
        raise InputError("must be a file path", field="map.image.file")
    origin = img.get("origin", [0, 0])
    if not isinstance(origin, list) or len(origin) != 2:
        raise InputError("must be [x, y]", field="map.image.origin")
    corner = (_number(origin[0], "map.image.origin[0]"), _number(origin[1], "map.image.origin[1]"))
    pixel = _number(img.get("resolution", resolution), "map.image.resolution", positive=True, within=SIZE)
    negate = img.get("negate", False)
    if not isinstance(negate, bool):
        raise InputError(f"must be true or false, got {_shown(negate)}", field="map.image.negate")
    threshold = _number(img.get("threshold", DEFAULT_THRESHOLD), "map.image.threshold", within=(0.0, 255.0))
    raster = image_obstacles(base / img["file"], pixel, corner, negate=negate, threshold=threshold,
                             max_memory_gb=limit_gb)
    inputs.append(str(base / img["file"]))
    return "map.image", raster, corner


#: ``pose_frame``'s values: drina's map frame (cm, the map's lower-left corner at 0), or the ROS map's frame (metres).
POSE_FRAMES = ("drina", "ros_map")


def _in_map_frame(frame: Any, ros_origin: tuple[float, float] | None, start: Pose, goals: tuple[Pose, ...],
                  ) -> tuple[Pose, tuple[Pose, ...]]:
    """The poses in drina's frame: with ``pose_frame: ros_map``, x and y are metres in the ROS map's frame."""
    if frame not in POSE_FRAMES:
        raise InputError(f"must be one of {', '.join(POSE_FRAMES)}, got {_shown(frame)}", field="pose_frame")
    if frame == "drina":
        return start, goals
    if ros_origin is None:
        raise InputError("ros_map poses need a map.ros_map (whose origin they are measured from)", field="pose_frame")
    ox, oy = ros_origin

    def convert(p: Pose) -> Pose:
        return Pose(round(100.0 * p.x - ox, 9), round(100.0 * p.y - oy, 9), p.q)

    return convert(start), tuple(convert(g) for g in goals)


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
            _number(a, f"{field}.q[{i}]", within=ANGLE)
        return Pose(x, y, robot.check_angles(q, field=f"{field}.q"))
    heading = _number(d["heading"], f"{field}.heading", within=ANGLE) if "heading" in d else None
    if not isinstance(d["shape"], str):
        raise InputError(f"must be a shape's name, got {_shown(d['shape'])}", field=f"{field}.shape")
    try:
        return Pose(x, y, robot.shape(str(d["shape"]), heading))
    except InputError as exc:
        exc.field = f"{field}.shape"
        raise exc from None
