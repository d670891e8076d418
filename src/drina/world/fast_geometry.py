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
    wx = np.minimum(gx, world.width - gx)[:, None]
    wy = np.minimum(gy, world.height - gy)[None, :]
    return np.minimum(d, np.minimum(wx, wy)) - world.inflation


def _bucket_edges(edges: NDArray[np.float64], bsize: float, bnx: int, bny: int) -> tuple[NDArray, NDArray]:
    """CSR lists of the edges whose bounding box meets each bucket (conservative)."""
    lists: list[list[int]] = [[] for _ in range(bnx * bny)]
    for e, (x0, y0, x1, y1) in enumerate(edges):
        i0 = min(max(int(math.floor(min(x0, x1) / bsize)), 0), bnx - 1)
        i1 = min(max(int(math.floor(max(x0, x1) / bsize)), 0), bnx - 1)
        j0 = min(max(int(math.floor(min(y0, y1) / bsize)), 0), bny - 1)
        j1 = min(max(int(math.floor(max(y0, y1) / bsize)), 0), bny - 1)
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                lists[i * bny + j].append(e)
    bstart = np.zeros(bnx * bny + 1, dtype=np.int64)
    bstart[1:] = np.cumsum([len(v) for v in lists])
    items = np.array([e for v in lists for e in v], dtype=np.int64)
    return bstart, items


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


# -- primitives -------------------------------------------------------------------
@kernel(inline=True)
def _pt_seg_d2(px, py, ax, ay, bx, by):  # noqa: ANN001, ANN202
    ex = bx - ax
    ey = by - ay
    vx = px - ax
    vy = py - ay
    ee = ex * ex + ey * ey
    t = 0.0
    if ee > 0.0:
        t = (vx * ex + vy * ey) / ee
        if t < 0.0:
            t = 0.0
        elif t > 1.0:
            t = 1.0
    dx = vx - t * ex
    dy = vy - t * ey
    return dx * dx + dy * dy


@kernel(inline=True)
def _orient(ax, ay, bx, by, cx, cy):  # noqa: ANN001, ANN202
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@kernel
def seg_seg_dist(ax, ay, bx, by, cx, cy, dx, dy):  # noqa: ANN001, ANN201
    """Distance between segments ab and cd (0 when they meet)."""
    d1 = _orient(ax, ay, bx, by, cx, cy)
    d2 = _orient(ax, ay, bx, by, dx, dy)
    d3 = _orient(cx, cy, dx, dy, ax, ay)
    d4 = _orient(cx, cy, dx, dy, bx, by)
    if ((d1 > 0.0 and d2 < 0.0) or (d1 < 0.0 and d2 > 0.0)) and ((d3 > 0.0 and d4 < 0.0) or (d3 < 0.0 and d4 > 0.0)):
        return 0.0
    m = _pt_seg_d2(ax, ay, cx, cy, dx, dy)
    v = _pt_seg_d2(bx, by, cx, cy, dx, dy)
    if v < m:
        m = v
    v = _pt_seg_d2(cx, cy, ax, ay, bx, by)
    if v < m:
        m = v
    v = _pt_seg_d2(dx, dy, ax, ay, bx, by)
    if v < m:
        m = v
    return math.sqrt(m)


@kernel
def poly_seg_dist(poly, k, ax, ay, bx, by):  # noqa: ANN001, ANN201
    """Distance from a convex counter-clockwise polygon (k vertices) to segment ab; 0 if they meet."""
    ina = True
    inb = True
    for i in range(k):
        j = i + 1 if i + 1 < k else 0
        px, py = poly[i, 0], poly[i, 1]
        qx, qy = poly[j, 0], poly[j, 1]
        if _orient(px, py, qx, qy, ax, ay) < 0.0:
            ina = False
        if _orient(px, py, qx, qy, bx, by) < 0.0:
            inb = False
    if ina or inb:
        return 0.0
    best = math.inf
    for i in range(k):
        j = i + 1 if i + 1 < k else 0
        d = seg_seg_dist(poly[i, 0], poly[i, 1], poly[j, 0], poly[j, 1], ax, ay, bx, by)
        if d < best:
            best = d
            if best == 0.0:
                return 0.0
    return best


