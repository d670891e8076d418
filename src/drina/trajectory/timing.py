"""Time parametrisation of a path under the drives' limits: a time-optimal profile along the path (TOPP).

The path is the dense piecewise-linear path in configuration space that
:mod:`drina.trajectory.smoothing` hands out; ``s`` is its arc length (angles
count as the arc a module side sweeps).  Along it the motion is fixed and
only its speed ``sdot`` is free.  With ``x = sdot^2`` and ``u = sddot``:

- a module centre ``p(s)`` moves at ``|p'| sdot`` and accelerates at
  ``p' u + p'' x``: ``|p'| sdot <= speed`` and ``|p' u + p'' x| <= accel``
  (Euclidean norms, for every module);
- a hinge ``q_j(s)`` (q2 .. qn) turns at ``q_j' sdot`` with ``q_j' u + q_j'' x``:
  ``|q_j'| sdot <= hinge_rate`` and ``|q_j' u + q_j'' x| <= hinge_accel``.
  (q1 turns the whole robot: the speed limit of the other modules bounds it.)

:func:`time_path` computes the fastest ``x(s)`` on the path's grid by the
classic forward and backward passes of numerical TOPP (Bobrow, Dubowsky and
Gibson 1985; Pham 2014): accelerate as hard as the constraints allow from
the start, brake as hard as they allow into the end and into every stop,
keep the lower of the two and of the speed caps.  Between grid points
``u`` is constant.  The speed and hinge-rate limits hold everywhere along
each linear piece (the module speed is taken at its start, middle and end,
with a margin of :data:`SPEED_MARGIN`).  The acceleration limits are those
of the discretised problem: they hold between grid points, and across a
grid point only to within the grid's resolution (docs/trajectory.md gives
the peaks measured).

Why not the ``toppra`` library: its constraints are linear in ``(u, x)``
(boxes on joint velocities and accelerations), so the Euclidean bound on a
module centre's speed and acceleration, which is what a Smorphi's limits
are, would have to be replaced by a conservative polygon around it; with the
constraints this module needs the two passes are a few dozen lines of numpy.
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
    # first and second derivatives at the grid points (from the pieces' middles)
    mid = pieces[1]
    p1 = np.concatenate((mid[:1], (mid[:-1] + mid[1:]) / 2.0, mid[-1:]))
    p2 = np.zeros_like(p1)
    h = (ds[:-1] + ds[1:]) / 2.0
    p2[1:-1] = (mid[1:] - mid[:-1]) / h[:, None, None]
    q1 = np.concatenate((tan[:1, 3:], (tan[:-1, 3:] + tan[1:, 3:]) / 2.0, tan[-1:, 3:]))
    q2 = np.zeros_like(q1)
    q2[1:-1] = (tan[1:, 3:] - tan[:-1, 3:]) / h[:, None]
    cap = np.minimum(cap, _accel_cap(p2, q2, limits))
    cap[stops] = 0.0
    bounds = _Bounds(p1, p2, q1, q2, limits)
    x = cap.copy()
    x[0] = 0.0
    for k in range(len(ds)):  # forward: accelerate as hard as allowed
        hi = bounds(k, x[k])[1]
        x[k + 1] = min(x[k + 1], max(0.0, x[k] + 2.0 * ds[k] * hi))
    for k in range(len(ds) - 1, -1, -1):  # backward: brake as hard as allowed
        lo = bounds(k + 1, x[k + 1])[0]
        x[k] = min(x[k], max(0.0, x[k + 1] - 2.0 * ds[k] * lo))
    root = np.sqrt(x)
    dt = 2.0 * ds / np.maximum(root[:-1] + root[1:], _TINY)
    return Timing(configs, s, x, np.concatenate(([0.0], np.cumsum(dt))), index)


def _cap(limit: float, factor: NDArray[np.float64]) -> NDArray[np.float64]:
    """x = sdot^2 at which ``factor * sdot`` reaches the limit (with the margin)."""
    with np.errstate(divide="ignore"):
        return np.where(factor > _TINY, (SPEED_MARGIN * limit / np.maximum(factor, _TINY)) ** 2, np.inf)


def _accel_cap(p2: NDArray, q2: NDArray, lim: MotionLimits) -> NDArray[np.float64]:
    """The largest x at which the path's bends alone stay within the acceleration bounds: ``|p''| x <= accel``.

    This is conservative (it leaves no room for ``u`` to help), and it keeps
    the velocity's change across each grid point within the bound even where
    the path's direction changes from one linear piece to the next.
    """
    with np.errstate(divide="ignore"):
        bend = np.linalg.norm(p2, axis=-1).max(axis=-1)
        cap = np.where(bend > _TINY, lim.accel / np.maximum(bend, _TINY), np.inf)
        if q2.shape[1]:
            turn = np.abs(q2).max(axis=-1)
            cap = np.minimum(cap, np.where(turn > _TINY, lim.hinge_accel / np.maximum(turn, _TINY), np.inf))
    return cap


class _Bounds:
    """The interval of u = sddot that every acceleration bound allows at grid point k and speed x."""

    def __init__(self, p1: NDArray, p2: NDArray, q1: NDArray, q2: NDArray, lim: MotionLimits) -> None:
        self.a = np.einsum("knd,knd->kn", p1, p1)
        self.pp = np.einsum("knd,knd->kn", p1, p2)
        self.p22 = np.einsum("knd,knd->kn", p2, p2)
        self.q1, self.q2, self.lim = q1, q2, lim

    def __call__(self, k: int, x: float) -> tuple[float, float]:
        a, acc = self.a[k], self.lim.accel
        b, c = 2.0 * x * self.pp[k], x * x * self.p22[k] - acc * acc
        moving = a > _TINY
        lo, hi = -np.inf, np.inf
        if moving.any():
            am, bm, cm = a[moving], b[moving], c[moving]
            root = np.sqrt(np.maximum(bm * bm - 4.0 * am * cm, 0.0))
            lo = max(lo, float(((-bm - root) / (2.0 * am)).max()))
            hi = min(hi, float(((-bm + root) / (2.0 * am)).min()))
        q1, q2 = self.q1[k], self.q2[k]
        turning = np.abs(q1) > _TINY
        if turning.any():
            h = self.lim.hinge_accel
            e1 = (-h - q2[turning] * x) / q1[turning]
            e2 = (h - q2[turning] * x) / q1[turning]
            lo = max(lo, float(np.minimum(e1, e2).max()))
            hi = min(hi, float(np.maximum(e1, e2).min()))
        return lo, hi
