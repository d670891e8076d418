"""A trajectory's samples as a plan, so that the pictures (``drina animate``, ``drina view``) can play it in real time.

The plan's states are the trajectory's samples (every ``every``-th, and the
last), its segments end at the samples nearest each waypoint's time, and its
status is ``solved``.  Consecutive samples are not planner steps: the plan
is for drawing, not for :func:`drina.validate.validate_plan` (validate the
smoothed path itself, :meth:`drina.trajectory.smoothing.SmoothPath.to_plan`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from drina.plan import Plan
from drina.trajectory.model import Trajectory


def sample_plan(traj: Trajectory, plan: Plan, *, every: int = 1) -> tuple[Plan, NDArray[np.float64]]:
    """The samples as a Plan, and their times (s)."""
    idx = np.arange(0, len(traj), max(int(every), 1))
    if idx[-1] != len(traj) - 1:
        idx = np.append(idx, len(traj) - 1)
    times = traj.t[idx]
    c = traj.configs[idx]
    segments, first = [], 0
    for wp in traj.summary.get("waypoints", []):
        last = int(np.clip(np.searchsorted(times, wp["t"] - 1e-9), first, len(idx) - 1))
        segments.append((int(wp["goal"]), first, last))
        first = last
    stats = {"planner": "drina-trajectory", "duration_s": traj.duration, "samples_per_s": traj.rate / max(int(every), 1)}
    out = Plan(plan.scenario, "solved", plan.robot, c[:, 0].copy(), c[:, 1].copy(), c[:, 2:].copy(), segments,
               plan.message, stats, source=plan.source)
    return out, times
