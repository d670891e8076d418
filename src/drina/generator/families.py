"""The world families of ``drina generate``: each a recipe for a witness motion and the map built about it.

A recipe returns a :class:`World` or None (the random choices led nowhere:
the caller draws again).  Feasible families carve their free space around
the witness motion, so the witness is a path of the map by construction (and
is checked again before it is written).  The ``infeasible`` family builds
maps in which a single module cannot reach the goal, so no robot can.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from shapely.geometry import Polygon, box

from drina.generator.carve import carve, hole_free, shifted
from drina.generator.motion import DRIVES, Motion
from drina.kinematics import module_centres, module_corners
from drina.robot import Robot

INFLATION = 2.0
RESOLUTION = 1.0
ANGLE_STEP = 5.0


@dataclass
class World:
    """A generated scenario: robot, map, start, goals, and (when feasible) the witness path."""

    family: str
    robot: Robot
    width: float
    height: float
    obstacles: list[Polygon]
    start: tuple[float, float, tuple[float, ...]]
    goals: list[tuple[float, float, tuple[float, ...]]]
    description: str
    expect: str = "solved"
    #: the witness: states (x, y, q) and, per goal, the index of the state that reaches it
    witness: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
    goal_states: list[int] = field(default_factory=list)
    #: for ``drina simulate``: obstacles unknown until sensed, moving ones (scenario entries), the sensor
    unknown: list[Polygon] = field(default_factory=list)
    moving: list[dict] = field(default_factory=list)
    sensor: dict | None = None


def _shape_names(robot: Robot) -> list[str]:
    return sorted(robot.shapes)


def _chain_angle(m: Motion) -> float:
    """The direction (degrees) from module 1's centre to the last module's."""
    c = module_centres(m.robot, m.xs[-1], m.ys[-1], m.q)
    d = c[-1] - c[0]
    return math.degrees(math.atan2(d[1], d[0]))


def align(m: Motion, axis: str) -> bool:
    """Turn the robot (about module 1) until its chain lies along ``axis`` ('x' or 'y')."""
    a = _chain_angle(m) - (0.0 if axis == "x" else 90.0)
    d = (-a + 90.0) % 180.0 - 90.0
    steps = int(round(d / m.angle_step))
    return m.turn(1 if steps > 0 else -1, abs(steps)) if steps else True


def extent(m: Motion, axis: int) -> tuple[float, float]:
    """The robot's extent along ``axis`` (0: x, 1: y) in its last state."""
    c = module_corners(m.robot, m.xs[-1], m.ys[-1], m.q)[..., axis]
    return float(c.min()), float(c.max())


def random_macro(m: Motion, rng: np.random.Generator, shapes: list[tuple[float, ...]], span: tuple[int, int]) -> bool:
    """One random macro move: a drive, a turn, a reshape in place or a reshape while driving."""
    r = rng.random()
    if r < 0.4:
        dx, dy = DRIVES[rng.integers(4)]
        return m.drive(dx, dy, int(rng.integers(*span)))
    if r < 0.55:
        return m.turn(int(rng.choice((-1, 1))), int(rng.integers(3, 19)))
    target = shapes[rng.integers(len(shapes))]
    if np.allclose(target[1:], m.q[1:]):
        return False
    drive = (0, 0) if r < 0.8 else DRIVES[rng.integers(4)]
    return m.reshape_any(target, drive, rng)


def wander(m: Motion, rng: np.random.Generator, shapes: list[tuple[float, ...]], macros: int,
           span: tuple[int, int] = (8, 40), tries: int = 40) -> bool:
    """``macros`` random macro moves that worked (False if too many draws failed)."""
    done = 0
    for _ in range(tries):
        if done >= macros:
            return True
        done += random_macro(m, rng, shapes, span)
    return done >= macros


def _start(robot: Robot, rng: np.random.Generator) -> Motion:
    names = _shape_names(robot)
    q = list(robot.shapes[names[rng.integers(len(names))]])
    q[0] = float(rng.integers(-36, 36) * ANGLE_STEP)
    return Motion.at(robot, tuple(q), RESOLUTION, ANGLE_STEP)


