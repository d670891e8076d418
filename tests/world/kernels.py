"""Compiled kernels and a checker that only the tests use (the engine calls the kernels one state at a time).

:class:`FastChecker` answers the questions of
:class:`drina.world.collision.CollisionChecker` for lattice keys with the
fast engine's compiled tests, in batches; :func:`clip_area` is the exact
overlap area the geometry tests compare with.  For states off the lattice,
the production checker is :class:`drina.world.compiled_checker.CompiledChecker`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from drina.compiled import kernel
from drina.search.lattice import Lattice
from drina.world.fast_geometry import I_N, Geo, build_geo, fk, make_work
from drina.world.fast_primitives import _orient
from drina.world.fast_validity import centres_of, parent_bounds, state_clear, step_clear


@kernel
def clip_area(poly, k, sq, buf_a, buf_b):  # noqa: ANN001, ANN201
    """Area of the intersection of a convex polygon (k vertices) with a convex ccw quadrilateral."""
    cnt = k
    for i in range(k):
        buf_a[i, 0] = poly[i, 0]
        buf_a[i, 1] = poly[i, 1]
    src = buf_a
    dst = buf_b
    for e in range(4):
        f = e + 1 if e < 3 else 0
        ax, ay = sq[e, 0], sq[e, 1]
        bx, by = sq[f, 0], sq[f, 1]
        out = 0
        for i in range(cnt):
            j = i + 1 if i + 1 < cnt else 0
            px, py = src[i, 0], src[i, 1]
            qx, qy = src[j, 0], src[j, 1]
            dp = _orient(ax, ay, bx, by, px, py)
            dq = _orient(ax, ay, bx, by, qx, qy)
            if dp >= 0.0:
                dst[out, 0] = px
                dst[out, 1] = py
                out += 1
            if (dp >= 0.0) != (dq >= 0.0):
                t = dp / (dp - dq)
                dst[out, 0] = px + t * (qx - px)
                dst[out, 1] = py + t * (qy - py)
                out += 1
        cnt = out
        if cnt < 3:
            return 0.0
        tmp = src
        src = dst
        dst = tmp
    a = 0.0
    for i in range(cnt):
        j = i + 1 if i + 1 < cnt else 0
        a += src[i, 0] * src[j, 1] - src[j, 0] * src[i, 1]
    return 0.5 * abs(a)


@kernel
def states_clear_batch(geo, xs, ys, ms):  # noqa: ANN001, ANN201
    n = geo.ip[I_N]
    out = np.zeros(len(xs), dtype=np.bool_)
    corners = np.zeros((n, 4, 2))
    hinges = np.zeros((n, 2))
    cen = np.zeros((n, 2))
    for t in range(len(xs)):
        fk(geo, xs[t], ys[t], ms[t], corners, hinges)
        centres_of(corners, cen)
        out[t] = state_clear(geo, corners, cen)
    return out


@kernel
def steps_clear_batch(geo, w, xa, ya, ma, xb, yb, dks):  # noqa: ANN001, ANN201
    n = geo.ip[I_N]
    out = np.zeros(len(xa), dtype=np.bool_)
    corners = np.zeros((n, 4, 2))
    hinges = np.zeros((n, 2))
    cen = np.zeros((n, 2))
    for t in range(len(xa)):
        fk(geo, xa[t], ya[t], ma[t], corners, hinges)
        centres_of(corners, cen)
        parent_bounds(geo, w, corners, cen, hinges)
        out[t] = step_clear(geo, w, xa[t], ya[t], ma[t], corners, cen, xb[t], yb[t], dks[t])
    return out


@kernel
def corners_batch(geo, xs, ys, ms):  # noqa: ANN001, ANN201
    n = geo.ip[I_N]
    out = np.zeros((len(xs), n, 4, 2))
    hinges = np.zeros((n, 2))
    for t in range(len(xs)):
        fk(geo, xs[t], ys[t], ms[t], out[t], hinges)
    return out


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
