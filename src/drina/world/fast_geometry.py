"""Compiled (numba) validity tests for the fast engine, equal to :mod:`drina.world.collision`.

Everything here works on lattice states: the robot's pose is module 1's
centre ``(x, y)`` and, per module ``i``, the integer ``m_i = (k_1 + .. + k_i)
mod T`` that indexes the module's cumulative angle ``theta_i = Theta0_i + m_i
* step`` in precomputed cosine and sine tables (``T = 360 / step``).

The tests give the same answers as :class:`drina.world.collision.CollisionChecker`
(the reference), with the same tolerance :data:`~drina.world.collision.EPS`:

* a module collides when its square is closer than the inflation to a raw
  obstacle (an exact square-to-segment distance against the obstacles' edges,
  bucketed in a grid) or to the outer wall (its corners);
* two non-adjacent modules collide when their separating-axis overlap exceeds
  ``EPS`` (the reference's penetration depth);
* a step is executed as the reference's model: the linear move, then each
  changed hinge in chain order; each moving module's swept region is the
  convex hull of its corners at both ends of the phase (plus the tangent
  "apex" points for a rotation), tested against walls and obstacles, and
  against the fixed modules (overlap when the hull meets the square shrunk
  by ``EPS``, as the reference's robust ``intersects`` test).

Cheap exact bounds come first and decide most tests: a clearance field holds
the exact distance from points of a fine grid to the nearest raw obstacle
(capped), and since distance is 1-Lipschitz, ``field(g) - |p - g| <=
dist(p) <= field(g) + |p - g|`` for the field point ``g`` nearest to ``p``.  A
shape inside a disc of radius ``R`` about ``p`` is free when ``dist(p) - R``
keeps the clearance; a square whose inscribed disc (radius ``L/2``) already
comes too close collides.  Only inconclusive cases run the exact test.

One deliberate difference: with ``inflation == 0`` the reference accepts a
square that overlaps an obstacle (its distance, 0, is not below 0); these
tests require a clearance of at least ``1e-6`` and reject it (a subset of
what the reference accepts, never a superset).
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numpy.typing import NDArray

from drina.compiled import kernel
from drina.robot import DIAGONAL, Robot
from drina.world.collision import EPS
from drina.world.fast_primitives import _pt_seg_d2
from drina.world.map import Map

# indices into Geo.fp (float parameters)
F_SIDE, F_HALF, F_W, F_H, F_WALL_THR, F_OBS_THR, F_HF, F_BSIZE, F_RIN, F_RCIRC, F_STEP, F_FCAP, F_OX, F_OY, F_RES = range(15)
# indices into Geo.ip (integer parameters)
I_N, I_T, I_FNX, I_FNY, I_BNX, I_BNY, I_NEDGE = range(7)

#: Compiled geometry of one robot in one map on one lattice (a tuple of arrays numba can cache).
Geo = namedtuple(
    "Geo",
    ["fp", "ip", "diag", "cos_t", "sin_t", "field", "edges", "bstart", "bitems", "stamp", "apex_scale"],
)

_SQ2 = math.sqrt(2.0)
_C45 = math.cos(math.pi / 4.0)


def build_geo(robot: Robot, world: Map, theta0: NDArray[np.float64], angle_step: float, origin_xy: tuple[float, float],
              resolution: float) -> Geo:
    """Precompute tables, the clearance field and the bucketed obstacle edges.

    ``theta0`` holds each module's cumulative angle (degrees) at ``m_i = 0``;
    ``origin_xy`` and ``resolution`` map lattice indices to positions.
    """
    n = robot.modules
    T = int(round(360.0 / angle_step))
    ang = np.radians(theta0[:, None] + angle_step * np.arange(T)[None, :])
    cos_t, sin_t = np.cos(ang), np.sin(ang)
    side = float(robot.side)
    infl = float(world.inflation)
    r_in = side / 2.0
    r_circ = side / _SQ2
    # field spacing: fine enough for tight bounds, and sqrt2 * hf < L/2 + inflation so that a
    # square whose centre lies inside an obstacle is always caught by the cheap upper bound
    hf = min(resolution / 2.0, 0.9 * (r_in + max(infl, 0.0)) / _SQ2, side / 8.0)
    while (world.width / hf + 1) * (world.height / hf + 1) > 8e6:
        hf *= 1.25
    if _SQ2 * hf >= r_in + infl:
        raise ValueError("map too large for the fast engine's clearance field")
    fnx = int(math.floor(world.width / hf)) + 2
    fny = int(math.floor(world.height / hf)) + 2
    fcap = infl + 4.0 * side * max(1.0, n / 4.0)
    edges, edge_poly = obstacle_edges(world)
    field = obstacle_distance_grid(edges, edge_poly, 0.0, 0.0, float(hf), fnx, fny, float(fcap))
    bsize = max(2.0 * resolution, side / 2.0)
    bnx = int(math.floor(world.width / bsize)) + 1
    bny = int(math.floor(world.height / bsize)) + 1
    bstart, bitems = _bucket_edges(edges, bsize, bnx, bny)
    fp = np.zeros(15)
    fp[F_SIDE], fp[F_HALF], fp[F_W], fp[F_H] = side, side / 2.0, world.width, world.height
    fp[F_WALL_THR] = infl - EPS
    fp[F_OBS_THR] = max(infl - EPS, 1e-6)
    fp[F_HF], fp[F_BSIZE], fp[F_RIN], fp[F_RCIRC] = hf, bsize, r_in, r_circ
    fp[F_STEP], fp[F_FCAP] = math.radians(angle_step), fcap
    fp[F_OX], fp[F_OY], fp[F_RES] = origin_xy[0], origin_xy[1], resolution
    ip_ = np.zeros(7, dtype=np.int64)
    ip_[I_N], ip_[I_T], ip_[I_FNX], ip_[I_FNY], ip_[I_BNX], ip_[I_BNY], ip_[I_NEDGE] = n, T, fnx, fny, bnx, bny, len(edges)
    diag = np.array([k == DIAGONAL for k in robot.module_kinds()], dtype=np.bool_)
    # apex points of an arc turned by d steps: centre + (mid - centre) / cos^2(d * step / 2)
    dmax = 4
    apex_scale = np.array([1.0 / math.cos(math.radians(d * angle_step) / 2.0) ** 2 for d in range(dmax + 1)])
    stamp = np.zeros(len(edges) + 1, dtype=np.int64)
    return Geo(fp, ip_, diag, cos_t, sin_t, field, edges, bstart, bitems, stamp, apex_scale)


def obstacle_edges(world: Map) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Every edge of every obstacle ring as ``(x0, y0, x1, y1)``, and the index of its polygon."""
    segs, owner = [], []
    for k, poly in enumerate(world.obstacles):
        for ring in (poly.exterior, *poly.interiors):
            c = np.asarray(ring.coords)
            segs.append(np.concatenate((c[:-1], c[1:]), axis=1))
            owner.append(np.full(len(c) - 1, k, dtype=np.int64))
    if not segs:
        return np.zeros((0, 4)), np.zeros(0, dtype=np.int64)
    return np.concatenate(segs).astype(np.float64), np.concatenate(owner)