@kernel
def convex_hull(pts, k, out):  # noqa: ANN001, ANN201
    """Andrew's monotone chain: the hull of pts[:k] into out, counter-clockwise; returns its size."""
    # insertion sort by (x, y) (k <= 12)
    for i in range(1, k):
        x = pts[i, 0]
        y = pts[i, 1]
        j = i - 1
        while j >= 0 and (pts[j, 0] > x or (pts[j, 0] == x and pts[j, 1] > y)):
            pts[j + 1, 0] = pts[j, 0]
            pts[j + 1, 1] = pts[j, 1]
            j -= 1
        pts[j + 1, 0] = x
        pts[j + 1, 1] = y
    h = 0
    for i in range(k):
        while h >= 2 and _orient(out[h - 2, 0], out[h - 2, 1], out[h - 1, 0], out[h - 1, 1], pts[i, 0], pts[i, 1]) <= 0.0:
            h -= 1
        out[h, 0] = pts[i, 0]
        out[h, 1] = pts[i, 1]
        h += 1
    lo = h + 1
    for i in range(k - 2, -1, -1):
        while h >= lo and _orient(out[h - 2, 0], out[h - 2, 1], out[h - 1, 0], out[h - 1, 1], pts[i, 0], pts[i, 1]) <= 0.0:
            h -= 1
        out[h, 0] = pts[i, 0]
        out[h, 1] = pts[i, 1]
        h += 1
    return h - 1 if h > 1 else h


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
def hull_meets_inset_square(hull, k, sq, L):  # noqa: ANN001, ANN201
    """Whether a convex ccw polygon (k vertices) meets the square shrunk by EPS on every side (touching counts).

    The reference's overlap test (``intersects`` of the square buffered by
    ``-EPS`` with the hull), by separating axes; rounding is resolved towards
    "meets" so that this never accepts what the reference rejects.
    """
    cx = 0.25 * (sq[0, 0] + sq[1, 0] + sq[2, 0] + sq[3, 0])
    cy = 0.25 * (sq[0, 1] + sq[1, 1] + sq[2, 1] + sq[3, 1])
    f = (L - 2.0 * EPS) / L
    ins = np.empty((4, 2))
    for v in range(4):
        ins[v, 0] = cx + (sq[v, 0] - cx) * f
        ins[v, 1] = cy + (sq[v, 1] - cy) * f
    for s_ in range(2):
        cnt = 4 if s_ == 0 else k
        for e in range(cnt):
            if s_ == 0:
                f1 = e + 1 if e < 3 else 0
                ex = ins[f1, 0] - ins[e, 0]
                ey = ins[f1, 1] - ins[e, 1]
            else:
                f1 = e + 1 if e + 1 < k else 0
                ex = hull[f1, 0] - hull[e, 0]
                ey = hull[f1, 1] - hull[e, 1]
            nrm = math.sqrt(ex * ex + ey * ey)
            if nrm == 0.0:
                continue
            ax = -ey / nrm
            ay = ex / nrm
            amin = math.inf
            amax = -math.inf
            for v in range(4):
                pv = ax * ins[v, 0] + ay * ins[v, 1]
                amin = min(amin, pv)
                amax = max(amax, pv)
            bmin = math.inf
            bmax = -math.inf
            for v in range(k):
                pv = ax * hull[v, 0] + ay * hull[v, 1]
                bmin = min(bmin, pv)
                bmax = max(bmax, pv)
            if amax < bmin - 1e-12 or bmax < amin - 1e-12:
                return False
    return True


@kernel
def sat_penetration(a, b):  # noqa: ANN001, ANN201
    """Smallest projection overlap of two quadrilaterals over their 8 edge normals (the reference's depth)."""
    pen = math.inf
    for s in range(2):
        p = a if s == 0 else b
        for e in range(4):
            f = e + 1 if e < 3 else 0
            ex = p[f, 0] - p[e, 0]
            ey = p[f, 1] - p[e, 1]
            nrm = math.sqrt(ex * ex + ey * ey)
            axx = -ey / nrm
            axy = ex / nrm
            amin = math.inf
            amax = -math.inf
            bmin = math.inf
            bmax = -math.inf
            for v in range(4):
                pa = axx * a[v, 0] + axy * a[v, 1]
                pb = axx * b[v, 0] + axy * b[v, 1]
                amin = min(amin, pa)
                amax = max(amax, pa)
                bmin = min(bmin, pb)
                bmax = max(bmax, pb)
            ov = min(amax, bmax) - max(amin, bmin)
            if ov < pen:
                pen = ov
    return pen


