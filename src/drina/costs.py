"""Path costs: what a plan is charged for its states.

``module_travel`` is the paper's "total distance traveled by all the robot
modules" (Table I): for every step, the straight-line displacement of each
module's centre, summed.  ``paper_g`` is the paper's equation (6), read as
``|dx| + |dy| + L * sum_i |dq_i|`` per step with the angle differences in
radians (so that ``L * |dq|`` is the arc a module of side ``L`` sweeps), and
the linear terms taken as absolute values (the printed equation drops the
bars, which would make moves left or down earn negative cost).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from drina.kinematics import module_centres
from drina.robot import Robot


def angle_deltas(qs: ArrayLike) -> NDArray[np.float64]:
    """Per-step angle changes in degrees, q1 taken the short way round: shape ``(T-1, n)``."""
    qs = np.asarray(qs, dtype=float)
    d = np.diff(qs, axis=0)
    d[:, 0] = (d[:, 0] + 180.0) % 360.0 - 180.0
    return d


def step_module_travel(robot: Robot, xs: ArrayLike, ys: ArrayLike, qs: ArrayLike) -> NDArray[np.float64]:
    """Module travel of each step: shape ``(T-1,)``."""
    c = module_centres(robot, xs, ys, qs)
    return np.linalg.norm(np.diff(c, axis=0), axis=-1).sum(axis=-1)


def module_travel(robot: Robot, xs: ArrayLike, ys: ArrayLike, qs: ArrayLike) -> float:
    """Total module travel of a sequence of states."""
    if len(np.atleast_1d(xs)) < 2:
        return 0.0
    return float(step_module_travel(robot, xs, ys, qs).sum())


def paper_g(robot: Robot, xs: ArrayLike, ys: ArrayLike, qs: ArrayLike) -> float:
    """The paper's equation (6) summed over the steps of a sequence of states."""
    xs = np.asarray(xs, dtype=float)
    if len(np.atleast_1d(xs)) < 2:
        return 0.0
    ys = np.asarray(ys, dtype=float)
    lin = np.abs(np.diff(xs)) + np.abs(np.diff(ys))
    ang = np.abs(np.radians(angle_deltas(qs))).sum(axis=-1)
    return float((lin + robot.side * ang).sum())
