"""The heuristic's distance fields, computed in steps that a deadline can stop.

:func:`distance_field` is a Dijkstra over the grid (the tests compare it with
their reference, ``tests/search/reference_dijkstra.py``: the same cells, the same order of settling, the same
distances) run in
turns of :data:`POPS_PER_TURN` settled cells, with the deadline checked
between turns: on a 20 m x 20 m map at 1 cm a field takes over a second, and
a time limit must hold within half of one.  (Its kernels live apart from
``fast_kernels`` so that the search's compiled code stays cached.)
"""

from __future__ import annotations

import math
import time

import numpy as np
from numpy.typing import NDArray

from drina.compiled import kernel

#: Cells settled between two looks at the clock (about 0.05 to 0.1 s on the development machine).
POPS_PER_TURN = 1 << 18


class FieldTimeout(Exception):
    """The deadline passed while a field was being made."""


def distance_field(free: NDArray[np.bool_], seeds_i: NDArray[np.int64], seeds_j: NDArray[np.int64],
                   seeds_d: NDArray[np.float64], res: float, neighbourhood: int,
                   deadline: float | None = None, *, probe: tuple[int, int] | None = None,
                   reach: tuple[float, float] = (1.5, 100.0), slow: NDArray[np.bool_] | None = None,
                   slow_factor: float = 1.0) -> tuple[NDArray[np.float64], float]:
    """Shortest path lengths over ``free`` cells from the seeds, as ``grid_dijkstra``; FieldTimeout past ``deadline``.

    Returns the field and the distance up to which it is exact (inf: all of it).
    A move into a ``slow`` cell costs ``slow_factor`` times its length (the
    paths avoid such cells where a way round is shorter; none is lost).
    With ``probe`` (a cell), the field stops once every cell nearer than
    ``a * d(probe) + b`` (``reach = (a, b)``, map units) is settled; every
    free cell beyond gets that bound, a lower bound of its distance (cells
    not yet settled are at least as far as the queue's head); the probe is
    looked at between turns, so up to a turn more is settled.  A probe that
    is never reached leaves the field whole.
    """
    if slow is None:
        slow, slow_factor = free, 1.0  # every move at its length (times 1.0: the same distances)
    ok, dist, off, via1, via2, cost, hd, hc, size = _setup(free, slow, np.asarray(seeds_i, dtype=np.int64),
                                                           np.asarray(seeds_j, dtype=np.int64),
                                                           np.asarray(seeds_d, dtype=np.float64), float(res),
                                                           int(neighbourhood))
    nx, ny = free.shape
    limit = math.inf
    at = None if probe is None else (probe[0] + 2) * (ny + 4) + probe[1] + 2
    while size > 0:
        if deadline is not None and time.perf_counter() >= deadline:
            raise FieldTimeout
        size = _settle(ok, dist, off, via1, via2, cost, hd, hc, size, POPS_PER_TURN, limit, float(slow_factor))
        if at is not None and limit == math.inf and size > 0 and dist[at] <= hd[0]:  # the probe is settled
            limit = reach[0] * float(dist[at]) + reach[1]
        if size > 0 and hd[0] > limit:
            break
        if size + len(off) > len(hd):
            hd = np.concatenate((hd, np.zeros(len(hd))))
            hc = np.concatenate((hc, np.zeros(len(hc), dtype=np.int64)))
    out = _crop(dist, nx, ny, 2, ny + 4)
    if size == 0:
        return out, math.inf
    out[free & (out > limit)] = limit
    return out, limit


@kernel
def _setup(free, slow, seeds_i, seeds_j, seeds_d, res, neighbourhood):  # noqa: ANN001, ANN202
    """grid_dijkstra's padded grid (0 blocked, 1 free, 2 free and slow), moves and queue, with the seeds pushed."""
    nx, ny = free.shape
    P = 2
    W = ny + 2 * P
    NP = (nx + 2 * P) * W
    ok = np.zeros(NP, dtype=np.uint8)
    for i in range(nx):
        base = (i + P) * W + P
        for j in range(ny):
            if free[i, j]:
                ok[base + j] = 2 if slow[i, j] else 1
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
            ha = di[t] // 2 if abs(di[t]) == 2 else 0
            hb = dj[t] // 2 if abs(dj[t]) == 2 else 0
            via1[t] = ha * W + hb
            via2[t] = (di[t] - ha) * W + (dj[t] - hb)
    cap = max(1024, 2 * (len(seeds_i) + k))
    hd = np.zeros(cap)
    hc = np.zeros(cap, dtype=np.int64)
    size = 0
    for s in range(len(seeds_i)):
        i, j = seeds_i[s], seeds_j[s]
        if 0 <= i < nx and 0 <= j < ny and free[i, j]:
            c = (i + P) * W + j + P
            if seeds_d[s] < dist[c]:
                dist[c] = seeds_d[s]
                size = _dpush(hd, hc, size, seeds_d[s], c)
    return ok, dist, off, via1, via2, cost, hd, hc, size


@kernel
def _settle(ok, dist, off, via1, via2, cost, hd, hc, size, max_pops, limit, slow_factor):  # noqa: ANN001, ANN202
    """Settle cells until the queue is empty (0), might overflow, ``max_pops`` were taken, or its head lies
    beyond ``limit`` (its size).  A move into a slow cell (2) costs ``slow_factor`` times its length."""
    k = len(off)
    cap = len(hd)
    pops = 0
    while size > 0:
        if size + k > cap or pops >= max_pops or hd[0] > limit:
            return size
        d = hd[0]
        c = hc[0]
        size = _dpop(hd, hc, size)
        pops += 1
        if d > dist[c]:
            continue
        for t in range(k):
            a = c + off[t]
            if not ok[a]:
                continue
            if t >= 8 and (not ok[c + via1[t]] or not ok[c + via2[t]]):
                continue
            nd = d + (cost[t] * slow_factor if ok[a] == 2 else cost[t])
            if nd < dist[a]:
                dist[a] = nd
                size = _dpush(hd, hc, size, nd, a)
    return 0


@kernel
def _crop(dist, nx, ny, P, W):  # noqa: ANN001, ANN202
    out = np.empty((nx, ny))
    for i in range(nx):
        base = (i + P) * W + P
        for j in range(ny):
            out[i, j] = dist[base + j]
    return out


@kernel(inline=True)
def _dpush(hd, hc, size, d, c):  # noqa: ANN001, ANN202
    i = size
    while i > 0:
        p = (i - 1) >> 1
        if d < hd[p]:
            hd[i] = hd[p]
            hc[i] = hc[p]
            i = p
        else:
            break
    hd[i] = d
    hc[i] = c
    return size + 1


@kernel(inline=True)
def _dpop(hd, hc, size):  # noqa: ANN001, ANN202
    size -= 1
    d = hd[size]
    c = hc[size]
    i = 0
    while True:
        ch = 2 * i + 1
        if ch >= size:
            break
        if ch + 1 < size and hd[ch + 1] < hd[ch]:
            ch += 1
        if hd[ch] < d:
            hd[i] = hd[ch]
            hc[i] = hc[ch]
            i = ch
        else:
            break
    # (also when the heap is now empty: the slot is past its end)
    hd[i] = d
    hc[i] = c
    return size