# -- clearance --------------------------------------------------------------------
@kernel(inline=True)
def _field_near(field, hf, px, py):  # noqa: ANN001, ANN202
    """(field value at the nearest field point, distance to that point); ``hf``: the field's spacing.

    (The field, not the Geo tuple: an inlined function that takes a tuple
    still updates the reference count of every array in it, on every call.)
    """
    i = int(round(px / hf))
    j = int(round(py / hf))
    nx = field.shape[0]
    ny = field.shape[1]
    if i < 0:
        i = 0
    elif i >= nx:
        i = nx - 1
    if j < 0:
        j = 0
    elif j >= ny:
        j = ny - 1
    dx = px - i * hf
    dy = py - j * hf
    return field[i, j], math.sqrt(dx * dx + dy * dy)


@kernel
def _points_clear_of_edge(pts, k, ax, ay, bx, by, thr):  # noqa: ANN001, ANN201
    """Sufficient: all points lie on one side of the edge's line, or beyond one of its ends, by thr."""
    ex = bx - ax
    ey = by - ay
    ln = math.sqrt(ex * ex + ey * ey)
    if ln == 0.0:
        return False
    ux = ex / ln
    uy = ey / ln
    smin = math.inf
    smax = -math.inf
    tmin = math.inf
    tmax = -math.inf
    for i in range(k):
        vx = pts[i, 0] - ax
        vy = pts[i, 1] - ay
        sv = ux * vy - uy * vx
        tv = ux * vx + uy * vy
        smin = min(smin, sv)
        smax = max(smax, sv)
        tmin = min(tmin, tv)
        tmax = max(tmax, tv)
    return smin >= thr or smax <= -thr or tmin >= ln + thr or tmax <= -thr


@kernel
def _poly_obstacles_clear(geo, poly, k, is_hull, hull):  # noqa: ANN001, ANN201
    """Exact: every obstacle edge keeps the clearance from the convex hull of poly[:k].

    With ``is_hull`` the points already are a convex ccw polygon; otherwise
    their hull is built into ``hull`` only if some edge is not trivially clear.
    """
    thr = geo.fp[F_OBS_THR]
    if geo.ip[I_NEDGE] == 0:
        return True
    x0 = poly[0, 0]
    x1 = x0
    y0 = poly[0, 1]
    y1 = y0
    for i in range(1, k):
        x0 = min(x0, poly[i, 0])
        x1 = max(x1, poly[i, 0])
        y0 = min(y0, poly[i, 1])
        y1 = max(y1, poly[i, 1])
    x0 -= thr
    y0 -= thr
    x1 += thr
    y1 += thr
    bs = geo.fp[F_BSIZE]
    bnx = geo.ip[I_BNX]
    bny = geo.ip[I_BNY]
    i0 = max(int(math.floor(x0 / bs)), 0)
    i1 = min(int(math.floor(x1 / bs)), bnx - 1)
    j0 = max(int(math.floor(y0 / bs)), 0)
    j1 = min(int(math.floor(y1 / bs)), bny - 1)
    stamp = geo.stamp
    ne = geo.ip[I_NEDGE]
    stamp[ne] += 1
    q = stamp[ne]
    edges = geo.edges
    for i in range(i0, i1 + 1):
        for j in range(j0, j1 + 1):
            b = i * bny + j
            for t in range(geo.bstart[b], geo.bstart[b + 1]):
                e = geo.bitems[t]
                if stamp[e] == q:
                    continue
                stamp[e] = q
                ax, ay, bx, by = edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]
                if max(ax, bx) < x0 or min(ax, bx) > x1 or max(ay, by) < y0 or min(ay, by) > y1:
                    continue
                if _points_clear_of_edge(poly, k, ax, ay, bx, by, thr):
                    continue
                if not is_hull:
                    k = convex_hull(poly, k, hull)
                    poly = hull
                    is_hull = True
                if poly_seg_dist(poly, k, ax, ay, bx, by) < thr:
                    return False
    return True


