"""A timed trajectory of a plan: smoothed, timed under the drives' limits, sampled at a fixed rate.

:func:`make_trajectory` chains the three stages: :func:`~drina.trajectory.smoothing.smooth_path` (with the stops
:func:`~drina.trajectory.curve.checked_stops` adds where the C1 curve through
the path's points would fail the exact checker),
:func:`~drina.trajectory.timing.time_path` and
:func:`~drina.trajectory.wheels.module_motion`.  Samples are ``1 / rate``
seconds apart from ``t = 0``, and the last sample is the end of the motion
(the plan's last state), whatever the rate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from drina.costs import module_travel
from drina.plan import Plan
from drina.problem import Problem
from drina.trajectory.curve import checked_stops
from drina.trajectory.limits import Drive
from drina.trajectory.smoothing import SmoothPath, configs_of, hinge_reversals, smooth_path
from drina.trajectory.timing import Timing, time_path
from drina.trajectory.wheels import ModuleMotion, module_motion
from drina.world.collision import CollisionChecker

#: Samples per second by default.
DEFAULT_RATE = 20.0


@dataclass
class Trajectory:
    """Samples of the motion: times ``t`` ``(N,)``, ``configs`` and ``rates`` ``(N, n + 2)``, per-module motion.

    ``configs`` holds ``x, y, q1 .. qn`` (cm, degrees; q1 wrapped to
    [-180, 180)), ``rates`` their derivatives per second.
    """

    t: NDArray[np.float64]
    configs: NDArray[np.float64]
    rates: NDArray[np.float64]
    modules: ModuleMotion
    path: SmoothPath
    timing: Timing
    drive: Drive
    rate: float = DEFAULT_RATE
    summary: dict[str, Any] = field(default_factory=dict)

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    def __len__(self) -> int:
        return int(len(self.t))


def sample_times(duration: float, rate: float) -> NDArray[np.float64]:
    """``0, 1/rate, 2/rate, ..`` up to the duration, and the duration itself."""
    count = int(math.floor(duration * rate + 1e-9))
    t = np.arange(count + 1) / rate
    if duration - t[-1] > 1e-9:
        t = np.append(t, duration)
    return t


def make_trajectory(plan: Plan, problem: Problem, *, rate: float = DEFAULT_RATE) -> Trajectory:
    """The smoothed, timed motion of a plan that holds states (``plan.states`` non-empty)."""
    if not rate > 0:
        raise ValueError(f"rate must be positive, got {rate!r}")
    robot, drive = plan.robot, problem.drive
    path = smooth_path(plan, problem)
    path.stops = checked_stops(CollisionChecker(robot, problem.world), path.configs, path.stops)
    timing = time_path(robot, path.configs, path.stops, drive.limits)
    t = sample_times(timing.duration, rate)
    configs, rates = timing.sample(t)
    motion = module_motion(robot, drive.wheels, configs, rates)
    configs = configs.copy()
    configs[:, 2] = (configs[:, 2] + 180.0) % 360.0 - 180.0
    before = configs_of(plan)
    summary = {
        "duration_s": round(timing.duration, 6),
        "samples": int(len(t)),
        "module_travel": {"plan": round(module_travel(robot, plan.xs, plan.ys, plan.qs), 6),
                          "smoothed": round(_travel(robot, path.configs), 6)},
        "hinge_reversals": {"plan": hinge_reversals(before), "smoothed": hinge_reversals(path.configs)},
        "stops": int(path.stops.sum()),
        "waypoints": [{"goal": g, "t": round(float(timing.t[timing.index[last]]), 6)} for g, _, last in path.segments],
    }
    return Trajectory(t, configs, rates, motion, path, timing, drive, rate, summary)


def _travel(robot: Any, c: NDArray[np.float64]) -> float:
    return module_travel(robot, c[:, 0], c[:, 1], c[:, 2:])
