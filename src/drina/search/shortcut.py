"""Shortcutting a lattice path: replace stretches of it by straighter lattice paths that cost less.

A weighted search returns a path that is valid but wiggles: a hinge turns
one way and back, the robot side-steps and returns.  :func:`shortcut_path`
tries, for each state ``i`` and each later state ``j`` (at most ``max_span``
steps on), the most direct lattice path from ``i`` to ``j``: every hinge
turns monotonically, spread evenly over the steps, and module 1 moves on a
staircase that interleaves its x and y cells evenly.  Each of its steps is
one of the paper's moves (one cell along one axis or none, each hinge by at
most one angle step), so the result is still a path of the paper's lattice.
A replacement is kept only when it is cheaper under the search's cost model
and every one of its states and steps passes the same compiled tests as the
search's (:mod:`drina.world.fast_geometry`).  Start and end never change.

The direct path from ``i`` to ``j`` has ``S = max(|dx| + |dy|, max_t |dk_t|)``
steps, never more than the ``j - i`` steps it replaces, so a path only gets
shorter.  For a path of the ``diagonal`` successor set (``diagonal=True``)
module 1 moves on a straight line instead, one cell along x and one along y
per step at most, and ``S = max(|dx|, |dy|, max_t |dk_t|)``.

Partial shortcuts (Geraerts and Overmars' "partial shortcut", on the
lattice) come second, once the direct ones find nothing more: over at most
``PARTIAL_SPAN`` steps, only some dimensions are made direct (the position;
all angles; or one angle) while the others keep their values state by
state.  This straightens, say, a hinge that turns one way and back while the
robot rounds a corner, where the direct path would cut the corner through a
wall; it also re-times moves so that the modules travel less.  It costs two
to three times as much as the direct phase, so the fast engine runs it in
its anytime mode (``partial=True``), where time is set aside for it.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from drina.compiled import kernel
from drina.search.fast_kernels import COST_TRAVEL
from drina.search.fast_pose import travel
from drina.world.fast_geometry import I_N, I_T, cumulative, fk, fk_centres
from drina.world.fast_validity import centres_of, parent_bounds, state_clear, step_clear

#: Partial shortcuts (some dimensions made direct, the others kept) are tried over at most this many steps.
PARTIAL_SPAN = 10


@kernel(inline=True)
def _share(dk, s, S):  # noqa: ANN001, ANN202
    """round(dk * s / S), half away from zero: for s = 0..S consecutive values differ by at most one (S >= |dk|)."""
    if dk >= 0:
        return (2 * dk * s + S) // (2 * S)
    return -((2 * -dk * s + S) // (2 * S))


@kernel(inline=True)
def _linear_steps(a, b, diagonal):  # noqa: ANN001, ANN202
    """The fewest steps that move module 1 from a's cell to b's: |dx| + |dy|, or max(|dx|, |dy|) with diagonals."""
    ax = abs(b[0] - a[0])
    ay = abs(b[1] - a[1])
    return max(ax, ay) if diagonal else ax + ay


@kernel
def _direct(a, b, T, out, diagonal):  # noqa: ANN001, ANN202
    """The direct lattice path from a to b into out[0..S]; returns S (0 when a == b)."""
    d = len(a)
    S = _linear_steps(a, b, diagonal)
    for t in range(2, d):
        dk = b[t] - a[t]
        if t == 2:
            dk = (dk + T // 2) % T - T // 2
        if abs(dk) > S:
            S = abs(dk)
    for t in range(d):
        out[0, t] = a[t]
    if S == 0:
        return 0
    _interpolate(a, b, T, S, out, 0, d, diagonal)
    return S


@kernel
def _interpolate(a, b, T, S, out, lo, hi, diagonal):  # noqa: ANN001, ANN202
    """Fill dimensions lo..hi-1 of out[1..S] with the direct moves from a to b over S steps.

    Position (dimensions 0 and 1, both or neither): a staircase whose cells are
    ceil-spread over the steps, alternating the axis that lags its share (at
    most one cell per step, so ``S >= |dx| + |dy|`` is required); with
    ``diagonal``, x and y each as a hinge (one cell of each per step at most,
    ``S >= max(|dx|, |dy|)``).  Hinges: ``round(dk * s / S)``, so each turns at
    most one angle step per step (``S >= |dk|``).  The other dimensions of out
    are left as they are.
    """
    if lo == 0 and diagonal:
        for t in range(2):
            for s in range(1, S + 1):
                out[s, t] = a[t] + _share(b[t] - a[t], s, S)
        lo = 2
    if lo == 0:
        dx = b[0] - a[0]
        dy = b[1] - a[1]
        nx = abs(dx)
        ny = abs(dy)
        nlin = nx + ny
        sx = 1 if dx > 0 else -1
        sy = 1 if dy > 0 else -1
        ex = 0
        ey = 0
        done = 0
        for s in range(1, S + 1):
            out[s, 0] = out[s - 1, 0]  # out[0] is a
            out[s, 1] = out[s - 1, 1]
            want = (nlin * s + S - 1) // S
            if done < want:
                if ey >= ny or (ex < nx and ex * ny <= ey * nx):
                    out[s, 0] += sx
                    ex += 1
                else:
                    out[s, 1] += sy
                    ey += 1
                done += 1
        lo = 2
    for t in range(lo, hi):
        dk = b[t] - a[t]
        if t == 2:
            dk = (dk + T // 2) % T - T // 2
        for s in range(1, S + 1):
            val = a[t] + _share(dk, s, S)
            if t == 2:
                val = val % T
            out[s, t] = val


@kernel
def _partial(P, i, j, T, lo, hi, out, diagonal):  # noqa: ANN001, ANN202
    """P[i..j] with only dimensions lo..hi-1 made direct, into out[0..S']; returns S' (0: not possible).

    The other dimensions keep their values state by state, so every step is
    still one paper move.  Steps that no longer move are dropped.
    """
    d = P.shape[1]
    S = j - i
    for s in range(S + 1):
        for t in range(d):
            out[s, t] = P[i + s, t]
    if lo == 0 and _linear_steps(P[i], P[j], diagonal) > S:
        return 0
    _interpolate(P[i], P[j], T, S, out, lo, hi, diagonal)
    # drop null steps
    k = 0
    for s in range(1, S + 1):
        same = True
        for t in range(d):
            if out[s, t] != out[k, t]:
                same = False
                break
        if not same:
            k += 1
            if k != s:
                for t in range(d):
                    out[k, t] = out[s, t]
    return k


@kernel
def _paper_step(P, s0, s1, T, res, ang_cost):  # noqa: ANN001, ANN202
    """The paper's cost (equation (6)) of the step from state s0 to s1 (rows of ``P``)."""
    c = res * (abs(P[s1, 0] - P[s0, 0]) + abs(P[s1, 1] - P[s0, 1]))
    for t in range(2, P.shape[1]):
        dk = P[s1, t] - P[s0, t]
        if t == 2:
            dk = (dk + T // 2) % T - T // 2
        c += ang_cost * abs(dk)
    return c


@kernel(inline=True)
def _step_cost(ckind, cen, P, s0, s1, T, res, ang_cost):  # noqa: ANN001, ANN202
    """The cost of the step from state s0 to s1 under the search's cost model.

    Rows and indices, not views of them, and one function per cost model, each
    reading its array on every path: making a view, or reading an array in
    one branch only, costs atomic reference count updates on every call.
    """
    return travel(cen[s0], cen[s1]) if ckind == COST_TRAVEL else _paper_step(P, s0, s1, T, res, ang_cost)


@kernel
def _direct_valid(geo, w, cand, S, ox, oy, res, corners, hinges, cen, m, dk):  # noqa: ANN001, ANN202
    """Every state after the first and every step of cand[0..S] passes the compiled tests."""
    n = geo.ip[I_N]
    T = geo.ip[I_T]
    # states first (cheaper, and most rejections), in bisection order: an obstacle that the
    # direct path cuts through is usually met half-way, not at its ends
    step = 1
    while step < S:
        step *= 2
    first = True
    while step >= 1:
        for s in range(step, S, step):
            if not first and (s // step) % 2 == 0:
                continue  # tested at a coarser level
            cumulative(geo, cand[s], m)
            fk(geo, ox + cand[s, 0] * res, oy + cand[s, 1] * res, m, corners, hinges)
            centres_of(corners, cen)
            if not state_clear(geo, corners, cen):
                return False
        first = False
        step //= 2
    for s in range(S):
        cumulative(geo, cand[s], m)
        xa = ox + cand[s, 0] * res
        ya = oy + cand[s, 1] * res
        fk(geo, xa, ya, m, corners, hinges)
        centres_of(corners, cen)
        parent_bounds(geo, w, corners, cen, hinges)
        for i in range(n):
            v = cand[s + 1, 2 + i] - cand[s, 2 + i]
            if i == 0:
                v = (v + T // 2) % T - T // 2
            dk[i] = v
        if not step_clear(geo, w, xa, ya, m, corners, cen, ox + cand[s + 1, 0] * res, oy + cand[s + 1, 1] * res, dk):
            return False
    return True


@kernel
def shortcut_path(geo, w, path, mark, ox, oy, res, ckind, ang_cost, max_span, max_tries, partial,  # noqa: ANN001, ANN201
                  diagonal):
    """One pass of shortcutting over ``path`` (rows ``ix, iy, k1..kn``, k1 in [0, T)).

    Only stretches that contain a state with ``mark`` set are tried (all of
    them in a first pass; in later passes, those near the last pass's
    changes).  Returns (path, marks of the states this pass changed,
    improved).  ``ox, oy``: the position of cell (0, 0); ``ang_cost``: the
    paper cost of one angle step (L * step in radians); ``max_tries``: a cap
    on the candidate replacements evaluated in this pass (each costs
    O(span * n)).
    """
    n = geo.ip[I_N]
    T = geo.ip[I_T]
    d = path.shape[1]
    P = path.copy()
    cnt = P.shape[0]
    M = mark.copy()
    out_mark = np.zeros(cnt, dtype=np.bool_)
    cen = np.zeros((cnt, n, 2))
    m = np.zeros(n, dtype=np.int64)
    for s in range(cnt):
        cumulative(geo, P[s], m)
        fk_centres(geo, ox + P[s, 0] * res, oy + P[s, 1] * res, m, cen[s])
    # prefix sums of the step costs
    pre = np.zeros(cnt)
    for s in range(1, cnt):
        pre[s] = pre[s - 1] + _step_cost(ckind, cen, P, s - 1, s, T, res, ang_cost)
    cand = np.zeros((max_span + 1, d), dtype=np.int64)
    ccen = np.zeros((max_span + 1, n, 2))
    corners = np.zeros((n, 4, 2))
    hinges = np.zeros((n, 2))
    scen = np.zeros((n, 2))
    dk = np.zeros(n, dtype=np.int64)
    improved = False
    tries = 0
    i = 0
    while i < cnt - 2 and tries < max_tries:
        hi = min(cnt - 1, i + max_span)
        live = False
        for s in range(i, hi + 1):
            if M[s]:
                live = True
                break
        if not live:
            i += 1
            continue
        found = False
        for j in range(hi, i + 1, -1):
            # the direct path first, then partial ones: only the position, only the angles, one angle
            for g in range(-1, d + 1):
                if g >= 0 and (not partial or g == 1 or j - i > PARTIAL_SPAN):
                    continue
                tries += 1
                if g == -1:
                    S = _direct(P[i], P[j], T, cand, diagonal)
                elif g == 0:
                    S = _partial(P, i, j, T, 0, 2, cand, diagonal)
                elif g == d:
                    S = _partial(P, i, j, T, 2, d, cand, diagonal)
                else:
                    S = _partial(P, i, j, T, g, g + 1, cand, diagonal)
                if S == 0 or S > j - i:
                    continue
                # a replacement must beat the stretch's cost by more than rounding
                old = pre[j] - pre[i]
                beat = old - 1e-9 * max(1.0, old)
                c = 0.0
                for s in range(S + 1):
                    cumulative(geo, cand[s], m)
                    fk_centres(geo, ox + cand[s, 0] * res, oy + cand[s, 1] * res, m, ccen[s])
                    if s > 0:
                        c += _step_cost(ckind, ccen, cand, s - 1, s, T, res, ang_cost)
                    if c >= beat:
                        break
                if c >= beat:
                    continue
                if not _direct_valid(geo, w, cand, S, ox, oy, res, corners, hinges, scen, m, dk):
                    continue
                found = True
                break
            if found:
                break
        if found:
            # splice: P[i..j] <- cand[0..S]
            shift = (j - i) - S
            for s in range(j, cnt):
                P[s - shift] = P[s]
                cen[s - shift] = cen[s]
                M[s - shift] = M[s]
                out_mark[s - shift] = out_mark[s]
            for s in range(1, S):
                P[i + s] = cand[s]
                cen[i + s] = ccen[s]
            for s in range(S + 1):
                out_mark[i + s] = True
            cnt -= shift
            for s in range(i + 1, cnt):
                pre[s] = pre[s - 1] + _step_cost(ckind, cen, P, s - 1, s, T, res, ang_cost)
            improved = True
        i += 1
    return P[:cnt].copy(), out_mark[:cnt].copy(), improved


def shortcut(geo: object, work: object, path: NDArray[np.int64], origin: tuple[float, float], resolution: float,
             cost_kind: int, angle_cost: float, *, max_span: int = 20, max_passes: int = 8,
             max_tries: int = 200_000, deadline: float = math.inf,
             partial: bool = True, diagonal: bool = False) -> tuple[NDArray[np.int64], int]:
    """Shortcut ``path`` (rows ``ix, iy, k1..kn``) in passes until one finds nothing, or the limits; (path, passes).

    Direct replacements over at most ``max_span`` steps first; then, with
    ``partial``, partial ones (see the module's description).  ``max_passes``
    bounds each phase, ``max_tries`` the candidates of one pass, ``deadline``
    (a ``time.perf_counter`` value) the whole.
    """
    import time

    out = np.ascontiguousarray(path, dtype=np.int64)
    passes = 0
    for phase in (False, True) if partial else (False,):
        # direct replacements first (cheap, and they shorten the path), then partial ones on what is left
        mark = np.ones(len(out), dtype=np.bool_)
        rounds = 0
        while rounds < max_passes and time.perf_counter() < deadline and len(out) > 2:
            out, mark, improved = shortcut_path(geo, work, out, mark, float(origin[0]), float(origin[1]),
                                                float(resolution), int(cost_kind), float(angle_cost), int(max_span),
                                                int(max_tries), phase, bool(diagonal))
            rounds += 1
            if not improved:
                break
        passes += rounds
    return out, passes