@kernel
def _wall_clear(geo, pts, k):  # noqa: ANN001, ANN201
    thr = geo.fp[F_WALL_THR]
    W = geo.fp[F_W]
    H = geo.fp[F_H]
    for i in range(k):
        x = pts[i, 0]
        y = pts[i, 1]
        if x < thr or W - x < thr or y < thr or H - y < thr:
            return False
    return True


@kernel
def square_clear(geo, sq, cx, cy):  # noqa: ANN001, ANN201
    """A module square (4 ccw corners, centre cx, cy) keeps its clearance from walls and obstacles."""
    field = geo.field
    hf = geo.fp[F_HF]
    if not _wall_clear(geo, sq, 4):
        return False
    thr = geo.fp[F_OBS_THR]
    fv, d = _field_near(field, hf, cx, cy)
    if fv - d - geo.fp[F_RCIRC] >= thr:
        return True
    if fv < geo.fp[F_FCAP]:
        ub = fv + d - geo.fp[F_RIN]
        if ub < 0.0:
            ub = 0.0
        if ub < thr:
            return False
    return _poly_obstacles_clear(geo, sq, 4, True, sq)


@kernel
def hull_clear(geo, pts, k, hull):  # noqa: ANN001, ANN201
    """The convex hull of pts[:k] keeps its clearance (it must contain a valid square: see the module doc)."""
    field = geo.field
    hf = geo.fp[F_HF]
    if not _wall_clear(geo, pts, k):
        return False
    cx = 0.0
    cy = 0.0
    for i in range(k):
        cx += pts[i, 0]
        cy += pts[i, 1]
    cx /= k
    cy /= k
    r2 = 0.0
    for i in range(k):
        dx = pts[i, 0] - cx
        dy = pts[i, 1] - cy
        r2 = max(r2, dx * dx + dy * dy)
    fv, d = _field_near(field, hf, cx, cy)
    if fv - d - math.sqrt(r2) >= geo.fp[F_OBS_THR]:
        return True
    return _poly_obstacles_clear(geo, pts, k, False, hull)


# -- states and steps -------------------------------------------------------------
@kernel
def centres_of(corners, cen):  # noqa: ANN001, ANN201
    n = corners.shape[0]
    for i in range(n):
        cen[i, 0] = 0.25 * (corners[i, 0, 0] + corners[i, 1, 0] + corners[i, 2, 0] + corners[i, 3, 0])
        cen[i, 1] = 0.25 * (corners[i, 0, 1] + corners[i, 1, 1] + corners[i, 2, 1] + corners[i, 3, 1])


