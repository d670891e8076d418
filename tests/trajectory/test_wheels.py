"""Body twists and mecanum wheel speeds."""

from __future__ import annotations

import numpy as np
import pytest

from drina.kinematics import module_corners
from drina.robot import Robot
from drina.trajectory.limits import Wheels
from drina.trajectory.wheels import mecanum_speeds, module_motion

WHEELS = Wheels(radius=2.0, base=6.0, track=8.0)


def test_forward_sideways_and_turning() -> None:
    np.testing.assert_allclose(mecanum_speeds(np.array(4.0), np.array(0.0), np.array(0.0), WHEELS), [2, 2, 2, 2])
    np.testing.assert_allclose(mecanum_speeds(np.array(0.0), np.array(4.0), np.array(0.0), WHEELS), [-2, 2, 2, -2])
    # turning on the spot at 1 rad/s: k = (6 + 8) / 2 = 7 cm, so 3.5 rad/s, left wheels back, right wheels forward
    np.testing.assert_allclose(mecanum_speeds(np.array(0.0), np.array(0.0), np.array(1.0), WHEELS), [-3.5, 3.5, -3.5, 3.5])


def test_yaw_is_the_first_edge_of_each_listed_square() -> None:
    robot = Robot(4, 10.0)  # adjacent, adjacent, diagonal
    q = np.array([[30.0, -20.0, 45.0, -135.0]])
    m = module_motion(robot, WHEELS, np.column_stack(([5.0], [7.0], q)), np.zeros((1, 6)))
    corners = module_corners(robot, 5.0, 7.0, q[0])
    edge = corners[:, 1] - corners[:, 0]
    np.testing.assert_allclose(m.yaw[0], np.degrees(np.arctan2(edge[:, 1], edge[:, 0])), atol=1e-9)
    np.testing.assert_allclose(m.centre[0], corners.mean(axis=1), atol=1e-12)


def test_body_twist_of_a_turning_robot() -> None:
    robot = Robot(2, 10.0)
    # q1 turns at 90 deg/s about module 1's centre: module 1 spins on the spot, module 2 swings round it
    m = module_motion(robot, WHEELS, np.array([[0.0, 0.0, 0.0, 0.0]]), np.array([[0.0, 0.0, 90.0, 0.0]]))
    assert m.yaw_rate[0] == pytest.approx([90.0, 90.0])
    np.testing.assert_allclose(m.velocity[0, 0], [0, 0], atol=1e-6)
    # module 2's centre is 10 cm ahead along its body x: it moves along its body y at 10 * pi/2 cm/s
    np.testing.assert_allclose(m.velocity[0, 1], [0, 10 * np.pi / 2], atol=1e-5)
    w = m.wheels[0, 0]
    np.testing.assert_allclose(w, mecanum_speeds(np.array(0.0), np.array(0.0), np.array(np.pi / 2), WHEELS), atol=1e-6)
