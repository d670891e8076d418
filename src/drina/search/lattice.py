"""The state lattice: integer keys for ``(x, y, q1..qn)`` and the successor moves.

A key is ``(ix, iy, k1, .., kn)``: ``x = x0 + ix * resolution``, ``y = y0 + iy *
resolution`` and ``q_i = q0_i + k_i * angle_step``, anchored at the mission's
start pose ``(x0, y0, q0)``.  ``k1`` wraps modulo ``360 / angle_step`` (the
heading is free); the other ``k_i`` are bounded by the joint ranges.
"""

from __future__ import annotations

import functools
import itertools
import math

import numpy as np
from numpy.typing import NDArray

from drina.errors import InputError
from drina.problem import Pose
from drina.robot import JOINT_SLACK, Robot, wrap180
from drina.world.map import Map

#: The paper's linear moves: stay, and one cell down, left, up, right.
LINEAR_MOVES = ((0, 0), (0, -1), (-1, 0), (0, 1), (1, 0))


def paper_moves(modules: int) -> NDArray[np.int64]:
    """The paper's successor set: 5 linear moves x 3^n hinge moves, minus the null move.

    Rows are ``(dix, diy, dk1, .., dkn)``; ``5 * 3**n - 1`` of them.
    """
    rows = [
        (*lin, *ang)
        for lin in LINEAR_MOVES
        for ang in itertools.product((0, 1, -1), repeat=modules)
        if any(lin) or any(ang)
    ]
    return np.array(rows, dtype=np.int64)


def diagonal_moves(modules: int) -> NDArray[np.int64]:
    """The paper's set with diagonal linear moves: 9 linear moves x 3^n hinge moves, minus the null move.

    Module 1 may move one cell along x and one along y in the same step
    (``9 * 3**n - 1`` rows), so that a diagonal run costs its length instead of
    a staircase's.
    """
    rows = [
        (dx, dy, *ang)
        for dx in (0, 1, -1)
        for dy in (0, 1, -1)
        for ang in itertools.product((0, 1, -1), repeat=modules)
        if dx or dy or any(ang)
    ]
    return np.array(rows, dtype=np.int64)


def single_joint_moves(modules: int) -> NDArray[np.int64]:
    """A successor set that grows linearly with n: one move of one kind at a time.

    The 4 linear moves, each hinge alone by one step either way, and each
    hinge step combined with each linear move: ``4 + 2n + 8n`` moves.
    """
    rows = [(*lin, *([0] * modules)) for lin in LINEAR_MOVES if any(lin)]
    for j in range(modules):
        for s in (1, -1):
            for lin in LINEAR_MOVES:
                ang = [0] * modules
                ang[j] = s
                rows.append((*lin, *ang))
    return np.array(rows, dtype=np.int64)



def local_moves(modules: int) -> NDArray[np.int64]:
    """A richer successor set that still grows linearly with n: one hinge, or two neighbouring hinges.

    Every combination of one linear move (or none) with a step of one hinge,
    or with steps of two neighbouring hinges (each either way), minus the
    null move: ``5 * (1 + 2n + 4(n-1)) - 1 = 30n - 16`` moves (104 for four
    modules, 224 for eight, against the paper's 404 and 32,804).  Turning two
    neighbouring hinges together lets a chain bend at one hinge and unbend at
    the next in one step, which is how it snakes into a passage.
    """
    angular = [[0] * modules]
    for j in range(modules):
        for s in (1, -1):
            a = [0] * modules
            a[j] = s
            angular.append(a)
    for j in range(modules - 1):
        for s in (1, -1):
            for t in (1, -1):
                a = [0] * modules
                a[j], a[j + 1] = s, t
                angular.append(a)
    rows = [(*lin, *ang) for lin in LINEAR_MOVES for ang in angular if any(lin) or any(ang)]
    return np.array(rows, dtype=np.int64)


#: Successor sets by name (the fast engine's ``successors`` option).
SUCCESSOR_SETS = {
    "paper": paper_moves,
    "diagonal": diagonal_moves,
    "single": single_joint_moves,
    "local": local_moves,
}


def successor_moves(name: str, modules: int) -> NDArray[np.int64]:
    """The moves of a named successor set: rows ``(dix, diy, dk1, .., dkn)``."""
    if name not in SUCCESSOR_SETS:
        known = ", ".join(sorted(SUCCESSOR_SETS))
        raise InputError(f"unknown successor set {name!r} (known: {known})", field="planner.successors")
    return _moves(name, modules).copy()


@functools.lru_cache(maxsize=64)
def _moves(name: str, modules: int) -> NDArray[np.int64]:
    # built once per set and size (the paper's set for eight modules has 32,804 rows)
    return SUCCESSOR_SETS[name](modules)

