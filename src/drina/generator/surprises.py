"""World families for ``drina simulate``: ``hidden`` (obstacles unknown until sensed) and ``moving``.

Both start from a ``rooms`` world (rooms in a row, doorways, furniture, a
witness path through them) and add what the planner does not know:

- ``hidden``: 4-12 boxes of 6-24 cm as ``map.unknown_obstacles``, most of
  them on the shortest grid way of a module's centre from the start through
  the goals (roughly where a plan on the known map goes), each kept off the
  witness's region so that the witness stays a path of the true map.
- ``moving``: 1-3 boxes that shuttle across the witness's route, back and
  forth 2-4 times at 3-12 cm/s along a ``path``, then park off the route.
  Their whole motion stays clear of the known obstacles, the start and the
  goals, so that waiting for them to pass always leads to the goal.

The witness is checked against the true map (unknown obstacles included)
before a world is written (:func:`drina.generator.write.witness_problems`).
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import Polygon, box

from drina.generator.families import World, rooms
from drina.kinematics import module_corners

#: Sensor ranges (cm) written into the worlds.
HIDDEN_RANGE = 40.0
MOVING_RANGE = 60.0
#: The obstacles keep this far (cm) from the witness's module squares (beyond the inflation of 2).
KEEP_OFF = 6.0


def _witness_region(world: World) -> shapely.Geometry:
    xs, ys, qs = world.witness  # type: ignore[misc]
    squares = shapely.polygons(module_corners(world.robot, xs, ys, qs).reshape(-1, 4, 2))
    return shapely.union_all(squares)


def _pose_region(world: World) -> shapely.Geometry:
    """The start's module squares grown by 10 cm and the goals' grown by 2 cm: what a moving obstacle keeps off."""
    def squares(x: float, y: float, q: tuple[float, ...], by: float) -> shapely.Geometry:
        return shapely.union_all(shapely.polygons(module_corners(world.robot, x, y, np.asarray(q)))).buffer(by)

    return shapely.union_all([squares(*world.start, 10.0), *[squares(*g, 2.0) for g in world.goals]])


def _short_way(world: World, step: float = 2.0) -> shapely.LineString:
    """Roughly where a planner on the known map goes: the shortest 8-connected grid way of a point that keeps
    half a module and the inflation from the walls and obstacles, from the start through the goals (the
    straight line for a leg it cannot find)."""
    nx, ny = int(world.width // step) + 1, int(world.height // step) + 1
    gx, gy = np.meshgrid(np.arange(nx) * step, np.arange(ny) * step, indexing="ij")
    pts = shapely.points(gx.ravel(), gy.ravel())
    room = world.robot.side / 2 + 2.0
    wall = np.minimum.reduce([gx, world.width - gx, gy, world.height - gy]).ravel()
    known = shapely.union_all(world.obstacles) if world.obstacles else None
    d = wall if known is None else np.minimum(wall, shapely.distance(pts, known))
    free = (d >= room).reshape(nx, ny)
    way = [world.start[:2]]
    for goal in world.goals:
        a = (int(round(way[-1][0] / step)), int(round(way[-1][1] / step)))
        b = (int(round(goal[0] / step)), int(round(goal[1] / step)))
        leg = _bfs(free, a, b)
        way += [(i * step, j * step) for i, j in leg[1:]] if leg else [goal[:2]]
    return shapely.LineString(way) if len(way) > 1 else shapely.LineString([way[0], way[0]])


def _bfs(free: np.ndarray, a: tuple[int, int], b: tuple[int, int]) -> list[tuple[int, int]]:
    """The cells of a shortest 8-connected way from ``a`` to ``b`` through ``free`` cells ([] if none)."""
    from collections import deque

    nx, ny = free.shape
    if not (0 <= a[0] < nx and 0 <= a[1] < ny and 0 <= b[0] < nx and 0 <= b[1] < ny):
        return []
    came = {a: a}
    todo = deque([a])
    while todo:
        c = todo.popleft()
        if c == b:
            out = [c]
            while out[-1] != a:
                out.append(came[out[-1]])
            return out[::-1]
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                n = (c[0] + dx, c[1] + dy)
                if n not in came and 0 <= n[0] < nx and 0 <= n[1] < ny and (free[n] or n == b):
                    came[n] = c
                    todo.append(n)
    return []


def _rooms_base(rng: np.random.Generator) -> tuple[World, shapely.Geometry, shapely.Geometry] | None:
    """A ``rooms`` world, the region its witness needs kept clear (widened by KEEP_OFF) and its known obstacles."""
    world = rooms(rng)
    if world is None:
        return None
    keep = _witness_region(world).buffer(KEEP_OFF)
    known = shapely.union_all(world.obstacles) if world.obstacles else shapely.GeometryCollection()
    return world, keep, known


def hidden(rng: np.random.Generator) -> World | None:
    """A ``rooms`` world with boxes unknown to the planner, most on the short way from the start to the goals."""
    base = _rooms_base(rng)
    if base is None:
        return None
    world, keep, known = base
    line = _short_way(world)
    boxes: list[Polygon] = []
    count = int(rng.integers(4, 13))
    for _ in range(count * 30):
        if len(boxes) == count:
            break
        w, h = rng.uniform(6.0, 24.0, 2)
        if rng.random() < 0.85:  # on the short way, where a plan on the known map would go
            p = line.interpolate(float(rng.random()), normalized=True)
            cx, cy = p.x + rng.normal(0, 4), p.y + rng.normal(0, 4)
        else:
            cx, cy = rng.uniform(0, world.width), rng.uniform(0, world.height)
        b = box(round(cx - w / 2, 1), round(cy - h / 2, 1), round(cx + w / 2, 1), round(cy + h / 2, 1))
        if b.bounds[0] < 3 or b.bounds[1] < 3 or b.bounds[2] > world.width - 3 or b.bounds[3] > world.height - 3:
            continue
        if b.intersects(keep) or b.distance(known) < 1.0 or any(b.distance(o) < 1.0 for o in boxes):
            continue
        boxes.append(b)
    if len(boxes) < 3:
        return None
    world.family = "hidden"
    world.unknown = boxes
    world.sensor = {"range": HIDDEN_RANGE}
    world.description += f"; {len(boxes)} boxes unknown until sensed (range {HIDDEN_RANGE:g} cm)"
    return world


def _shuttle(world: World, rng: np.random.Generator, known: shapely.Geometry, keep: shapely.Geometry,
             poses: shapely.Geometry, t0: float) -> dict | None:
    """A box that crosses the witness's route back and forth, then parks off it: a ``moving_obstacles`` entry."""
    xs, ys, _ = world.witness  # type: ignore[misc]
    k = int(rng.integers(len(xs) // 5, max(len(xs) * 4 // 5, len(xs) // 5 + 1)))
    side = float(rng.uniform(6.0, 12.0))
    angle = float(rng.uniform(0, math.pi))
    ux, uy = math.cos(angle), math.sin(angle)
    sq = box(-side / 2, -side / 2, side / 2, side / 2)
    for reach in (50.0, 40.0, 30.0, 22.0):  # the longest lane that the walls, the start and the goals leave
        a = (float(xs[k] - ux * reach), float(ys[k] - uy * reach))
        b = (float(xs[k] + ux * reach), float(ys[k] + uy * reach))
        at_a, at_b = (shapely.affinity.translate(sq, *a), shapely.affinity.translate(sq, *b))
        lane = shapely.convex_hull(shapely.union_all([at_a, at_b]))
        lo, hi = lane.bounds[:2], lane.bounds[2:]
        if min(lo) < 3 or hi[0] > world.width - 3 or hi[1] > world.height - 3:
            continue
        if lane.distance(known) >= 3.0 and lane.distance(poses) >= 2.0 and at_a.distance(keep) >= 1.0:
            break  # clear of the walls, the start and the goals, and parked off the route
    else:
        return None
    speed = float(rng.uniform(3.0, 12.0))
    leg = 2 * reach / speed
    path, t = [[round(a[0], 2), round(a[1], 2), round(t0, 2)]], t0
    for i in range(int(rng.integers(2, 5)) * 2):
        t += leg
        end = b if i % 2 == 0 else a
        path.append([round(end[0], 2), round(end[1], 2), round(t, 2)])
    corners = [[round(x - side / 2 + dx, 2), round(y + dy, 2)] for (x, y) in [a]
               for dx, dy in ((0, -side / 2), (side, -side / 2), (side, side / 2), (0, side / 2))]
    return {"polygon": corners, "path": path}


def moving(rng: np.random.Generator) -> World | None:
    """A ``rooms`` world with boxes that shuttle across the route (known once sensed), then park off it."""
    base = _rooms_base(rng)
    if base is None:
        return None
    world, keep, known = base
    poses = _pose_region(world)
    count = int(rng.integers(1, 4))
    movers: list[dict] = []
    for _ in range(count * 40):
        if len(movers) == count:
            break
        m = _shuttle(world, rng, known, keep, poses, float(rng.uniform(0.0, 20.0)))
        if m is not None:
            movers.append(m)
    if not movers:
        return None
    world.family = "moving"
    world.moving = movers
    world.sensor = {"range": MOVING_RANGE}
    world.description += f"; {len(movers)} boxes shuttling across the route (range {MOVING_RANGE:g} cm)"
    return world
