"""The C1 curve the trajectory follows through the smoothed path's points: a quadratic B-spline, clamped at stops.

The smoothed path is a dense polyline ``P_0 .. P_K`` in configuration space
(sub-steps of at most 0.5 cm and 2.5 degrees).  A robot driving a polyline
without stopping would change its velocity at once at every point: an
infinite acceleration, which no sampling rate would hide.  The trajectory
instead follows the curve with the points as control points, a parameter
``sigma`` in ``[0, K]`` (one unit per sub-step):

- around a point ``P_k`` that is not a stop, for ``sigma`` in
  ``[k - 1/2, k + 1/2]``, the quadratic Bezier from the midpoint of the
  sub-step before to the midpoint of the sub-step after, ``P_k`` its control
  point: with ``t = sigma - k + 1/2``, ``d_prev = P_k - P_{k-1}`` and
  ``d_next = P_{k+1} - P_k``,
  ``c = P_k - (1 - t)^2 d_prev / 2 + t^2 d_next / 2``,
  ``c' = (1 - t) d_prev + t d_next``, ``c'' = d_next - d_prev``;
- around a stop (the ends, waypoints, corners kept sharp), the two straight
  half sub-steps: the same formula with ``d_prev = d_next`` (that of the
  side), so the curve passes through the stop, where the robot rests.

``c'`` is continuous in ``sigma`` everywhere but at stops (where the speed
is 0), so the velocity is continuous and the acceleration bounded.  The curve
leaves the polyline by at most ``|d_next - d_prev| / 8`` at a point (a small
fraction of a millimetre on a smoothed path); :func:`curve_failures` checks
it with the exact checker at its timing grid, and a point where it fails is
made a stop (the curve then goes through it).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from drina.world.collision import CollisionChecker

#: Timing grid intervals per sub-step of the path.
GRID = 4


@dataclass
class Regions:
    """For each grid interval ``j`` (``sigma`` from ``j / GRID`` to ``(j + 1) / GRID``): its piece of the curve.

    ``vertex`` (the point ``k`` it is around), ``point`` (``P_k``), ``d_prev``
    and ``d_next``, shapes ``(J,)`` and ``(J, D)``.
    """

    vertex: NDArray[np.intp]
    point: NDArray[np.float64]
    d_prev: NDArray[np.float64]
    d_next: NDArray[np.float64]

    def at(self, j: NDArray[np.intp], sigma: NDArray[np.float64]) -> tuple[NDArray, NDArray, NDArray]:
        """``c, c', c''`` (derivatives in ``sigma``) at ``sigma`` on the pieces of intervals ``j``."""
        t = (sigma - self.vertex[j] + 0.5)[:, None]
        dp, dn = self.d_prev[j], self.d_next[j]
        c = self.point[j] - (1 - t) ** 2 * dp / 2 + t**2 * dn / 2
        return c, (1 - t) * dp + t * dn, dn - dp


def regions(points: NDArray[np.float64], stops: NDArray[np.bool_]) -> Regions:
    """The curve's pieces on the grid of ``GRID`` intervals per sub-step (``stops[0]`` and ``stops[-1]`` are True)."""
    points = np.asarray(points, dtype=float)
    d = np.diff(points, axis=0)  # (K, D)
    count = GRID * len(d)
    mid = (np.arange(count) + 0.5) / GRID
    k = np.floor(mid + 0.5).astype(np.intp)
    left = k - 1 < 0
    dp = d[np.maximum(k - 1, 0)]
    dn = d[np.minimum(k, len(d) - 1)]
    stop = np.asarray(stops, dtype=bool)[k]
    before = stop & (mid < k)  # the straight half sub-step into a stop
    after = stop & ~before | left
    dn = np.where(before[:, None], dp, dn)
    dp = np.where(after[:, None], dn, dp)
    return Regions(k, points[k], dp, dn)


def grid_configs(points: NDArray[np.float64], stops: NDArray[np.bool_]) -> NDArray[np.float64]:
    """The curve at its grid points ``sigma = j / GRID``: shape ``(GRID K + 1, D)``."""
    reg = regions(points, stops)
    j = np.arange(len(reg.vertex))
    c, _, _ = reg.at(j, j / GRID)
    return np.vstack((c, np.asarray(points, dtype=float)[-1:]))


def curve_failures(checker: CollisionChecker, points: NDArray[np.float64], stops: NDArray[np.bool_]) -> NDArray[np.intp]:
    """The points (not stops) around which the curve, at its grid and between, fails the exact checker."""
    g = grid_configs(points, stops)
    ok_states = checker.states_valid(g[:, 0], g[:, 1], g[:, 2:])
    ok_steps = checker.steps_valid(g[:-1, 0], g[:-1, 1], g[:-1, 2:], g[1:, 0], g[1:, 1], g[1:, 2:])
    bad = ~(ok_states[:-1] & ok_states[1:] & ok_steps)  # per grid interval
    vertex = regions(points, stops).vertex[bad]
    return np.unique(vertex[~np.asarray(stops, dtype=bool)[vertex]])


def checked_stops(checker: CollisionChecker, points: NDArray[np.float64], stops: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """``stops`` with every point added where the curve fails the checker (until it passes everywhere)."""
    stops = np.asarray(stops, dtype=bool).copy()
    if len(points) < 2:
        return stops
    while True:
        bad = curve_failures(checker, points, stops)
        if not len(bad):
            return stops
        stops[bad] = True