class Lattice:
    """Keys, states and bounds of the discretised search space."""

    def __init__(self, robot: Robot, world: Map, origin: Pose, angle_step: float) -> None:
        if not math.isfinite(angle_step) or angle_step <= 0:
            raise InputError(f"must be a positive number, got {angle_step!r}", field="planner.angle_step")
        turns = 360.0 / angle_step
        if abs(turns - round(turns)) > 1e-9:
            raise InputError(f"must divide 360 degrees evenly, got {angle_step:g}", field="planner.angle_step")
        self.robot = robot
        self.world = world
        self.origin = origin
        self.angle_step = float(angle_step)
        self.resolution = float(world.resolution)
        self.heading_steps = int(round(turns))
        n = robot.modules
        self.dims = 2 + n
        q0 = np.asarray(origin.q, dtype=float)
        self.q0 = q0
        lo = np.array([lim[0] for lim in robot.joint_limits])
        hi = np.array([lim[1] for lim in robot.joint_limits])
        # Every lattice angle must pass the checkers' joint test (JOINT_SLACK degrees): with a slack
        # of 1e-9 steps instead, a start angle of -3e-9 put a state at -180.000000003 on a -180
        # limit, which the fast engine took and the reference checker refused (hypothesis).  Half
        # the slack leaves room for the rounding of q0 + k * step.
        slack = 0.5 * JOINT_SLACK
        self.k_min = np.ceil((lo - slack - q0[1:]) / angle_step).astype(np.int64)
        self.k_max = np.floor((hi + slack - q0[1:]) / angle_step).astype(np.int64)
        res = self.resolution
        self.ix_min = int(math.ceil((0.0 - origin.x) / res - 1e-9))
        self.ix_max = int(math.floor((world.width - origin.x) / res + 1e-9))
        self.iy_min = int(math.ceil((0.0 - origin.y) / res - 1e-9))
        self.iy_max = int(math.floor((world.height - origin.y) / res + 1e-9))

    @property
    def grid_shape(self) -> tuple[int, int]:
        """Number of lattice positions along x and y."""
        return self.ix_max - self.ix_min + 1, self.iy_max - self.iy_min + 1

    def grid_xy(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Map coordinates of the lattice positions along x and along y."""
        ix = np.arange(self.ix_min, self.ix_max + 1)
        iy = np.arange(self.iy_min, self.iy_max + 1)
        return self.origin.x + ix * self.resolution, self.origin.y + iy * self.resolution

    def in_bounds(self, keys: NDArray[np.int64]) -> NDArray[np.bool_]:
        """Keys whose position lies in the map and whose hinge angles lie in their ranges."""
        ok = (keys[:, 0] >= self.ix_min) & (keys[:, 0] <= self.ix_max)
        ok &= (keys[:, 1] >= self.iy_min) & (keys[:, 1] <= self.iy_max)
        ok &= np.all((keys[:, 3:] >= self.k_min) & (keys[:, 3:] <= self.k_max), axis=1)
        return ok

    def wrap(self, keys: NDArray[np.int64]) -> NDArray[np.int64]:
        keys[:, 2] %= self.heading_steps
        return keys

    def states(self, keys: NDArray[np.int64]) -> tuple[NDArray, NDArray, NDArray]:
        """``(x, y, q)`` of keys of shape ``(N, 2+n)``; q1 in [-180, 180)."""
        keys = np.asarray(keys)
        x = self.origin.x + keys[:, 0] * self.resolution
        y = self.origin.y + keys[:, 1] * self.resolution
        q = self.q0 + keys[:, 2:] * self.angle_step
        q[:, 0] = (q[:, 0] + 180.0) % 360.0 - 180.0
        return x, y, q

    def key_of(self, pose: Pose, *, field: str) -> tuple[int, ...]:
        """The key of a pose, or InputError when the lattice cannot reach it exactly."""
        res, step = self.resolution, self.angle_step
        key = []
        for axis, v, v0 in (("x", pose.x, self.origin.x), ("y", pose.y, self.origin.y)):
            k = (v - v0) / res
            if abs(k - round(k)) > 1e-6:
                raise InputError(
                    f"{axis} = {v:g} is off the grid: the start's {axis} plus a multiple of the resolution {res:g} is required",
                    field=field,
                )
            key.append(int(round(k)))
        for i, (v, v0) in enumerate(zip(pose.q, self.q0, strict=True)):
            diff = wrap180(v - v0) if i == 0 else v - v0
            k = diff / step
            if abs(k - round(k)) > 1e-6:
                raise InputError(
                    f"q{i + 1} = {v:g} is not the start's q{i + 1} ({v0:g}) plus a multiple of the angle step {step:g}",
                    field=field,
                )
            key.append(int(round(k)) % self.heading_steps if i == 0 else int(round(k)))
        return tuple(key)
