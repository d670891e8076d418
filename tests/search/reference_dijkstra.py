"""The tests' reference for :func:`drina.search.fields.distance_field`: the engine's former one-pass grid Dijkstra.

It left the package when the fields came to be made in turns that a deadline
can stop; kept here, unchanged, as the independent answer they must equal.
"""

from __future__ import annotations

import math

import numpy as np

from drina.compiled import kernel
from drina.search.fields import _crop, _dpop, _dpush


@kernel
def grid_dijkstra(free, seeds_i, seeds_j, seeds_d, res, neighbourhood):  # noqa: ANN001, ANN201
    """Shortest path lengths over ``free`` cells from the seeds (map units).

    ``neighbourhood``: 4 (unit moves, each costing ``res``), 8 (plus diagonals)
    or 16 (plus knight moves, whose two cells crossed must be free).  The grid
    is padded by two blocked cells on every side and flattened, so that a
    neighbour is one offset away and needs no bounds test.
    """
    nx, ny = free.shape
    P = 2
    W = ny + 2 * P
    NP = (nx + 2 * P) * W
    ok = np.zeros(NP, dtype=np.bool_)
    for i in range(nx):
        base = (i + P) * W + P
        for j in range(ny):
            ok[base + j] = free[i, j]
    dist = np.full(NP, np.inf)
    di = np.array([1, -1, 0, 0, 1, 1, -1, -1, 1, 2, 2, 1, -1, -2, -2, -1])
    dj = np.array([0, 0, 1, -1, 1, -1, 1, -1, 2, 1, -1, -2, -2, -1, 1, 2])
    k = 4 if neighbourhood == 4 else (8 if neighbourhood == 8 else 16)
    off = np.zeros(k, dtype=np.int64)
    via1 = np.zeros(k, dtype=np.int64)
    via2 = np.zeros(k, dtype=np.int64)
    cost = np.zeros(k)
    for t in range(k):
        off[t] = di[t] * W + dj[t]
        cost[t] = res * math.sqrt(di[t] * di[t] + dj[t] * dj[t])
        if t >= 8:
            # a knight move crosses two cells: the half-step along its long axis, and the rest
            ha = di[t] // 2 if abs(di[t]) == 2 else 0
            hb = dj[t] // 2 if abs(dj[t]) == 2 else 0
            via1[t] = ha * W + hb
            via2[t] = (di[t] - ha) * W + (dj[t] - hb)
    cap = 1024
    hd = np.zeros(cap)
    hc = np.zeros(cap, dtype=np.int64)
    size = 0
    for s in range(len(seeds_i)):
        i, j = seeds_i[s], seeds_j[s]
        if 0 <= i < nx and 0 <= j < ny and free[i, j]:
            c = (i + P) * W + j + P
            if seeds_d[s] < dist[c]:
                dist[c] = seeds_d[s]
                if size >= cap:
                    cap *= 2
                    hd = np.concatenate((hd, np.zeros(cap - len(hd))))
                    hc = np.concatenate((hc, np.zeros(cap - len(hc), dtype=np.int64)))
                size = _dpush(hd, hc, size, seeds_d[s], c)
    # (the loop is a function of its own that returns when the queue may overflow, so that the queue's
    # arrays never change inside it: an array variable that a loop reassigns has its reference count
    # updated, atomically, at every use)
    while size > 0:
        size = _dijkstra_settle(ok, dist, off, via1, via2, cost, hd, hc, size)
        if size > 0:
            hd = np.concatenate((hd, np.zeros(len(hd))))
            hc = np.concatenate((hc, np.zeros(len(hc), dtype=np.int64)))
    return _crop(dist, nx, ny, P, W)


@kernel
def _dijkstra_settle(ok, dist, off, via1, via2, cost, hd, hc, size):  # noqa: ANN001, ANN202
    """grid_dijkstra's loop: settle cells until the queue is empty (returns 0) or might overflow (its size)."""
    k = len(off)
    cap = len(hd)
    while size > 0:
        if size + k > cap:
            return size
        d = hd[0]
        c = hc[0]
        size = _dpop(hd, hc, size)
        if d > dist[c]:
            continue
        for t in range(k):
            a = c + off[t]
            if not ok[a]:
                continue
            if t >= 8 and (not ok[c + via1[t]] or not ok[c + via2[t]]):
                continue
            nd = d + cost[t]
            if nd < dist[a]:
                dist[a] = nd
                size = _dpush(hd, hc, size, nd, a)
    return 0
