"""Compiled geometric primitives of the fast validity tests: distances, convex hulls, overlaps.

Small inlined kernels on points, segments and convex polygons, used by
:mod:`drina.world.fast_validity` (see :mod:`drina.world.fast_geometry` for
the guarantees they serve).
"""

from __future__ import annotations

import math

import numpy as np

from drina.compiled import kernel
from drina.world.collision import EPS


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