@kernel
def state_clear(geo, corners, cen):  # noqa: ANN001, ANN201
    """A state (its corners and module centres) is free of collisions with the world and itself.

    Cheap tests first, for every module, so that a state one of them rejects
    runs no exact test at all: the walls (corners); the clearance field's
    bounds (free: the circumscribed disc keeps the clearance, or the four
    discs about the square's quarters do; blocked: the inscribed disc or a
    corner comes too close); two non-adjacent centres closer than a side.
    Then the exact square tests of the undecided modules, and the exact
    self-collision test of close pairs.  (Written out with indices and the
    parameters read once: in the compiled loop this is several times faster
    than calling a helper per module.)
    """
    field = geo.field
    hf = geo.fp[F_HF]
    n = geo.ip[I_N]
    if n > 62:
        return _state_clear_plain(geo, corners, cen)
    fp = geo.fp
    wthr = fp[F_WALL_THR]
    W = fp[F_W]
    H = fp[F_H]
    thr = fp[F_OBS_THR]
    cap = fp[F_FCAP]
    rc = fp[F_RCIRC]
    rin = fp[F_RIN]
    pending = 0
    for i in range(n):
        for v in range(4):
            x = corners[i, v, 0]
            y = corners[i, v, 1]
            if x < wthr or W - x < wthr or y < wthr or H - y < wthr:
                return False
        cx = cen[i, 0]
        cy = cen[i, 1]
        fv, d = _field_near(field, hf, cx, cy)
        if fv - d - rc >= thr:
            continue
        if fv < cap and max(fv + d - rin, 0.0) < thr:
            return False
        free = True
        for v in range(4):
            x = corners[i, v, 0]
            y = corners[i, v, 1]
            fv, d = _field_near(field, hf, x, y)
            if fv < cap and fv + d < thr:
                return False
            if free:
                fv, d = _field_near(field, hf, 0.5 * (x + cx), 0.5 * (y + cy))
                if fv - d - 0.5 * rc < thr:
                    free = False
        if not free:
            pending |= 1 << i
    L = fp[F_SIDE]
    far2 = 2.0 * L * L
    near2 = (L - 2 * EPS) * (L - 2 * EPS)
    close = False
    for a in range(n):
        for b in range(a + 2, n):
            dx = cen[a, 0] - cen[b, 0]
            dy = cen[a, 1] - cen[b, 1]
            d2 = dx * dx + dy * dy
            if d2 < near2:
                return False
            if d2 < far2:
                close = True
    if pending:
        for i in range(n):
            if (pending >> i) & 1 and not _poly_obstacles_clear(geo, corners[i], 4, True, corners[i]):
                return False
    if close:
        for a in range(n):
            for b in range(a + 2, n):
                dx = cen[a, 0] - cen[b, 0]
                dy = cen[a, 1] - cen[b, 1]
                if dx * dx + dy * dy < far2 and sat_penetration(corners[a], corners[b]) > EPS:
                    return False
    return True


@kernel(inline=True)
def centres_blocked(field, fp, cen):  # noqa: ANN001, ANN201
    """Whether the module centres alone show a state blocked: :func:`state_clear`'s rejections that need no corners.

    A module's inscribed disc reaches past the wall threshold (then so does
    one of its corners) or, by the clearance field, into an obstacle; or two
    non-adjacent centres are closer than a side.  Every state this rejects,
    :func:`state_clear` rejects too, so the search can drop such a state
    when it first meets it instead of queueing it (most of the states a
    search in a confined map pops are blocked).  (The field and parameters,
    not the Geo tuple: the search loop calls this for every new state.)
    """
    hf = fp[F_HF]
    wthr = fp[F_WALL_THR]
    W = fp[F_W]
    H = fp[F_H]
    thr = fp[F_OBS_THR]
    cap = fp[F_FCAP]
    rin = fp[F_RIN]
    n = cen.shape[0]
    for i in range(n):
        cx = cen[i, 0]
        cy = cen[i, 1]
        if cx - rin < wthr or W - cx - rin < wthr or cy - rin < wthr or H - cy - rin < wthr:
            return True
        fv, d = _field_near(field, hf, cx, cy)
        if fv < cap and max(fv + d - rin, 0.0) < thr:
            return True
    L = fp[F_SIDE]
    near2 = (L - 2 * EPS) * (L - 2 * EPS)
    for a in range(n):
        for b in range(a + 2, n):
            dx = cen[a, 0] - cen[b, 0]
            dy = cen[a, 1] - cen[b, 1]
            if dx * dx + dy * dy < near2:
                return True
    return False


@kernel
def _state_clear_plain(geo, corners, cen):  # noqa: ANN001, ANN202
    """:func:`state_clear` module by module (for chains too long for its bit mask)."""
    n = geo.ip[I_N]
    for i in range(n):
        if not square_clear(geo, corners[i], cen[i, 0], cen[i, 1]):
            return False
    L = geo.fp[F_SIDE]
    far2 = 2.0 * L * L
    for a in range(n):
        for b in range(a + 2, n):
            dx = cen[a, 0] - cen[b, 0]
            dy = cen[a, 1] - cen[b, 1]
            d2 = dx * dx + dy * dy
            if d2 >= far2:
                continue
            if d2 < (L - 2 * EPS) * (L - 2 * EPS):
                return False
            if sat_penetration(corners[a], corners[b]) > EPS:
                return False
    return True


