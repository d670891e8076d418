"""Reading a scenario's ``map.unknown_obstacles``, ``map.moving_obstacles`` and ``sensor`` (docs/formats.md).

Every problem is an :class:`~drina.errors.InputError` naming the field (the
scenario reader adds the file): a moving obstacle with neither a velocity
nor a path, a negative sensor range, an unknown or moving obstacle that
overlaps the robot's start.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import shapely

from drina.errors import InputError
from drina.kinematics import module_corners
from drina.problem import Pose
from drina.robot import Robot
from drina.scenario import _fields, _mapping, _number, _obstacles, _shown
from drina.simulate.obstacles import DEFAULT_HORIZON, DEFAULT_RANGE, MovingObstacle, Sensor, Surroundings
from drina.world.map import Map

#: The map fields this module reads.
MAP_FIELDS = ("unknown_obstacles", "moving_obstacles")
#: Sane ranges: sensor range (cm), prediction horizon (s), speeds (cm/s), path times (s).
RANGE = (0.0, 1e7)
HORIZON = (0.0, 1e4)
SPEED = (-1e5, 1e5)
TIME = (-1e7, 1e7)
#: At most this many points in one moving obstacle's path.
MAX_PATH = 100_000


def parse_surroundings(map_raw: dict, sensor_raw: Any, robot: Robot, world: Map, start: Pose) -> Surroundings | None:
    """The scenario's hidden and moving obstacles and sensor (None when it has none of the three fields)."""
    if sensor_raw is None and not any(k in map_raw for k in MAP_FIELDS):
        return None
    unknown = tuple(_obstacles(map_raw.get("unknown_obstacles", []) or [], field="map.unknown_obstacles"))
    raw_moving = map_raw.get("moving_obstacles", []) or []
    if not isinstance(raw_moving, list):
        raise InputError("must be a list of moving obstacles ({polygon: [...], velocity: [vx, vy]} or path)",
                         field="map.moving_obstacles")
    moving = tuple(_moving(v, f"map.moving_obstacles[{i}]") for i, v in enumerate(raw_moving))
    sensor = _sensor(sensor_raw)
    corners = module_corners(robot, start.x, start.y, np.asarray(start.q, dtype=float))
    squares = shapely.polygons(corners)
    for name, polys in (("map.unknown_obstacles", unknown), ("map.moving_obstacles", [m.at(0.0) for m in moving])):
        for i, poly in enumerate(polys):
            d = float(np.min(shapely.distance(squares, poly)))
            if d < world.inflation - 1e-9 or float(np.max(shapely.area(shapely.intersection(squares, poly)))) > 1e-9:
                where = "at t = 0 " if name == "map.moving_obstacles" else ""
                raise InputError(f"overlaps the start {where}(the robot's module squares are {d:.3g} from it, "
                                 f"less than the inflation {world.inflation:g})", field=f"{name}[{i}]")
    return Surroundings(unknown, moving, sensor)


def _moving(v: Any, f: str) -> MovingObstacle:
    d = _mapping(v, f)
    _fields(d, f, required={"polygon"}, optional={"velocity", "path"})
    shape = _obstacles([d["polygon"]], field=f"{f}.polygon")[0] if isinstance(d["polygon"], list) else None
    if shape is None:
        raise InputError("must be a list of [x, y] vertices", field=f"{f}.polygon")
    if ("velocity" in d) == ("path" in d):
        what = "both" if "velocity" in d else "neither"
        raise InputError(f"needs either a velocity [vx, vy] or a path of [x, y, t] points, got {what}", field=f)
    if "velocity" in d:
        vel = d["velocity"]
        if not isinstance(vel, list) or len(vel) != 2:
            raise InputError(f"must be [vx, vy] (map units per second), got {_shown(vel)}", field=f"{f}.velocity")
        return MovingObstacle(shape, velocity=(_number(vel[0], f"{f}.velocity[0]", within=SPEED),
                                               _number(vel[1], f"{f}.velocity[1]", within=SPEED)))
    path = d["path"]
    if not isinstance(path, list) or not path or len(path) > MAX_PATH:
        raise InputError(f"must be a list of 1 to {MAX_PATH} [x, y, t] points", field=f"{f}.path")
    points = []
    for j, p in enumerate(path):
        if not isinstance(p, list) or len(p) != 3:
            raise InputError(f"must be [x, y, t], got {_shown(p)}", field=f"{f}.path[{j}]")
        x, y = _number(p[0], f"{f}.path[{j}][0]"), _number(p[1], f"{f}.path[{j}][1]")
        t = _number(p[2], f"{f}.path[{j}][2]", within=TIME)
        if points and t <= points[-1][2]:
            raise InputError(f"times must increase, got {t:g} after {points[-1][2]:g}", field=f"{f}.path[{j}][2]")
        points.append((x, y, t))
    return MovingObstacle(shape, path=tuple(points))


def _sensor(v: Any) -> Sensor:
    if v is None:
        return Sensor()
    d = _mapping(v, "sensor")
    _fields(d, "sensor", required=set(), optional={"range", "horizon"})
    reach = _number(d.get("range", DEFAULT_RANGE), "sensor.range", nonnegative=True, within=RANGE)
    horizon = _number(d.get("horizon", DEFAULT_HORIZON), "sensor.horizon", nonnegative=True, within=HORIZON)
    return Sensor(reach, horizon)