def _finish(family: str, m: Motion, rng: np.random.Generator, goal_states: list[int], description: str,
            clearance: float, extra_free=None, walls=(), furniture=(), margin: float = 3.0) -> World:  # noqa: ANN001
    c = carve(m, INFLATION + clearance, margin + INFLATION, extra_free, list(walls), list(furniture))
    xs, ys, qs = shifted(m, c.shift)

    def pose(k: int) -> tuple[float, float, tuple[float, ...]]:
        return float(xs[k]), float(ys[k]), tuple(float(v) for v in qs[k])

    return World(family, m.robot, c.width, c.height, c.obstacles, pose(0), [pose(k) for k in goal_states],
                 f"{description}; clearance {clearance:.1f} beyond the inflation", "solved", (xs, ys, qs),
                 list(goal_states))


def _clearance(rng: np.random.Generator) -> float:
    return round(float(rng.uniform(1.0, 3.0)), 1)


def _shape_qs(robot: Robot) -> list[tuple[float, ...]]:
    return [robot.shapes[n] for n in _shape_names(robot)]


# -- families ---------------------------------------------------------------------
def tube(rng: np.random.Generator) -> World | None:
    """Free space carved around a random witness motion (drives, reshapes in place and driving, turns)."""
    robot = Robot(4, 10.0)
    m = _start(robot, rng)
    if not wander(m, rng, _shape_qs(robot), int(rng.integers(4, 9))):
        return None
    return _finish("tube", m, rng, [len(m) - 1], f"a tube about a random motion of {len(m) - 1} steps", _clearance(rng))


def nook(rng: np.random.Generator) -> World | None:
    """The goal shape must be formed inside a dead end: a tunnel (under a shelf) ending in a pocket."""
    robot = Robot(4, 10.0)
    m = _start(robot, rng)
    wander(m, rng, _shape_qs(robot), int(rng.integers(0, 2)), span=(5, 20))
    room = box(*np.add(extent_box(m), (-30, -30, 30, 30)))
    if not m.reshape_any(robot.shapes["I"], (0, 0), rng):
        return None
    axis = "x" if rng.random() < 0.5 else "y"
    if not align(m, axis):
        return None
    sign = int(rng.choice((-1, 1)))
    dx, dy = (sign, 0) if axis == "x" else (0, sign)
    tunnel = int(rng.integers(30, 80))
    if not m.drive(dx, dy, tunnel):
        return None
    goal = [n for n in _shape_names(robot) if n != "I"][rng.integers(len(robot.shapes) - 1)]
    drive = (dx, dy) if rng.random() < 0.5 else (0, 0)
    if not m.reshape_any(robot.shapes[goal], drive, rng):
        return None
    if rng.random() < 0.5 and not m.drive(dx, dy, int(rng.integers(2, 10))):
        return None
    return _finish("nook", m, rng, [len(m) - 1],
                   f"enter a {tunnel} cm tunnel as an I, form the {goal} in the pocket at its end", _clearance(rng),
                   extra_free=room)


def extent_box(m: Motion) -> tuple[float, float, float, float]:
    """The bounding box of the robot's last state."""
    x0, x1 = extent(m, 0)
    y0, y1 = extent(m, 1)
    return x0, y0, x1, y1


def _pass_wall(m: Motion, rng: np.random.Generator, robot: Robot, keep_out: float, thickness: float) -> Polygon | None:
    """Drive +x through a wall (returned, in the motion's coordinates, with a doorway 14-40 wide) ."""
    lo, hi = extent(m, 1)
    if hi - lo + 2 * keep_out > 40.0 or rng.random() < 0.5:
        if not m.reshape_any(robot.shapes["I"], (0, 0), rng) or not align(m, "x"):
            return None
        lo, hi = extent(m, 1)
    x0, x1 = extent(m, 0)
    run = int(math.ceil(x1 - x0 + thickness + 2 * keep_out + rng.integers(10, 30)))
    xs, ys, qs = m.arrays()
    reached = float(module_corners(robot, xs, ys, qs)[..., 0].max())  # beyond everything swept so far
    wall_x = max(x1, reached) + keep_out + rng.uniform(2.0, 8.0)
    run += int(math.ceil(max(0.0, reached - x1)))
    if not m.drive(1, 0, run):
        return None
    need = hi - lo + 2 * keep_out
    width = min(40.0, max(14.0, need + float(rng.uniform(0.0, 12.0))))
    mid = (lo + hi) / 2 + rng.uniform(-(width - need) / 2, (width - need) / 2)
    far = 10_000.0
    return box(wall_x, mid + width / 2, wall_x + thickness, mid + far).union(
        box(wall_x, mid - far, wall_x + thickness, mid - width / 2))


