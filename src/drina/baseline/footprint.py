"""Where on the map a manoeuvre fits: its footprint tested at every grid position at once.

A manoeuvre's footprint is a set of convex pieces ``P_j`` (relative to the
reference point).  Made at position ``p`` it is free when every ``p + P_j``
keeps the inflation from the walls and from every raw obstacle ``O``:

    dist(p + P_j, O) >= inflation   <=>   dist(p, O (+) (-P_j)) >= inflation

with ``(+)`` the Minkowski sum.  For a convex ``P`` and a polygon ``O``, ``O
(+) (-P)`` is the union of the convex hulls ``e (+) (-P)`` over the edges ``e``
of ``O``'s rings, together with ``O`` itself for the case that the footprint
lies inside ``O`` without meeting an edge (the footprint always contains the
reference point).  So the union of those hulls, prepared once, answers the
question for all grid positions with one vectorised distance test, exactly,
with the same tolerance as :class:`~drina.world.collision.CollisionChecker`.  The walls
need only the footprint's bounding box.
"""

from __future__ import annotations

import numpy as np
import shapely
from numpy.typing import NDArray

from drina.world.collision import EPS
from drina.world.map import Map


def obstacle_parts(world: Map) -> list[NDArray[np.float64]]:
    """The raw obstacles as point sets whose hulls' Minkowski sums cover theirs, grouped by size.

    A convex obstacle is one set (its vertices): ``O (+) (-P)`` is then just
    the hull of the differences.  Any other obstacle gives one set per edge of
    each of its rings.  Each array has shape ``(k, v, 2)``.
    """
    groups: dict[int, list[NDArray[np.float64]]] = {}
    for poly in world.obstacles:
        if not poly.interiors and poly.convex_hull.area <= poly.area * (1 + 1e-12):
            c = np.asarray(poly.exterior.coords, dtype=float)[:-1, :2]
            groups.setdefault(len(c), []).append(c)
            continue
        for ring in (poly.exterior, *poly.interiors):
            c = np.asarray(ring.coords, dtype=float)[:, :2]
            groups.setdefault(2, []).extend(np.stack((c[:-1], c[1:]), axis=1))
    return [np.stack(v) for _, v in sorted(groups.items())]


def footprint_free(
    world: Map,
    parts: list[NDArray[np.float64]],
    pieces: NDArray[np.float64],
    px: NDArray[np.float64],
    py: NDArray[np.float64],
    points: NDArray[np.object_] | None = None,
) -> NDArray[np.bool_]:
    """Whether the footprint ``pieces`` (shape ``(m, k, 2)``) is free at each position ``(px[i], py[i])``.

    ``points`` may hold the positions as shapely points already (it saves making them again).
    """
    px = np.asarray(px, dtype=float)
    py = np.asarray(py, dtype=float)
    ok = np.ones(px.shape, dtype=bool)
    if px.size == 0:
        return ok
    infl = world.inflation
    flat = pieces.reshape(-1, 2)
    lo, hi = flat.min(axis=0), flat.max(axis=0)
    ok &= (px + lo[0] >= infl - EPS) & (px + hi[0] <= world.width - infl + EPS)
    ok &= (py + lo[1] >= infl - EPS) & (py + hi[1] <= world.height - infl + EPS)
    idx = np.flatnonzero(ok)
    if not len(world.obstacles) or not idx.size:
        return ok
    # only obstacle parts that some footprint at some remaining position can come within the inflation of
    reach_lo = np.array([px[idx].min(), py[idx].min()]) + lo - infl - EPS
    reach_hi = np.array([px[idx].max(), py[idx].max()]) + hi + infl + EPS
    # O (+) (-P) for every part O and piece P: the hull of the part's points minus the piece's points
    hulls = [np.asarray(world.obstacles, dtype=object)]
    for group in parts:
        near = np.all((group.max(axis=1) >= reach_lo) & (group.min(axis=1) <= reach_hi), axis=1)
        group = group[near]
        v, k = group.shape[1], pieces.shape[1]
        chunk = max(1, 200_000 // max(1, pieces.shape[0] * k * v))
        for a in range(0, len(group), chunk):
            diff = group[a:a + chunk, None, :, None, :] - pieces[None, :, None, :, :]  # (e, m, v, k, 2)
            hulls.append(shapely.convex_hull(shapely.multipoints(diff.reshape(-1, v * k, 2))))
    blocked = shapely.union_all(np.concatenate(hulls))
    shapely.prepare(blocked)
    if infl > EPS:
        pts = shapely.points(px[idx], py[idx]) if points is None else points[idx]
        bad = shapely.dwithin(blocked, pts, infl - EPS)
    else:  # touching is allowed, overlapping is not: the reference must not lie inside the sum
        bad = shapely.contains_xy(blocked, px[idx], py[idx])
    ok[idx[bad]] = False
    return ok