@kernel
def obstacle_distance_grid(edges, edge_poly, x0, y0, h, nx, ny, cap):  # noqa: ANN001, ANN201
    """Exact distance from each grid point ``(x0 + i h, y0 + j h)`` to the nearest obstacle, capped at ``cap``.

    0 inside an obstacle (even-odd rule over each polygon's rings), as
    shapely's point-to-polygon distance.
    """
    out = np.full((nx, ny), cap, np.float64)
    ne = len(edges)
    for e in range(ne):
        ax, ay, bx, by = edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]
        i0 = max(int(math.floor((min(ax, bx) - cap - x0) / h)), 0)
        i1 = min(int(math.ceil((max(ax, bx) + cap - x0) / h)), nx - 1)
        j0 = max(int(math.floor((min(ay, by) - cap - y0) / h)), 0)
        j1 = min(int(math.ceil((max(ay, by) + cap - y0) / h)), ny - 1)
        for i in range(i0, i1 + 1):
            px = x0 + i * h
            for j in range(j0, j1 + 1):
                d2 = _pt_seg_d2(px, y0 + j * h, ax, ay, bx, by)
                if d2 < out[i, j] * out[i, j]:
                    out[i, j] = math.sqrt(d2)
    # interiors, polygon by polygon
    npoly = edge_poly[-1] + 1 if ne else 0
    xs = np.zeros(ne + 1)
    start = 0
    for k in range(npoly):
        stop = start
        while stop < ne and edge_poly[stop] == k:
            stop += 1
        ylo = math.inf
        yhi = -math.inf
        for e in range(start, stop):
            ylo = min(ylo, edges[e, 1], edges[e, 3])
            yhi = max(yhi, edges[e, 1], edges[e, 3])
        j0 = max(int(math.ceil((ylo - y0) / h)), 0)
        j1 = min(int(math.floor((yhi - y0) / h)), ny - 1)
        for j in range(j0, j1 + 1):
            y = y0 + j * h
            c = 0
            for e in range(start, stop):
                ay = edges[e, 1]
                by = edges[e, 3]
                if (ay > y) != (by > y):
                    ax = edges[e, 0]
                    bx = edges[e, 2]
                    xs[c] = ax + (y - ay) * (bx - ax) / (by - ay)
                    c += 1
            xs[:c].sort()
            for t in range(0, c - 1, 2):
                i0 = max(int(math.ceil((xs[t] - x0) / h)), 0)
                i1 = min(int(math.floor((xs[t + 1] - x0) / h)), nx - 1)
                for i in range(i0, i1 + 1):
                    out[i, j] = 0.0
        start = stop
    return out