def _furniture(rng: np.random.Generator, bounds: tuple[float, float, float, float], count: int) -> list[Polygon]:
    x0, y0, x1, y1 = bounds
    out = []
    for _ in range(count):
        w, h = rng.uniform(8, 40, size=2)
        x, y = rng.uniform(x0, max(x0 + 1, x1 - w)), rng.uniform(y0, max(y0 + 1, y1 - h))
        out.append(box(x, y, x + w, y + h))
    return out


def rooms(rng: np.random.Generator) -> World | None:
    """Office-like rooms in a row, 14-40 cm doorways, furniture, and a different shape in each room."""
    robot = Robot(4, 10.0)
    clearance = _clearance(rng)
    keep_out = INFLATION + clearance
    m = _start(robot, rng)
    names = _shape_names(robot)
    walls, goal_states, stages = [], [], int(rng.integers(2, 4))
    previous = None
    for _ in range(stages):
        dx, dy = (0, int(rng.choice((-1, 1))))
        if not m.drive(dx, dy, int(rng.integers(5, 30))):
            return None
        wall = _pass_wall(m, rng, robot, keep_out, float(rng.uniform(5.0, 10.0)))
        if wall is None:
            return None
        walls.append(wall)
        choice = [n for n in names if n != previous]
        previous = choice[rng.integers(len(choice))]
        if not m.reshape_any(robot.shapes[previous], (0, 0), rng):
            return None
        goal_states.append(len(m) - 1)
    xs, ys, _ = m.arrays()
    bounds = (xs.min() - 40, ys.min() - 40, xs.max() + 40, ys.max() + 40)
    free = box(*bounds)
    return _finish("rooms", m, rng, goal_states, f"{stages + 1} rooms, a shape to form in each of the last {stages}",
                   clearance, extra_free=free, walls=[w.intersection(free) for w in walls],
                   furniture=_furniture(rng, bounds, int(rng.integers(3, 10))))


def slalom(rng: np.random.Generator) -> World | None:
    """Staggered gaps in walls across a corridor, and posts: the robot weaves through them."""
    robot = Robot(4, 10.0)
    clearance = _clearance(rng)
    keep_out = INFLATION + clearance
    m = _start(robot, rng)
    walls = []
    for k in range(int(rng.integers(2, 5))):
        if not m.drive(0, 1 if k % 2 else -1, int(rng.integers(15, 35))):
            return None
        wall = _pass_wall(m, rng, robot, keep_out, float(rng.uniform(3.0, 8.0)))
        if wall is None:
            return None
        walls.append(wall)
    xs, ys, _ = m.arrays()
    bounds = (xs.min() - 30, ys.min() - 30, xs.max() + 30, ys.max() + 30)
    free = box(*bounds)
    posts = [box(x, y, x + s, y + s) for x, y, s in zip(rng.uniform(bounds[0], bounds[2], 25),
                                                          rng.uniform(bounds[1], bounds[3], 25),
                                                          rng.uniform(3.0, 8.0, 25), strict=True)]
    return _finish("slalom", m, rng, [len(m) - 1], f"a slalom through {len(walls)} staggered gaps between posts",
                   clearance, extra_free=free, walls=[w.intersection(free) for w in walls], furniture=posts)


def waypoints(rng: np.random.Generator) -> World | None:
    """A mission of 2-5 waypoints, each with its own shape, in a tube about the witness."""
    robot = Robot(4, 10.0)
    m = _start(robot, rng)
    names = _shape_names(robot)
    goal_states = []
    for _ in range(int(rng.integers(2, 6))):
        if not wander(m, rng, _shape_qs(robot), int(rng.integers(1, 4))):
            return None
        others = [n for n in names if not np.allclose(robot.shapes[n][1:], m.q[1:])]
        if not m.reshape_any(robot.shapes[others[rng.integers(len(others))]], (0, 0), rng):
            return None
        goal_states.append(len(m) - 1)
    return _finish("waypoints", m, rng, goal_states, f"{len(goal_states)} waypoints, each with its own shape",
                   _clearance(rng))