@kernel
def parent_bounds(geo, w, corners_a, cen_a, hinges_a):  # noqa: ANN001, ANN201
    """Per-state data for the cheap whole-step test of :func:`step_clear` (call once per expanded state).

    ``w.lb[i]``: a lower bound on module i's clearance from the obstacles;
    ``w.wall[i]``: its corners' distance to the wall; ``w.rad[i, j]``: the
    largest distance from rotation centre j (module 1's centre for j = 0,
    else hinge P_j) to a corner of module i, for j <= i.
    """
    field = geo.field
    hf = geo.fp[F_HF]
    n = geo.ip[I_N]
    W = geo.fp[F_W]
    H = geo.fp[F_H]
    rc = geo.fp[F_RCIRC]
    for i in range(n):
        fv, d = _field_near(field, hf, cen_a[i, 0], cen_a[i, 1])
        w.lb[i] = fv - d - rc
        wl = math.inf
        for v in range(4):
            x = corners_a[i, v, 0]
            y = corners_a[i, v, 1]
            wl = min(wl, x, W - x, y, H - y)
        w.wall[i] = wl
        for j in range(i + 1):
            if j == 0:
                cx = cen_a[0, 0]
                cy = cen_a[0, 1]
            else:
                cx = hinges_a[j, 0]
                cy = hinges_a[j, 1]
            r2 = 0.0
            for v in range(4):
                ex = corners_a[i, v, 0] - cx
                ey = corners_a[i, v, 1] - cy
                r2 = max(r2, ex * ex + ey * ey)
            w.rad[i, j] = math.sqrt(r2)