def grid_clearance(world: Map, x0: float, y0: float, h: float, nx: int, ny: int, *,
                   cap: float | None = None) -> NDArray[np.float64]:
    """:meth:`drina.world.map.Map.point_clearance` on a grid (distance to obstacles and wall minus the inflation).

    With ``cap`` the obstacle distance is exact where it is below ``cap`` and
    ``cap`` elsewhere (so the clearance is exact below ``cap - inflation``, and
    at least that elsewhere): each obstacle edge then visits only the grid
    points within ``cap`` of it, which makes the grid's cost follow the
    obstacles' perimeter instead of perimeter times the whole map.
    """
    edges, owner = obstacle_edges(world)
    far = float(world.width + world.height)
    d = obstacle_distance_grid(edges, owner, float(x0), float(y0), float(h), int(nx), int(ny),
                               far if cap is None else min(float(cap), far))
    gx = x0 + np.arange(nx) * h
    gy = y0 + np.arange(ny) * h
    # in place: on a big map each full-size temporary is hundreds of MB
    np.minimum(d, np.minimum(gx, world.width - gx)[:, None], out=d)
    np.minimum(d, np.minimum(gy, world.height - gy)[None, :], out=d)
    d -= world.inflation
    return d


def _bucket_edges(edges: NDArray[np.float64], bsize: float, bnx: int, bny: int) -> tuple[NDArray, NDArray]:
    """CSR lists of the edges whose bounding box meets each bucket (conservative), each list in edge order.

    Vectorised (a big floor has a million buckets): every (bucket, edge) pair,
    made in edge order and sorted stably by bucket.
    """
    if len(edges) == 0:
        return np.zeros(bnx * bny + 1, dtype=np.int64), np.zeros(0, dtype=np.int64)
    lo_x, hi_x = np.minimum(edges[:, 0], edges[:, 2]), np.maximum(edges[:, 0], edges[:, 2])
    lo_y, hi_y = np.minimum(edges[:, 1], edges[:, 3]), np.maximum(edges[:, 1], edges[:, 3])
    i0 = np.clip(np.floor(lo_x / bsize).astype(np.int64), 0, bnx - 1)
    i1 = np.clip(np.floor(hi_x / bsize).astype(np.int64), 0, bnx - 1)
    j0 = np.clip(np.floor(lo_y / bsize).astype(np.int64), 0, bny - 1)
    j1 = np.clip(np.floor(hi_y / bsize).astype(np.int64), 0, bny - 1)
    ni, nj = i1 - i0 + 1, j1 - j0 + 1
    count = ni * nj
    edge = np.repeat(np.arange(len(edges), dtype=np.int64), count)
    # each pair's rank within its edge's box, row by row (i outer, j inner, as the loops of the lists did)
    rank = np.arange(len(edge), dtype=np.int64) - np.repeat(np.cumsum(count) - count, count)
    bucket = (i0[edge] + rank // nj[edge]) * bny + j0[edge] + rank % nj[edge]
    order = np.argsort(bucket, kind="stable")
    bstart = np.zeros(bnx * bny + 1, dtype=np.int64)
    bstart[1:] = np.cumsum(np.bincount(bucket, minlength=bnx * bny))
    return bstart, edge[order]


#: Scratch arrays for one thread of checks (numba allocates nothing per child with these).
Work = namedtuple(
    "Work",
    ["c0", "c1", "h0", "h1", "pts", "hull", "clip_a", "clip_b", "m", "cen0", "cen1", "sq", "lb", "wall", "rad", "rho", "safe"],
)


def make_work(n: int) -> Work:
    return Work(
        np.zeros((n, 4, 2)), np.zeros((n, 4, 2)), np.zeros((n, 2)), np.zeros((n, 2)),
        np.zeros((12, 2)), np.zeros((13, 2)), np.zeros((32, 2)), np.zeros((32, 2)),
        np.zeros(n, dtype=np.int64), np.zeros((n, 2)), np.zeros((n, 2)), np.zeros((4, 2)),
        np.zeros(n), np.zeros(n), np.zeros((n, n)), np.zeros(n), np.zeros(n, dtype=np.bool_),
    )


# -- kinematics -------------------------------------------------------------------
@kernel
def fk(geo, x, y, m, corners, hinges):  # noqa: ANN001, ANN201
    """Corners (n, 4, 2) and hinge points P_i (n, 2) of the state (x, y, m)."""
    n = geo.ip[I_N]
    L = geo.fp[F_SIDE]
    px, py = _first_hinge(geo, x, y, m)
    for i in range(n):
        c = geo.cos_t[i, m[i]]
        s = geo.sin_t[i, m[i]]
        hinges[i, 0] = px
        hinges[i, 1] = py
        corners[i, 0, 0] = px
        corners[i, 0, 1] = py
        if geo.diag[i]:
            # u(t - 45), u(t), u(t + 45)
            am_x = (c + s) * _C45
            am_y = (s - c) * _C45
            ap_x = (c - s) * _C45
            ap_y = (s + c) * _C45
            corners[i, 1, 0] = px + L * am_x
            corners[i, 1, 1] = py + L * am_y
            nx_ = px + L * _SQ2 * c
            ny_ = py + L * _SQ2 * s
            corners[i, 2, 0] = nx_
            corners[i, 2, 1] = ny_
            corners[i, 3, 0] = px + L * ap_x
            corners[i, 3, 1] = py + L * ap_y
        else:
            c1x = px + L * c
            c1y = py + L * s
            corners[i, 1, 0] = c1x
            corners[i, 1, 1] = c1y
            corners[i, 2, 0] = c1x - L * s
            corners[i, 2, 1] = c1y + L * c
            corners[i, 3, 0] = px - L * s
            corners[i, 3, 1] = py + L * c
            nx_ = c1x
            ny_ = c1y
        px = nx_
        py = ny_


@kernel(inline=True)
def _first_hinge(geo, x, y, m):  # noqa: ANN001, ANN202
    """P_1, module 1's first corner, from its centre (x, y): for a diagonal link the centre is the link's middle."""
    L = geo.fp[F_SIDE]
    c = geo.cos_t[0, m[0]]
    s = geo.sin_t[0, m[0]]
    if geo.diag[0]:
        return x - (L / _SQ2) * c, y - (L / _SQ2) * s
    half = geo.fp[F_HALF]
    return x - half * (c - s), y - half * (s + c)


@kernel
def cumulative(geo, comps, m):  # noqa: ANN001, ANN201
    """Each module's cumulative angle index ``m_i = (k_1 + .. + k_i) mod T`` from lattice components ``ix, iy, k1..kn``."""
    T = geo.ip[I_T]
    acc = 0
    for i in range(geo.ip[I_N]):
        acc += comps[2 + i]
        m[i] = acc % T


@kernel
def fk_centres(geo, x, y, m, cen):  # noqa: ANN001, ANN201
    """Module centres (n, 2) of the state (x, y, m): :func:`fk` without the corners (for the heuristic and costs)."""
    n = geo.ip[I_N]
    L = geo.fp[F_SIDE]
    half = geo.fp[F_HALF]
    px, py = _first_hinge(geo, x, y, m)
    for i in range(n):
        c = geo.cos_t[i, m[i]]
        s = geo.sin_t[i, m[i]]
        if geo.diag[i]:
            # the centre is the middle of the diagonal from P_i to P_i + L sqrt2 u(t)
            cen[i, 0] = px + (L / _SQ2) * c
            cen[i, 1] = py + (L / _SQ2) * s
            px += L * _SQ2 * c
            py += L * _SQ2 * s
        else:
            cen[i, 0] = px + half * (c - s)
            cen[i, 1] = py + half * (s + c)
            px += L * c
            py += L * s