def _chain_shapes(robot: Robot, rng: np.random.Generator, count: int = 4) -> list[tuple[float, ...]]:
    """Named shapes, or for longer chains random folds of right angles that do not self-collide."""
    if robot.shapes:
        return _shape_qs(robot)
    free = Motion.at(robot, (0.0,) * robot.modules).checker
    out = [tuple([0.0] * robot.modules)]
    for _ in range(200):
        q = (0.0, *rng.choice((0.0, -90.0, -180.0), robot.modules - 1, p=(0.5, 0.3, 0.2)))
        if bool(free.states_valid(0.0, 0.0, np.asarray(q))[()]) and q not in out:
            out.append(tuple(float(v) for v in q))
        if len(out) >= count:
            break
    return out


def chain(rng: np.random.Generator) -> World | None:
    """Robots of 2, 3, 5, 6 or 8 modules in a tube about a motion sized for them."""
    n = int(rng.choice((2, 3, 5, 6, 8)))
    robot = Robot(n, 10.0)
    shapes = _chain_shapes(robot, rng)
    q = list(shapes[rng.integers(len(shapes))])
    q[0] = float(rng.integers(-36, 36) * ANGLE_STEP)
    m = Motion.at(robot, tuple(q), RESOLUTION, ANGLE_STEP)
    if not wander(m, rng, shapes, int(rng.integers(3, 7))):
        return None
    return _finish("chain", m, rng, [len(m) - 1], f"a {n}-module chain in a tube about a random motion",
                   _clearance(rng))


def infeasible(rng: np.random.Generator) -> World | None:
    """No path by construction: a slit narrower than a module, a sealed room, or a pocket behind a slit."""
    robot = Robot(4, 10.0)
    names = _shape_names(robot)
    kind = ("slit", "sealed", "pocket")[rng.integers(3)]
    w, h = float(rng.integers(160, 260)), float(rng.integers(90, 150))
    slit = round(float(rng.uniform(3.0, 12.0)), 1)
    start = (30.0, float(round(h / 2)), robot.shapes[names[rng.integers(len(names))]])
    goal_q = robot.shapes[names[rng.integers(len(names))]]
    if kind == "slit":
        x = round(w / 2)
        y = float(rng.uniform(20, h - 20))
        obstacles = [box(x, 0, x + 10, y - slit / 2), box(x, y + slit / 2, x + 10, h)]
        goal = (w - 30.0, start[1], goal_q)
        what = f"behind a wall whose only opening is a {slit:g} cm slit"
    else:
        x0, y0 = w - 80.0, round(h / 2) - 40.0
        room = box(x0, y0, x0 + 70, y0 + 80)
        inner = box(x0 + 6, y0 + 6, x0 + 64, y0 + 74)
        obstacles = [room.difference(inner)]
        if kind == "pocket":
            y = float(rng.uniform(y0 + 20, y0 + 60))
            obstacles = [obstacles[0].difference(box(x0 - 1, y - slit / 2, x0 + 7, y + slit / 2))]
        goal = (x0 + 35.0, y0 + 40.0, goal_q)
        what = "in a sealed room" if kind == "sealed" else f"in a pocket whose mouth is a {slit:g} cm slit"
    pieces = [p for o in obstacles for p in hole_free(o)]
    return World("infeasible", robot, w, h, pieces, start, [goal], f"no path: the goal lies {what}",
                 expect="no_path")


FAMILIES: dict[str, Callable[[np.random.Generator], World | None]] = {
    "tube": tube,
    "nook": nook,
    "rooms": rooms,
    "slalom": slalom,
    "waypoints": waypoints,
    "chain": chain,
    "infeasible": infeasible,
}


def _add_simulation_families() -> None:
    """The families of ``drina simulate`` (:mod:`drina.generator.surprises`, which builds on ``rooms``)."""
    from drina.generator.surprises import hidden, moving

    FAMILIES["hidden"] = hidden
    FAMILIES["moving"] = moving


_add_simulation_families()
