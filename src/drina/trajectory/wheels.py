"""Per-module motion: pose, body twist and the four mecanum wheel speeds, from the chain's configuration and its rates.

A module's body frame has its origin at the module's centre and its x axis
along the first edge of its square as the plan file lists it (corner 1 to
corner 2): the link direction ``theta_i = q1 + .. + qi`` for a module with
an adjacent link (and for the last module), ``theta_i - 45`` degrees for a
module with a diagonal link.  Its yaw is that direction in the map frame.

Wheels are numbered 1 front-left, 2 front-right, 3 rear-left, 4 rear-right
("front" is the body's +x, "left" its +y), with the rollers of an X layout
(the usual mecanum arrangement).  For a body twist ``(vx, vy, wz)`` (cm/s and
rad/s) and ``k = (base + track) / 2``, the wheel speeds in rad/s are::

    w1 = (vx - vy - k wz) / r      w2 = (vx + vy + k wz) / r
    w3 = (vx + vy - k wz) / r      w4 = (vx - vy + k wz) / r

(Lynch and Park, *Modern Robotics*, section 13.2; positive turns the robot
forward).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from drina.robot import DIAGONAL, Robot
from drina.trajectory.limits import Wheels
from drina.trajectory.timing import centre_rates


@dataclass
class ModuleMotion:
    """Per sample and module (shapes ``(N, n)``, with a last axis of 2 or 4 where said).

    ``centre`` (cm, map frame, ``(N, n, 2)``), ``yaw`` (degrees), ``velocity``
    (cm/s, body frame, ``(N, n, 2)``), ``yaw_rate`` (degrees/s) and
    ``wheels`` (rad/s, ``(N, n, 4)``).
    """

    centre: NDArray[np.float64]
    yaw: NDArray[np.float64]
    velocity: NDArray[np.float64]
    yaw_rate: NDArray[np.float64]
    wheels: NDArray[np.float64]


def yaw_offsets(robot: Robot) -> NDArray[np.float64]:
    """Each module's body x axis relative to its link direction: -45 degrees for a diagonal link, else 0."""
    return np.array([-45.0 if kind == DIAGONAL else 0.0 for kind in robot.module_kinds()])


def mecanum_speeds(vx: NDArray, vy: NDArray, wz_rad: NDArray, wheels: Wheels) -> NDArray[np.float64]:
    """Wheel speeds (rad/s) for body twists (cm/s, cm/s, rad/s): the last axis holds wheels 1..4."""
    k = (wheels.base + wheels.track) / 2.0
    return np.stack((vx - vy - k * wz_rad, vx + vy + k * wz_rad, vx + vy - k * wz_rad, vx - vy + k * wz_rad),
                    axis=-1) / wheels.radius


def module_motion(robot: Robot, wheels: Wheels, configs: NDArray[np.float64], rates: NDArray[np.float64]) -> ModuleMotion:
    """Poses, body twists and wheel speeds of every module for configurations and their rates per second."""
    from drina.kinematics import module_centres

    configs = np.asarray(configs, dtype=float)
    rates = np.asarray(rates, dtype=float)
    centre = module_centres(robot, configs[:, 0], configs[:, 1], configs[:, 2:])
    yaw = np.cumsum(configs[:, 2:], axis=1) + yaw_offsets(robot)
    yaw_rate = np.cumsum(rates[:, 2:], axis=1)
    velocity = centre_rates(robot, configs, rates)  # d(centre)/dt: the rates are the tangent per second
    a = np.radians(yaw)
    cos, sin = np.cos(a), np.sin(a)
    vx = cos * velocity[..., 0] + sin * velocity[..., 1]
    vy = -sin * velocity[..., 0] + cos * velocity[..., 1]
    return ModuleMotion(
        centre=centre,
        yaw=(yaw + 180.0) % 360.0 - 180.0,
        velocity=np.stack((vx, vy), axis=-1),
        yaw_rate=yaw_rate,
        wheels=mecanum_speeds(vx, vy, np.radians(yaw_rate), wheels),
    )
