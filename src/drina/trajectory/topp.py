"""The two passes of time-optimal path parametrisation by reachability analysis, compiled (see timing.py).

On grid interval ``j`` (``sigma`` from ``j delta`` to ``(j + 1) delta``)
with ``x`` at its start and a constant ``u``, every bound has the form
``|a u + b x| <= L`` with 2-vectors ``a``, ``b`` (a hinge's second component
is 0).  For a given ``x`` that is ``|a|^2 u^2 + 2 (a.b) x u + |b|^2 x^2 <=
L^2``: with ``D = L^2 |a|^2 - (a x b)^2 x^2`` (Lagrange's identity), ``u``
lies between ``(-(a.b) x -+ sqrt(D)) / |a|^2``, and no ``u`` does if
``D < 0``.  The bounds are convex in ``(x, u)``, so the ``x`` from which the
next grid point's reachable set can be hit form an interval ``[0, K]``:
bisection finds ``K``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from drina.compiled import kernel

_BISECTIONS = 60


@kernel
def _range(a: NDArray, b: NDArray, lim: NDArray, x: float) -> tuple[float, float]:
    """The interval of ``u`` that keeps every bound at ``x`` (``lo > hi`` when there is none)."""
    lo, hi = -math.inf, math.inf
    for m in range(a.shape[0]):
        ax, ay, bx, by = a[m, 0], a[m, 1], b[m, 0], b[m, 1]
        aa = ax * ax + ay * ay
        if aa < 1e-24:
            if math.sqrt(bx * bx + by * by) * x > lim[m]:
                return math.inf, -math.inf
            continue
        ab = ax * bx + ay * by
        cr = ax * by - ay * bx
        d = lim[m] * lim[m] * aa - cr * cr * x * x
        if d < 0.0:
            return math.inf, -math.inf
        sq = math.sqrt(d)
        lo = max(lo, (-ab * x - sq) / aa)
        hi = min(hi, (-ab * x + sq) / aa)
    return lo, hi


@kernel
def _reaches(a: NDArray, b: NDArray, lim: NDArray, x: float, delta: float, target: float) -> bool:
    """Whether some ``u`` within the bounds at ``x`` leads to ``x + 2 delta u`` in ``[0, target]``."""
    lo, hi = _range(a, b, lim, x)
    lo = max(lo, -x / (2.0 * delta))
    hi = min(hi, (target - x) / (2.0 * delta))
    return lo <= hi + 1e-12 * (1.0 + abs(hi))


@kernel
def passes(a: NDArray, b: NDArray, lim: NDArray, cap: NDArray, delta: float) -> NDArray:
    """The fastest ``x`` at every grid point: ``a``, ``b`` ``(J, M, 2)``, ``lim`` ``(M,)``, ``cap`` ``(J + 1,)``."""
    count = a.shape[0]
    reach = np.empty(count + 1)
    reach[count] = cap[count]
    for j in range(count - 1, -1, -1):  # backward: the largest x from which the rest can be driven
        top = min(cap[j], 1e12)
        if _reaches(a[j], b[j], lim, top, delta, reach[j + 1]):
            reach[j] = top
            continue
        low, high = 0.0, top
        for _ in range(_BISECTIONS):
            mid = (low + high) / 2.0
            if _reaches(a[j], b[j], lim, mid, delta, reach[j + 1]):
                low = mid
            else:
                high = mid
        reach[j] = low
    x = np.zeros(count + 1)
    for j in range(count):  # forward: as fast as the bounds and the reachable set allow
        lo, hi = _range(a[j], b[j], lim, x[j])
        u = min(hi, (reach[j + 1] - x[j]) / (2.0 * delta))
        x[j + 1] = min(max(x[j] + 2.0 * delta * u, 0.0), reach[j + 1])
    return x
