"""Witness motions: lattice paths of a robot, built from macro moves and checked in free space.

A :class:`Motion` starts at a state and grows by macro moves (drive, turn,
reshape in place, reshape while driving), each a run of lattice steps of the
paper's kind (one grid cell along one axis, one angle step per angle).  A
macro is kept only if every state of it is valid and every step is free
along its swept motion in an empty world: in-range hinges and no module
overlapping another.  The generator then carves the map around the motion
(:mod:`drina.generator.carve`), so the motion is a path of that map.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from drina.robot import Robot
from drina.world.collision import CollisionChecker
from drina.world.map import Map

#: The empty world in which motions are checked: big enough that no motion reaches its walls.
ROOM = 100_000.0

#: The four unit drives of the paper's lattice.
DRIVES = ((1, 0), (-1, 0), (0, 1), (0, -1))


@dataclass
class Motion:
    """A growing lattice path: positions in map units, angles in degrees (q1 in [-180, 180))."""

    robot: Robot
    resolution: float
    angle_step: float
    xs: list[float]
    ys: list[float]
    qs: list[NDArray[np.float64]]
    checker: CollisionChecker = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.checker = CollisionChecker(self.robot, Map(ROOM, ROOM, (), resolution=self.resolution, inflation=0.0))

    @classmethod
    def at(cls, robot: Robot, q: tuple[float, ...], resolution: float = 1.0, angle_step: float = 5.0) -> Motion:
        """A motion that starts (and so far ends) at the middle of the empty world with angles ``q``."""
        return cls(robot, resolution, angle_step, [ROOM / 2], [ROOM / 2], [np.asarray(q, dtype=float)])

    def __len__(self) -> int:
        return len(self.xs)

    @property
    def q(self) -> NDArray[np.float64]:
        return self.qs[-1]

    def arrays(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        return np.asarray(self.xs), np.asarray(self.ys), np.asarray(self.qs)

    # -- macro moves ---------------------------------------------------------------
    def extend(self, steps: list[tuple[int, int, NDArray[np.int64]]]) -> bool:
        """Append steps ``(dx, dy, dk)`` (grid cells, angle steps) if every state and step is valid; else nothing."""
        if not steps:
            return True
        x, y, q = self.xs[-1], self.ys[-1], self.q
        xs, ys, qs = [], [], []
        for dx, dy, dk in steps:
            x, y = x + dx * self.resolution, y + dy * self.resolution
            q = q + np.asarray(dk, dtype=float) * self.angle_step
            q = q.copy()
            q[0] = (q[0] + 180.0) % 360.0 - 180.0
            xs.append(x)
            ys.append(y)
            qs.append(q)
        xa = np.array([self.xs[-1], *xs[:-1]])
        ya = np.array([self.ys[-1], *ys[:-1]])
        qa = np.array([self.q, *qs[:-1]])
        xb, yb, qb = np.array(xs), np.array(ys), np.array(qs)
        ok = self.checker.states_valid(xb, yb, qb)
        if not ok.all() or not self.checker.steps_valid(xa, ya, qa, xb, yb, qb).all():
            return False
        self.xs += xs
        self.ys += ys
        self.qs += qs
        return True

    def drive(self, dx: int, dy: int, cells: int) -> bool:
        """Drive ``cells`` grid cells along one axis (``dx, dy`` a unit drive)."""
        zero = np.zeros(self.robot.modules, dtype=np.int64)
        return self.extend([(dx, dy, zero)] * cells)

    def turn(self, sign: int, steps: int) -> bool:
        """Turn the whole robot about module 1's centre by ``steps`` angle steps (``sign`` +1 or -1)."""
        dk = np.zeros(self.robot.modules, dtype=np.int64)
        dk[0] = sign
        return self.extend([(0, 0, dk)] * steps)

    def reshape(self, target: tuple[float, ...], drive: tuple[int, int] = (0, 0), order: str = "together") -> bool:
        """Turn the hinges q2..qn to ``target``'s (q1 kept), optionally driving one cell a step.

        ``order`` ``together``: every hinge that differs moves at each step;
        ``one``: one hinge at a time, in chain order.  The drive stops when the
        hinges arrive.
        """
        want = np.round((np.asarray(target[1:], dtype=float) - self.q[1:]) / self.angle_step).astype(np.int64)
        n = self.robot.modules
        steps = []
        left = want.copy()
        while np.any(left != 0):
            dk = np.zeros(n, dtype=np.int64)
            if order == "together":
                dk[1:] = np.sign(left)
            else:
                j = int(np.flatnonzero(left)[0])
                dk[1 + j] = np.sign(left[j])
            left -= dk[1:]
            steps.append((drive[0], drive[1], dk))
        return self.extend(steps)

    def reshape_any(self, target: tuple[float, ...], drive: tuple[int, int], rng: np.random.Generator) -> bool:
        """:meth:`reshape` in one of its orders (together first), driving or not; whether one worked."""
        orders = ["together", "one"]
        if rng.random() < 0.3:
            orders.reverse()
        return any(self.reshape(target, drive, order) for order in orders)
