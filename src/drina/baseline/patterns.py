"""The baseline's manoeuvres: rigid moves, rigid turns and predefined in-place shape transitions.

Every manoeuvre is a short sequence of lattice steps, written relative to the
robot's reference point (module 1's centre) and independent of where on the
map it is made.  This module builds each manoeuvre once: its steps, its cost,
whether it is free of self-collisions (which does not depend on the position),
and its *footprint*: the convex pieces that the robot sweeps while making it
(see :mod:`drina.baseline.footprint`).

A shape transition follows a *predefined pattern* (the paper's section III-A
and Fig. 3): the hinges whose angles differ between the two shapes turn one
after another, each in steps of the lattice's angle step, while every other
hinge keeps its angle.  Turning hinge ``j`` rotates modules ``j..n`` about the
hinge point ``P_j``; modules ``1..j-1`` (module 1 is the reference) stay put,
so only the modules the change needs move.  The order of the hinges is fixed
per pair of shapes: the first, in the list "last hinge first (q_n, .., q_2)",
"first hinge first (q_2, .., q_n)", then every other permutation in
lexicographic order, that keeps the robot free of self-collisions throughout.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from drina.costs import module_travel, paper_g
from drina.kinematics import hinge_points, module_corners
from drina.robot import Robot
from drina.world.collision import CollisionChecker
from drina.world.map import Map

#: Points per footprint piece: a rotation step's hull has 12 (both ends and the tangent apexes).
PIECE_POINTS = 12

MOVE, TURN, TRANSITION = "move", "turn", "transition"


@dataclass(frozen=True)
class Manoeuvre:
    """One edge of the baseline's search, relative to the reference point at the origin.

    ``steps`` holds the lattice key deltas of each step, shape ``(k, 2 + n)``
    (grid cells, then angle steps per hinge).  ``qs`` holds the angles of the
    ``k + 1`` states from start to end and ``xy`` their positions (in map
    units, start at the origin).  ``pieces`` (shape ``(m, 12, 2)``) are point
    sets whose convex hulls together cover everything the robot sweeps under
    the step execution model of :mod:`drina.world.collision`, start and end
    included.  ``self_ok`` says whether no two modules ever overlap.
    """

    kind: str
    label: str
    steps: NDArray[np.int64]
    qs: NDArray[np.float64]
    xy: NDArray[np.float64]
    pieces: NDArray[np.float64]
    self_ok: bool
    module_travel: float
    paper_g: float

    def cost(self, objective: str) -> float:
        """The manoeuvre's cost under ``objective`` ('paper' = equation (6), 'travel' = module travel)."""
        return self.paper_g if objective == "paper" else self.module_travel


def pad(points: NDArray[np.float64]) -> NDArray[np.float64]:
    """Repeat the last point so that every piece has :data:`PIECE_POINTS` points (hulls do not change)."""
    k = points.shape[-2]
    if k == PIECE_POINTS:
        return points
    extra = np.repeat(points[..., -1:, :], PIECE_POINTS - k, axis=-2)
    return np.concatenate((points, extra), axis=-2)


def step_pieces(robot: Robot, xa: float, ya: float, qa: NDArray, xb: float, yb: float, qb: NDArray) -> NDArray[np.float64]:
    """Pieces covering one step a -> b under the documented execution model.

    The model (:mod:`drina.world.collision`): translate with the start angles,
    then turn the changed hinges one after another in chain order, each a
    rotation of the modules it carries about its hinge (q1 about module 1's
    centre).  A translated square sweeps the hull of its two ends; a rotating
    square's corners stay in the hull of both ends and the meeting points of
    the arc tangents.  These are the same hulls that ``steps_valid`` tests.
    Only moving modules give pieces; the start squares are added by the caller.
    """
    qa = np.asarray(qa, dtype=float)
    qb = np.asarray(qb, dtype=float)
    n = robot.modules
    out = []
    if xa != xb or ya != yb:
        c0 = module_corners(robot, xa, ya, qa)
        c1 = module_corners(robot, xb, yb, qa)
        out.append(pad(np.concatenate((c0, c1), axis=-2)))
    dq = qb - qa
    dq[0] = (dq[0] + 180.0) % 360.0 - 180.0
    q = qa.copy()
    for j in range(n):
        if dq[j] == 0.0:
            continue
        q1 = q.copy()
        q1[j] += dq[j]
        c0 = module_corners(robot, xb, yb, q)
        c1 = module_corners(robot, xb, yb, q1)
        centre = np.array([xb, yb]) if j == 0 else hinge_points(robot, xb, yb, q)[j]
        scale = 1.0 / math.cos(math.radians(abs(dq[j])) / 2.0) ** 2
        apex = centre + ((c0 + c1) / 2.0 - centre) * scale
        pts = np.concatenate((c0, c1, apex), axis=-2)[j:]
        out.append(pts)
        q = q1
    return np.concatenate(out, axis=0) if out else np.zeros((0, PIECE_POINTS, 2))


