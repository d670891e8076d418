"""The fast engine's heuristics, compiled: per-module distance fields, the angle term, the second queue's."""

from __future__ import annotations

import math

import numpy as np

from drina.compiled import kernel
from drina.search.fast_layout import H_MODULES, H_PAPER


# -- heuristics -------------------------------------------------------------------
@kernel(inline=True)
def _bilinear(a, b, c, d, tx, ty, res):  # noqa: ANN001, ANN201
    """The bilinear blend of a cell's corner values a (i, j), b (i+1, j), c (i, j+1), d (i+1, j+1) at (tx, ty).

    A corner that is inf (unreachable) is bridged instead: the best finite
    corner plus its Euclidean distance.  (Values, not the field: an inlined
    function that takes an array and reads it in a branch has the array's
    reference count updated, atomically, on every call.)
    """
    if a < math.inf and b < math.inf and c < math.inf and d < math.inf:
        return (a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty
    best = math.inf
    for di in range(2):
        for dj in range(2):
            v = a if di == 0 and dj == 0 else (b if dj == 0 else (c if di == 0 else d))
            if v < math.inf:
                ex = tx - di
                ey = ty - dj
                v += math.sqrt(ex * ex + ey * ey) * res
                if v < best:
                    best = v
    return best


@kernel
def angle_term(goal, coef, comps, T):  # noqa: ANN001, ANN201
    """The heuristics' angle term: ``coef * (|dk1| the short way + sum |dk_i|)``."""
    d = abs(comps[2] - goal[2])
    if T - d < d:
        d = T - d
    ang = float(d)
    for t in range(3, len(comps)):
        ang += abs(comps[t] - goal[t])
    return ang * coef


@kernel(inline=True)
def module_values(mfields, frame, cen, vals):  # noqa: ANN001, ANN201
    """Each module centre's field distance to its goal centre into ``vals``; returns their sum (inf if one is inf).

    ``mfields`` and ``frame`` are the spec's.  It
    runs for every new state, so it is inlined (at numba's level) and takes
    arrays, not the spec (a call that passes the spec costs two atomic
    reference count updates per array in it; see docs/engines.md).  The
    fields' grid is the frame's ``fx0``, ``fy0``, ``fres``.
    """
    res = frame.fres
    nx = mfields.shape[1]
    ny = mfields.shape[2]
    s = 0.0
    for i in range(cen.shape[0]):
        gx = (cen[i, 0] - frame.fx0) / res
        gy = (cen[i, 1] - frame.fy0) / res
        ci = min(max(int(math.floor(gx)), 0), nx - 2)
        cj = min(max(int(math.floor(gy)), 0), ny - 2)
        v = _bilinear(mfields[i, ci, cj], mfields[i, ci + 1, cj], mfields[i, ci, cj + 1], mfields[i, ci + 1, cj + 1],
                      gx - ci, gy - cj, res)
        vals[i] = v
        s += v
    return s


# (The functions that run for every new state take the arrays they read, not the spec: a function
# that takes a tuple updates the reference count of every array in it, atomically, on every call.)
@kernel
def heuristic_of(hkind, field4, lo, goal, coef, comps, msum, T):  # noqa: ANN001, ANN201
    """h of a state from its lattice components and its module sum (unused by the paper heuristic).

    The search loop writes this out instead of calling it: called there
    (inlined or not), its arrays' reference counts are updated for every new
    state (the optimised IR, checked twice).
    """
    h = msum
    if hkind == H_PAPER:
        h = field4[comps[0] - lo[0], comps[1] - lo[1]]
    return h + angle_term(goal, coef, comps, T)


@kernel
def shape_heuristic_of(shape_k, frame, comps, vals, msum):  # noqa: ANN001, ANN201
    """The second queue's h: the module sum plus the distance of the hinge angles to the straight shape.

    With ``align_weight > 0`` it adds a penalty for neighbours whose distances
    to go differ by less than a side: a chain that lies along its way has
    neighbours one side apart.
    """
    d = 0.0
    for t in range(3, len(comps)):
        d += abs(comps[t] - shape_k[t - 3])
    side = frame.side
    pen = 0.0
    for i in range(1, len(vals)):
        gap = side - abs(vals[i] - vals[i - 1])
        if gap > 0.0:
            pen += gap
    # (the penalty is summed also when its weight is 0: reading vals in one branch only would cost
    # reference count updates on every call)
    return msum + frame.shape_coef * d + frame.align * pen


@kernel
def heuristic(spec, comps, cen, T):  # noqa: ANN001, ANN201
    """h of a state (its lattice components and module centres), unweighted; inf when hopeless."""
    vals = np.empty(cen.shape[0])
    msum = module_values(spec.mfields, spec.frame, cen, vals) if spec.hkind == H_MODULES else 0.0
    return heuristic_of(spec.hkind, spec.field4, spec.lo, spec.goal, spec.frame.angle_coef, comps, msum, T)


@kernel
def shape_heuristic(spec, comps, cen):  # noqa: ANN001, ANN201
    """:func:`shape_heuristic_of` from the module centres."""
    vals = np.empty(cen.shape[0])
    msum = module_values(spec.mfields, spec.frame, cen, vals)
    return shape_heuristic_of(spec.shape_k, spec.frame, comps, vals, msum)
