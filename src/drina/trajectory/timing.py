"""Time parametrisation of a path under the drives' limits: a time-optimal profile along the path (TOPP).

The path is the dense piecewise-linear path in configuration space that
:mod:`drina.trajectory.smoothing` hands out; ``s`` is its arc length (angles
count as the arc a module side sweeps).  Along it the motion is fixed and
only its speed ``sdot`` is free.  With ``x = sdot^2`` and ``u = sddot``
(constant on each linear piece of the path):

- **speed**: a module centre ``p(s)`` moves at ``|p'| sdot <= speed``
  (Euclidean norm, every module), a hinge ``q_j`` (q2 .. qn) turns at
  ``|q_j'| sdot <= hinge_rate``.  q1 turns the whole robot: the other
  modules' speed limit bounds it.  ``|p'|`` is taken at each piece's start,
  middle and end, and the caps are :data:`SPEED_MARGIN` of the limits, so
  the limits hold all along each piece;
- **acceleration along the path**: on each piece ``|p'| |u| <= accel`` (with
  ``|p'|`` the largest of the three, as for the speed) and
  ``|q_j'| |u| <= hinge_accel``;
- **acceleration across a bend**: at a grid point the direction of motion
  changes from one piece to the next; the velocity's change there, spread
  over the time of the half-pieces around it, ``|p'_after - p'_before| x / h``
  (``h`` the mean length of the two pieces), stays within ``accel`` (and
  likewise for the hinges).  A smaller grid makes this the curvature term
  ``|p''| x`` of the continuous problem.

:func:`time_path` computes the fastest ``x(s)`` under these bounds by the
classic forward and backward passes of numerical TOPP (Bobrow, Dubowsky and
Gibson 1985; Pham 2014): the speed and bend caps bound ``x`` at every grid
point (and rest, ``x = 0``, at every stop); forward, accelerate as hard as
allowed from the start; backward, brake as hard as allowed into the end and
into every stop; the profile is the lower of the two.  The bounds along the
path and across bends are kept separately: where both are reached at once
their sum can exceed ``accel`` (by at most a factor of 2).

Why not the ``toppra`` library: its constraints are linear in ``(u, x)``
(boxes on joint velocities and accelerations), so the Euclidean bound on a
module centre's speed and acceleration, which is what a Smorphi's limits
are, would have to be replaced by a conservative polygon around it, and it
would add a compiled dependency; with the bounds above the two passes are a
few lines of numpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from drina.kinematics import module_centres
from drina.robot import Robot
from drina.trajectory.limits import MotionLimits

#: The speed and rate caps are this fraction of the limits (the speed between the points it is taken at).
SPEED_MARGIN = 0.998
_TINY = 1e-12


@dataclass
class Timing:
    """The profile on the path's grid: arc length ``s``, ``x = sdot^2``, arrival times ``t`` (all ``(K,)``)."""

    configs: NDArray[np.float64]
    s: NDArray[np.float64]
    x: NDArray[np.float64]
    t: NDArray[np.float64]
    #: For each configuration of the path that was timed, its index on the grid (which may have more points).
    index: NDArray[np.intp]

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    def sample(self, times: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Configurations and their rates (per second) at the given times: two arrays ``(N, D)``."""
        times = np.clip(np.asarray(times, dtype=float), 0.0, self.duration)
        c, s, x, t = self.configs, self.s, self.x, self.t
        k = np.clip(np.searchsorted(t, times, side="right") - 1, 0, len(t) - 2)
        ds = s[k + 1] - s[k]
        u = (x[k + 1] - x[k]) / (2.0 * ds)
        v0 = np.sqrt(x[k])
        tau = times - t[k]
        along = np.clip(v0 * tau + u * tau**2 / 2.0, 0.0, ds)
        sdot = np.clip(v0 + u * tau, 0.0, None)
        tangent = (c[k + 1] - c[k]) / ds[:, None]
        return c[k] + tangent * along[:, None], tangent * sdot[:, None]


def arc_length(configs: NDArray[np.float64], side: float) -> NDArray[np.float64]:
    """Arc length along the path, angles weighted by ``side * pi / 180`` (cm per degree)."""
    w = np.ones(configs.shape[1])
    w[2:] = side * math.pi / 180.0
    return np.concatenate(([0.0], np.cumsum(np.linalg.norm(np.diff(configs, axis=0) * w, axis=1))))


def centre_rates(robot: Robot, configs: NDArray[np.float64], tangents: NDArray[np.float64]) -> NDArray[np.float64]:
    """d(module centre)/ds at each configuration moving along its tangent: shape ``(N, n, 2)``."""
    eps = 1e-5
    a, b = configs - eps * tangents, configs + eps * tangents
    pa = module_centres(robot, a[:, 0], a[:, 1], a[:, 2:])
    pb = module_centres(robot, b[:, 0], b[:, 1], b[:, 2:])
    return (pb - pa) / (2.0 * eps)


def _refined(configs: NDArray[np.float64], stops: NDArray[np.bool_]) -> tuple[NDArray, NDArray, NDArray]:
    """Insert the midpoint of every piece whose both ends are stops (so that the robot can speed up in between).

    Returns the configurations, their stops, and where each given configuration went.
    """
    both = np.flatnonzero(stops[:-1] & stops[1:])
    k = np.arange(len(configs))
    index = k + np.searchsorted(both, k, side="left")
    if not len(both):
        return configs, stops, index
    mids = (configs[both] + configs[both + 1]) / 2.0
    c = np.insert(configs, both + 1, mids, axis=0)
    st = np.insert(stops, both + 1, False)
    return c, st, index


def time_path(robot: Robot, configs: NDArray[np.float64], stops: NDArray[np.bool_], limits: MotionLimits) -> Timing:
    """The fastest timing of the path under ``limits`` that rests at every stop (the ends are stops)."""
    stops = np.asarray(stops, dtype=bool).copy()
    stops[0] = stops[-1] = True
    configs, stops, index = _refined(np.asarray(configs, dtype=float), stops)
    s = arc_length(configs, robot.side)
    ds = np.diff(s)
    tan = np.diff(configs, axis=0) / ds[:, None]  # (K-1, D): dC/ds on each piece
    # module centre rates at each piece's start, middle and end
    pieces = [centre_rates(robot, configs[:-1] + f * np.diff(configs, axis=0), tan) for f in (0.0, 0.5, 1.0)]
    speed_factor = np.max([np.linalg.norm(p, axis=-1).max(axis=-1) for p in pieces], axis=0)  # (K-1,)
    hinge_factor = np.abs(tan[:, 3:]).max(axis=1) if tan.shape[1] > 3 else np.zeros(len(ds))
    piece_cap = np.minimum(_cap(limits.speed, speed_factor), _cap(limits.hinge_rate, hinge_factor))
    cap = np.minimum(np.concatenate((piece_cap, [np.inf])), np.concatenate(([np.inf], piece_cap)))
    # across a grid point the path bends: the velocity turns by |p'_after - p'_before| sdot
    mid = pieces[1]
    h = (ds[:-1] + ds[1:]) / 2.0
    bend = np.zeros(len(configs))
    bend[1:-1] = np.linalg.norm(mid[1:] - mid[:-1], axis=-1).max(axis=-1) / h
    turn = np.zeros(len(configs))
    if tan.shape[1] > 3:
        turn[1:-1] = np.abs(tan[1:, 3:] - tan[:-1, 3:]).max(axis=-1) / h
    cap = np.minimum(cap, np.minimum(_cap_linear(limits.accel, bend), _cap_linear(limits.hinge_accel, turn)))
    cap[stops] = 0.0
    # along a piece the speed changes: |p'| |u| <= accel and |q_j'| |u| <= hinge_accel
    u_max = np.minimum(_cap_linear(limits.accel, speed_factor),
                       _cap_linear(limits.hinge_accel, hinge_factor))
    x = cap.copy()
    x[0] = 0.0
    for k in range(len(ds)):  # forward: accelerate as hard as allowed
        x[k + 1] = min(x[k + 1], x[k] + 2.0 * ds[k] * u_max[k])
    for k in range(len(ds) - 1, -1, -1):  # backward: brake as hard as allowed
        x[k] = min(x[k], x[k + 1] + 2.0 * ds[k] * u_max[k])
    root = np.sqrt(x)
    dt = 2.0 * ds / np.maximum(root[:-1] + root[1:], _TINY)
    return Timing(configs, s, x, np.concatenate(([0.0], np.cumsum(dt))), index)


def _cap(limit: float, factor: NDArray[np.float64]) -> NDArray[np.float64]:
    """x = sdot^2 at which ``factor * sdot`` reaches the limit (with the margin)."""
    with np.errstate(divide="ignore"):
        return np.where(factor > _TINY, (SPEED_MARGIN * limit / np.maximum(factor, _TINY)) ** 2, np.inf)


def _cap_linear(limit: float, factor: NDArray[np.float64]) -> NDArray[np.float64]:
    """The largest value v with ``factor * v <= limit`` (infinite where the factor is 0)."""
    with np.errstate(divide="ignore"):
        return np.where(factor > _TINY, limit / np.maximum(factor, _TINY), np.inf)