@kernel
def step_clear(geo, w, xa, ya, ma, corners_a, cen_a, xb, yb, dk):  # noqa: ANN001, ANN201
    """The step from state a (with its corners and centres) to b = a + move is free along its motion.

    ``ma`` are a's cumulative angle indices, ``dk`` the move's hinge steps
    (k_1 .. k_n); b's position is (xb, yb).  Follows
    :meth:`drina.world.collision.CollisionChecker.steps_valid`.
    """
    field = geo.field
    hf = geo.fp[F_HF]
    n = geo.ip[I_N]
    T = geo.ip[I_T]
    pts = w.pts
    hull = w.hull
    dx = xb - xa
    dy = yb - ya
    # Cheap whole-step bound: every point of module i stays within rho_i of where it starts
    # (translation length plus arc lengths), so do all the reference's hull points; the module
    # is safe when its start clearance exceeds rho_i (see parent_bounds).
    thr = geo.fp[F_OBS_THR]
    wthr = geo.fp[F_WALL_THR]
    rc = geo.fp[F_RCIRC]
    step = geo.fp[F_STEP]
    tr = math.sqrt(dx * dx + dy * dy)
    all_safe = True
    for i in range(n):
        rho = tr
        for j in range(i + 1):
            if dk[j] != 0:
                rho += abs(dk[j]) * step * w.rad[i, j]
        w.rho[i] = rho
        ok = w.lb[i] - rho >= thr and w.wall[i] - rho >= wthr
        w.safe[i] = ok
        if not ok:
            all_safe = False
    if all_safe:
        pairs_safe = True
        for j in range(1, n):
            if dk[j] == 0:
                continue
            for a in range(j):
                for b in range(max(j, a + 2), n):
                    ex = cen_a[a, 0] - cen_a[b, 0]
                    ey = cen_a[a, 1] - cen_a[b, 1]
                    lim = 2.0 * rc + w.rho[a] + w.rho[b]
                    if ex * ex + ey * ey < lim * lim:
                        pairs_safe = False
                        break
                if not pairs_safe:
                    break
            if not pairs_safe:
                break
        if pairs_safe:
            return True
    c0 = w.c0
    for i in range(n):
        for v in range(4):
            c0[i, v, 0] = corners_a[i, v, 0] + dx
            c0[i, v, 1] = corners_a[i, v, 1] + dy
    if dx != 0.0 or dy != 0.0:
        for i in range(n):
            if w.safe[i]:
                continue
            for v in range(4):
                pts[v, 0] = corners_a[i, v, 0]
                pts[v, 1] = corners_a[i, v, 1]
                pts[4 + v, 0] = c0[i, v, 0]
                pts[4 + v, 1] = c0[i, v, 1]
            if not _wall_clear(geo, pts, 8):
                return False
            fv, d = _field_near(field, hf, cen_a[i, 0] + 0.5 * dx, cen_a[i, 1] + 0.5 * dy)
            if fv - d - geo.fp[F_RCIRC] - 0.5 * math.sqrt(dx * dx + dy * dy) >= geo.fp[F_OBS_THR]:
                continue
            if not _poly_obstacles_clear(geo, pts, 8, False, hull):
                return False
    m = w.m
    for i in range(n):
        m[i] = ma[i]
    c1 = w.c1
    h0 = w.h0
    h1 = w.h1
    have_h0 = False
    L = geo.fp[F_SIDE]
    for j in range(n):
        s = dk[j]
        if s == 0:
            continue
        if j > 0 and not have_h0:
            fk(geo, xb, yb, m, c1, h0)  # hinge points of the current configuration
            have_h0 = True
        if j == 0:
            ccx = xb
            ccy = yb
        else:
            ccx = h0[j, 0]
            ccy = h0[j, 1]
        for i in range(j, n):
            m[i] = (m[i] + s) % T
        fk(geo, xb, yb, m, c1, h1)
        scale = geo.apex_scale[abs(s)]
        for i in range(j, n):
            for v in range(4):
                pts[v, 0] = c0[i, v, 0]
                pts[v, 1] = c0[i, v, 1]
                pts[4 + v, 0] = c1[i, v, 0]
                pts[4 + v, 1] = c1[i, v, 1]
                pts[8 + v, 0] = ccx + (0.5 * (c0[i, v, 0] + c1[i, v, 0]) - ccx) * scale
                pts[8 + v, 1] = ccy + (0.5 * (c0[i, v, 1] + c1[i, v, 1]) - ccy) * scale
            # bounding disc of the 12 points (before hull_clear reorders them)
            bx = 0.0
            by = 0.0
            for v in range(12):
                bx += pts[v, 0]
                by += pts[v, 1]
            bx /= 12.0
            by /= 12.0
            r2 = 0.0
            for v in range(12):
                ex = pts[v, 0] - bx
                ey = pts[v, 1] - by
                r2 = max(r2, ex * ex + ey * ey)
            rb = math.sqrt(r2)
            if not w.safe[i] and not hull_clear(geo, pts, 12, hull):
                return False
            hk = -1
            for a in range(0, j):
                if i <= a + 1:
                    continue
                ex = cen_a[a, 0] - cen_a[i, 0]
                ey = cen_a[a, 1] - cen_a[i, 1]
                lim = 2.0 * rc + w.rho[a] + w.rho[i]
                if ex * ex + ey * ey >= lim * lim:
                    continue
                ax = 0.25 * (c0[a, 0, 0] + c0[a, 1, 0] + c0[a, 2, 0] + c0[a, 3, 0])
                ay = 0.25 * (c0[a, 0, 1] + c0[a, 1, 1] + c0[a, 2, 1] + c0[a, 3, 1])
                ex = ax - bx
                ey = ay - by
                if ex * ex + ey * ey >= (rc + rb) * (rc + rb):
                    continue
                if hk < 0:
                    # rebuild the 12 points (hull_clear may have sorted them) and their hull
                    for v in range(4):
                        pts[v, 0] = c0[i, v, 0]
                        pts[v, 1] = c0[i, v, 1]
                        pts[4 + v, 0] = c1[i, v, 0]
                        pts[4 + v, 1] = c1[i, v, 1]
                        pts[8 + v, 0] = ccx + (0.5 * (c0[i, v, 0] + c1[i, v, 0]) - ccx) * scale
                        pts[8 + v, 1] = ccy + (0.5 * (c0[i, v, 1] + c1[i, v, 1]) - ccy) * scale
                    hk = convex_hull(pts, 12, hull)
                if hull_meets_inset_square(hull, hk, c0[a], L):
                    return False
        # the configuration after this phase becomes the next phase's start
        for i in range(n):
            for v in range(4):
                c0[i, v, 0] = c1[i, v, 0]
                c0[i, v, 1] = c1[i, v, 1]
            h0[i, 0] = h1[i, 0]
            h0[i, 1] = h1[i, 1]
        have_h0 = True
    return True


# -- batch entry points (for tests and tools) -------------------------------------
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
