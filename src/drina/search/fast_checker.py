"""The compiled checks of :mod:`drina.world.fast_geometry` on lattice keys, from Python.

The fast engine calls the kernels directly; this class is for tests and
tools: it answers the same questions as
:class:`drina.world.collision.CollisionChecker` for lattice keys.  (It lives
in ``search`` because it speaks the lattice's keys; for states off the
lattice, such as a sampling planner's, see
:class:`drina.world.compiled_checker.CompiledChecker`.)
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from drina.search.lattice import Lattice
from drina.world.fast_geometry import Geo, build_geo, make_work
from drina.world.fast_validity import corners_batch, states_clear_batch, steps_clear_batch


class FastChecker:
    """State and step validity of lattice keys ``(ix, iy, k1..kn)`` with the compiled tests."""

    def __init__(self, lattice: Lattice) -> None:
        self.lattice = lattice
        robot = lattice.robot
        self.theta0 = np.cumsum(np.asarray(lattice.q0, dtype=float))
        self.geo: Geo = build_geo(
            robot, lattice.world, self.theta0, lattice.angle_step, (lattice.origin.x, lattice.origin.y), lattice.resolution
        )
        self.work = make_work(robot.modules)

    def positions(self, keys: NDArray[np.int64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        lat = self.lattice
        return lat.origin.x + keys[:, 0] * lat.resolution, lat.origin.y + keys[:, 1] * lat.resolution

    def cumulative(self, keys: NDArray[np.int64]) -> NDArray[np.int64]:
        """Each module's cumulative angle index ``m_i = (k_1 + .. + k_i) mod T``."""
        return np.mod(np.cumsum(keys[:, 2:], axis=1), self.lattice.heading_steps).astype(np.int64)

    def corners(self, keys: NDArray[np.int64]) -> NDArray[np.float64]:
        keys = np.atleast_2d(np.asarray(keys, dtype=np.int64))
        x, y = self.positions(keys)
        return corners_batch(self.geo, x, y, self.cumulative(keys))

    def states_valid(self, keys: NDArray[np.int64]) -> NDArray[np.bool_]:
        """In the lattice's bounds (position and joint ranges) and collision-free."""
        keys = np.atleast_2d(np.asarray(keys, dtype=np.int64))
        ok = self.lattice.in_bounds(keys)
        x, y = self.positions(keys)
        ok &= states_clear_batch(self.geo, x, y, self.cumulative(keys))
        return ok

    def steps_valid(self, keys_a: NDArray[np.int64], keys_b: NDArray[np.int64]) -> NDArray[np.bool_]:
        """Whether each step a -> b is free along its motion (both ends assumed valid, as the reference does).

        ``keys_b - keys_a`` must be a lattice move: each hinge changes by a few
        steps at most (q1 the short way round).
        """
        a = np.atleast_2d(np.asarray(keys_a, dtype=np.int64))
        b = np.atleast_2d(np.asarray(keys_b, dtype=np.int64))
        T = self.lattice.heading_steps
        dk = b[:, 2:] - a[:, 2:]
        dk[:, 0] = (dk[:, 0] + T // 2) % T - T // 2
        if np.abs(dk).max(initial=0) > 4:
            raise ValueError("a step may turn each hinge by at most 4 angle steps")
        xa, ya = self.positions(a)
        xb, yb = self.positions(b)
        ok = self.lattice.in_bounds(a) & self.lattice.in_bounds(b)
        ok &= steps_clear_batch(self.geo, self.work, xa, ya, self.cumulative(a), xb, yb, dk.astype(np.int64))
        return ok