class SelfCollision:
    """Self-collision tests of manoeuvres: a checker on an empty map large enough for the robot."""

    def __init__(self, robot: Robot) -> None:
        reach = robot.side * (robot.modules + 2) * 2.0
        self.robot = robot
        self.centre = reach
        self.checker = CollisionChecker(robot, Map(2 * reach, 2 * reach, (), resolution=1.0, inflation=0.0))

    def ok(self, xy: NDArray[np.float64], qs: NDArray[np.float64]) -> bool:
        """Whether every state and every step of the sequence keeps the modules apart."""
        x = xy[:, 0] + self.centre
        y = xy[:, 1] + self.centre
        if not bool(np.all(self.checker.states_valid(x, y, qs))):
            return False
        if len(qs) < 2:
            return True
        return bool(np.all(self.checker.steps_valid(x[:-1], y[:-1], qs[:-1], x[1:], y[1:], qs[1:])))


def sequence_pieces(robot: Robot, xy: NDArray[np.float64], qs: NDArray[np.float64]) -> NDArray[np.float64]:
    """Pieces covering a whole sequence of states: the start squares and every step's sweep.

    Steps that change one thing (a translation or one hinge) are done for all
    steps at once; any other step goes through :func:`step_pieces`.
    """
    n = robot.modules
    corners = module_corners(robot, xy[:, 0], xy[:, 1], qs)  # (T, n, 4, 2)
    out = [pad(corners[0])]
    if len(qs) < 2:
        return out[0]
    dq = np.diff(qs, axis=0)
    dq[:, 0] = (dq[:, 0] + 180.0) % 360.0 - 180.0
    dxy = np.diff(xy, axis=0)
    changes = (dq != 0.0).sum(axis=1) + np.any(dxy != 0.0, axis=1)
    moved = np.flatnonzero((changes == 1) & np.any(dxy != 0.0, axis=1))
    if moved.size:
        c0 = corners[moved]
        out.append(pad(np.concatenate((c0, c0 + dxy[moved][:, None, None, :]), axis=-2)).reshape(-1, 8 + 4, 2))
    hinges = hinge_points(robot, xy[:, 0], xy[:, 1], qs)  # (T, n, 2)
    for j in range(n):
        a = np.flatnonzero((changes == 1) & (dq[:, j] != 0.0))
        if not a.size:
            continue
        c0, c1 = corners[a][:, j:], corners[a + 1][:, j:]
        centre = xy[a] if j == 0 else hinges[a, j]
        scale = 1.0 / np.cos(np.radians(np.abs(dq[a, j])) / 2.0) ** 2
        cc = centre[:, None, None, :]
        apex = cc + ((c0 + c1) / 2.0 - cc) * scale[:, None, None, None]
        out.append(np.concatenate((c0, c1, apex), axis=-2).reshape(-1, PIECE_POINTS, 2))
    for a in np.flatnonzero(changes > 1):
        out.append(step_pieces(robot, xy[a, 0], xy[a, 1], qs[a], xy[a + 1, 0], xy[a + 1, 1], qs[a + 1]))
    return np.concatenate(out, axis=0)


