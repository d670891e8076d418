"""drina.search.lattice: the lattice's angle range agrees with the checkers' joint test."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from drina.problem import Pose
from drina.robot import Robot
from drina.search.lattice import Lattice
from drina.world.collision import CollisionChecker
from drina.world.map import Map


def _angles_in_range(robot: Robot, q0: tuple[float, ...], step: float) -> bool:
    lat = Lattice(robot, Map(60.0, 40.0, (), resolution=1.0, inflation=0.5), Pose(20.0, 20.0, q0), step)
    q = lat.q0[1:] + np.stack([lat.k_min, lat.k_max]) * step
    ok = CollisionChecker(robot, lat.world).joints_in_range(np.column_stack([np.zeros(2), q]))
    # and the range is not cut short: one more step either way leaves the joint range
    beyond = lat.q0[1:] + np.stack([lat.k_min - 1, lat.k_max + 1]) * step
    lo = np.array([lim[0] for lim in robot.joint_limits])
    hi = np.array([lim[1] for lim in robot.joint_limits])
    return bool(ok.all()) and bool(np.all(beyond[0] < lo) and np.all(beyond[1] > hi))


def test_a_start_angle_a_hair_past_zero_keeps_the_limit_angle_out() -> None:
    # found by hypothesis: k = -36 gave -180.000000003 on a -180 limit, which the reference refused
    assert _angles_in_range(Robot(2, 4.0), (0.0, -3.2128752991411602e-09), 5.0)


@settings(max_examples=50, deadline=None)
@given(st.integers(2, 4), st.sampled_from((1.0, 5.0, 15.0)), st.floats(-1e-6, 1e-6), st.floats(-90.0, 0.0))
def test_lattice_angles_pass_the_joint_test(n: int, step: float, tiny: float, q: float) -> None:
    robot = Robot(n, 4.0)
    q0 = robot.normalise((0.0, *([q + tiny] * (n - 1))))
    assert _angles_in_range(robot, q0, step)
