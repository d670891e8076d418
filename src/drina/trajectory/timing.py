"""Time parametrisation of a path under the drives' limits: a time-optimal profile along the path (TOPP).

The motion follows the C1 curve of :mod:`drina.trajectory.curve` through
the smoothed path's points, with parameter ``sigma``; only its speed is
free.  With ``x = sigmadot^2`` and ``u = sigmaddot`` (constant on each grid
interval, so ``x`` is linear in ``sigma`` there), a module centre ``p``
moves at ``p' sigmadot`` and accelerates at ``p' u + p'' x`` (``'`` is
``d/dsigma``): the tangential term and the normal (centripetal) one, as one
vector.  The limits, for every module centre and every hinge ``q_j``
(q2 .. qn; q1 turns the whole robot, the other modules' limits bound it):

- **speed**: ``|p'| sigmadot <= speed`` (Euclidean) and
  ``|q_j'| sigmadot <= hinge_rate``, at each interval's start, middle and
  end, with :data:`SPEED_MARGIN`;
- **acceleration**: ``|p' u + p'' x| <= accel`` (the Euclidean norm of the
  whole vector) and ``|q_j' u + q_j'' x| <= hinge_accel``, at both ends of
  each interval, with :data:`ACCEL_MARGIN`.

For a given ``x`` each bound is a second-order cone in ``u``: an interval of
``u`` in closed form (:func:`drina.trajectory.topp.passes`).  The fastest
profile comes from the two passes of TOPP by reachability analysis (Pham
and Pham 2018): backward, the largest ``x`` at each grid point from which
the end (and every stop on the way, ``x = 0``) can still be reached within
the bounds; forward, accelerate as hard as the bounds and that set allow.

Why not the ``toppra`` library: its constraints are linear in ``(u, x)``
(boxes on joint velocities and accelerations), so the Euclidean bounds on a
module centre's velocity and acceleration, which are what a Smorphi's limits
are, would have to be replaced by conservative polygons, and it would add a
compiled dependency; the two passes are a short compiled loop.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from drina.kinematics import module_centres
from drina.robot import Robot
from drina.trajectory.curve import GRID, Regions, regions
from drina.trajectory.limits import MotionLimits
from drina.trajectory.topp import passes

#: The speed and rate caps are this fraction of the limits (they hold between the points they are taken at).
SPEED_MARGIN = 0.998
#: The acceleration bounds are this fraction of the limits (they hold between the grid points).
ACCEL_MARGIN = 0.998
_EPS = 1e-3  # step in sigma of the finite differences along the curve
_TINY = 1e-12


@dataclass
class Timing:
    """The profile on the curve's grid: ``sigma``, ``x = sigmadot^2``, arrival times ``t`` (all ``(J + 1,)``)."""

    configs: NDArray[np.float64]
    s: NDArray[np.float64]
    x: NDArray[np.float64]
    t: NDArray[np.float64]
    #: For each point of the path that was timed, its index on the grid.
    index: NDArray[np.intp]
    pieces: Regions

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    def sample(self, times: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Configurations and their rates (per second) at the given times: two arrays ``(N, D)``."""
        times = np.clip(np.asarray(times, dtype=float), 0.0, self.duration)
        if len(self.t) < 2:  # a path of one configuration: the robot stays there
            return np.repeat(self.configs, len(times), axis=0), np.zeros((len(times), self.configs.shape[1]))
        s, x, t = self.s, self.x, self.t
        j = np.clip(np.searchsorted(t, times, side="right") - 1, 0, len(t) - 2)
        ds = s[j + 1] - s[j]
        u = (x[j + 1] - x[j]) / (2.0 * ds)
        v0 = np.sqrt(x[j])
        tau = times - t[j]
        sigma = s[j] + np.clip(v0 * tau + u * tau**2 / 2.0, 0.0, ds)
        sdot = np.clip(v0 + u * tau, 0.0, None)
        c, c1, _ = self.pieces.at(j, sigma)
        return c, c1 * sdot[:, None]


def centre_rates(robot: Robot, configs: NDArray[np.float64], tangents: NDArray[np.float64]) -> NDArray[np.float64]:
    """d(module centre)/ds at each configuration moving along its tangent: shape ``(N, n, 2)``."""
    eps = 1e-5
    a, b = configs - eps * tangents, configs + eps * tangents
    pa = module_centres(robot, a[:, 0], a[:, 1], a[:, 2:])
    pb = module_centres(robot, b[:, 0], b[:, 1], b[:, 2:])
    return (pb - pa) / (2.0 * eps)


def centre_derivatives(robot: Robot, c: NDArray, c1: NDArray, c2: NDArray) -> tuple[NDArray, NDArray]:
    """``p'`` and ``p''`` of every module centre along a curve with ``c, c', c''`` at some points: ``(N, n, 2)`` each."""
    def at(h: float) -> NDArray:
        q = c + h * c1 + h * h / 2 * c2  # exact on the quadratic pieces
        return module_centres(robot, q[:, 0], q[:, 1], q[:, 2:])

    lo, mid, hi = at(-_EPS), at(0.0), at(_EPS)
    return (hi - lo) / (2 * _EPS), (hi - 2 * mid + lo) / _EPS**2


def _ends(robot: Robot, reg: Regions, j: NDArray, sigma: NDArray) -> tuple[NDArray, NDArray]:
    """The constraint vectors at ``sigma`` on intervals ``j``: ``a`` (velocity per sigmadot) and ``b`` (per x)."""
    c, c1, c2 = reg.at(j, sigma)
    p1, p2 = centre_derivatives(robot, c, c1, c2)
    q1, q2 = c1[:, 3:, None], c2[:, 3:, None]
    zeros = np.zeros_like(q1)
    a = np.concatenate((p1, np.concatenate((q1, zeros), axis=-1)), axis=1)
    b = np.concatenate((p2, np.concatenate((q2, zeros), axis=-1)), axis=1)
    return a, b  # (J, n + hinges, 2)


def time_path(robot: Robot, configs: NDArray[np.float64], stops: NDArray[np.bool_], limits: MotionLimits) -> Timing:
    """The fastest timing of the path's curve under ``limits`` that rests at every stop (the ends are stops)."""
    configs = np.asarray(configs, dtype=float)
    stops = np.asarray(stops, dtype=bool).copy()
    stops[0] = stops[-1] = True
    if len(configs) < 2:
        one = np.zeros(1)
        return Timing(configs[:1].copy(), one, one.copy(), one.copy(), np.zeros(1, dtype=np.intp),
                      regions(configs[[0, 0]], np.array([True, True])))
    reg = regions(configs, stops)
    count = len(reg.vertex)
    j = np.arange(count)
    delta = 1.0 / GRID
    sigma = j / GRID
    a_lo, b_lo = _ends(robot, reg, j, sigma)
    a_hi, b_hi = _ends(robot, reg, j, sigma + delta)
    a_mid, _ = _ends(robot, reg, j, sigma + delta / 2)
    n = robot.modules
    top = np.array([limits.speed] * n + [limits.hinge_rate] * (a_lo.shape[1] - n)) * SPEED_MARGIN
    rate = np.max([np.linalg.norm(a, axis=-1) / top for a in (a_lo, a_mid, a_hi)], axis=(0, 2))  # (J,)
    with np.errstate(divide="ignore"):
        piece_cap = np.where(rate > _TINY, 1.0 / np.maximum(rate, _TINY) ** 2, np.inf)
    cap = np.minimum(np.append(piece_cap, np.inf), np.insert(piece_cap, 0, np.inf))
    index = np.arange(len(configs)) * GRID
    cap[index[stops]] = 0.0
    acc = np.array([limits.accel] * n + [limits.hinge_accel] * (a_lo.shape[1] - n)) * ACCEL_MARGIN
    # the bound at an interval's end, in terms of its start: x_end = x + 2 delta u
    cone_a = np.concatenate((a_lo, a_hi + 2 * delta * b_hi), axis=1)
    cone_b = np.concatenate((b_lo, b_hi), axis=1)
    x = passes(cone_a, cone_b, np.concatenate((acc, acc)), cap, delta)
    root = np.sqrt(x)
    dt = 2.0 * delta / np.maximum(root[:-1] + root[1:], _TINY)
    s = np.arange(count + 1) / GRID
    grid = np.vstack((reg.at(j, sigma)[0], configs[-1:]))
    return Timing(grid, s, x, np.concatenate(([0.0], np.cumsum(dt))), index, reg)