def build(
    robot: Robot, kind: str, label: str, q_start: Sequence[float], steps: NDArray[np.int64],
    resolution: float, angle_step: float, selfcheck: SelfCollision,
) -> Manoeuvre:
    """Expand key deltas from a start angle vector into a :class:`Manoeuvre`."""
    steps = np.asarray(steps, dtype=np.int64).reshape(-1, 2 + robot.modules)
    q0 = np.asarray(q_start, dtype=float)
    cum = np.vstack((np.zeros((1, steps.shape[1]), dtype=np.int64), np.cumsum(steps, axis=0)))
    xy = cum[:, :2] * float(resolution)
    qs = q0 + cum[:, 2:] * angle_step
    return Manoeuvre(
        kind=kind,
        label=label,
        steps=steps,
        qs=qs,
        xy=xy,
        pieces=sequence_pieces(robot, xy, qs),
        self_ok=selfcheck.ok(xy, qs),
        module_travel=module_travel(robot, xy[:, 0], xy[:, 1], qs),
        paper_g=paper_g(robot, xy[:, 0], xy[:, 1], qs),
    )


def rotated(m: Manoeuvre, angle: float) -> Manoeuvre:
    """The same manoeuvre made at a heading ``angle`` degrees further on (one without translation).

    Changing q1 turns the whole robot about module 1's centre, so every state,
    every swept piece and every cost turns with it: only the geometry rotates.
    """
    if np.any(m.steps[:, :2]):
        raise ValueError("only manoeuvres without linear moves can be rotated")
    c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))
    rot = np.array([[c, s], [-s, c]])  # row vectors times rot = rotation by +angle
    qs = m.qs.copy()
    qs[:, 0] = (qs[:, 0] + angle + 180.0) % 360.0 - 180.0
    return Manoeuvre(m.kind, m.label, m.steps, qs, m.xy, m.pieces @ rot, m.self_ok, m.module_travel, m.paper_g)


def move(robot: Robot, q: Sequence[float], d: tuple[int, int], resolution: float, angle_step: float,
         selfcheck: SelfCollision) -> Manoeuvre:
    """A rigid linear move by one grid cell ``d``."""
    step = np.zeros((1, 2 + robot.modules), dtype=np.int64)
    step[0, :2] = d
    return build(robot, MOVE, f"move {d}", q, step, resolution, angle_step, selfcheck)


def turn(robot: Robot, q: Sequence[float], sign: int, heading_step: float, resolution: float, angle_step: float,
         selfcheck: SelfCollision) -> Manoeuvre:
    """A rigid turn of the whole robot about module 1's centre by ``sign * heading_step``, in q1 steps."""
    k = int(round(heading_step / angle_step))
    steps = np.zeros((k, 2 + robot.modules), dtype=np.int64)
    steps[:, 2] = sign
    return build(robot, TURN, f"turn {sign * heading_step:+g}", q, steps, resolution, angle_step, selfcheck)


def hinge_orders(changed: Sequence[int]) -> list[tuple[int, ...]]:
    """The fixed preference list of hinge orders: last first, first first, then the other permutations."""
    changed = tuple(changed)
    first = [tuple(reversed(changed)), changed]
    rest = [p for p in itertools.permutations(changed) if p not in first]
    out: list[tuple[int, ...]] = []
    for p in first + rest:
        if p not in out:
            out.append(p)
    return out


def transition(
    robot: Robot, q_from: Sequence[float], q_to: Sequence[float], label: str,
    resolution: float, angle_step: float, selfcheck: SelfCollision,
) -> Manoeuvre | None:
    """The predefined in-place transition between two angle vectors of the same heading, or None.

    None when no hinge order of :func:`hinge_orders` keeps the robot free of
    self-collisions (or the vectors do not differ by whole angle steps).
    """
    qa = np.asarray(q_from, dtype=float)
    qb = np.asarray(q_to, dtype=float)
    k = (qb - qa) / angle_step
    if np.any(np.abs(k - np.round(k)) > 1e-6) or abs(k[0]) > 1e-6:
        return None
    k = np.round(k).astype(np.int64)
    changed = [j for j in range(1, robot.modules) if k[j] != 0]
    if not changed:
        return None
    for order in hinge_orders(changed):
        rows = []
        for j in order:
            row = np.zeros(2 + robot.modules, dtype=np.int64)
            row[2 + j] = 1 if k[j] > 0 else -1
            rows.extend([row] * abs(int(k[j])))
        m = build(robot, TRANSITION, f"{label} (hinges {', '.join(f'q{j + 1}' for j in order)})",
                  qa, np.array(rows), resolution, angle_step, selfcheck)
        if m.self_ok:
            return m
    return None
