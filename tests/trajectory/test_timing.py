"""Timing: trapezoids where the answer is known, limits kept (accelerations included), rest at every stop."""

from __future__ import annotations

import numpy as np
import pytest

from drina.robot import Robot
from drina.trajectory.limits import MotionLimits
from drina.trajectory.timing import SPEED_MARGIN, centre_rates, time_path

ROBOT = Robot(2, 10.0)


def _line(a: list[float], b: list[float], steps: int) -> np.ndarray:
    f = np.linspace(0.0, 1.0, steps + 1)[:, None]
    return np.asarray(a) + f * (np.asarray(b) - np.asarray(a))


def _stops(k: int) -> np.ndarray:
    s = np.zeros(k, dtype=bool)
    s[[0, -1]] = True
    return s


def _peaks(timing, count: int = 2000) -> tuple[np.ndarray, float, float]:  # noqa: ANN001
    """Module speeds at fine samples, and the largest module-centre and hinge accelerations between them."""
    t = np.linspace(0, timing.duration, count)
    configs, rates = timing.sample(t)
    v = centre_rates(ROBOT, configs, rates)  # (N, n, 2), map frame
    acc = np.linalg.norm(np.diff(v, axis=0), axis=-1) / np.diff(t)[:, None]
    hacc = np.abs(np.diff(rates[:, 3:], axis=0)) / np.diff(t)[:, None]
    return np.linalg.norm(v, axis=-1), float(acc.max()), float(hacc.max(initial=0.0))


def test_straight_drive_is_a_trapezoid() -> None:
    c = _line([20, 30, 0, 0], [120, 30, 0, 0], 200)  # 100 cm
    lim = MotionLimits(speed=20, accel=20)
    timing = time_path(ROBOT, c, _stops(len(c)), lim)
    v = SPEED_MARGIN * 20
    assert timing.duration == pytest.approx(100 / v + v / 20, rel=0.02)  # cruise + the time lost to speeding up and braking
    assert timing.x[0] == timing.x[-1] == 0.0
    speed, acc, _ = _peaks(timing)
    assert speed.max() == pytest.approx(v)
    assert 19 < acc <= 20


def test_hinge_turn_keeps_the_hinge_rate_and_the_speed() -> None:
    c = _line([20, 30, 0, 0], [20, 30, 0, -90], 72)
    lim = MotionLimits(speed=20, hinge_rate=30, hinge_accel=60)
    timing = time_path(ROBOT, c, _stops(len(c)), lim)
    configs, rates = timing.sample(np.linspace(0, timing.duration, 400))
    assert np.abs(rates[:, 3]).max() <= 30 + 1e-9
    assert np.abs(rates[:, 3]).max() > 29  # the rate limit binds: module 2, 7.1 cm from the hinge, moves at 3.7 cm/s only
    speed = np.linalg.norm(centre_rates(ROBOT, configs, rates), axis=-1).max()
    assert speed <= 20 + 1e-9
    assert timing.duration == pytest.approx(90 / 30 + 30 / 60, rel=0.03)
    _, acc, hacc = _peaks(timing)
    assert 55 < hacc <= 60 and acc <= 20


def test_speed_binds_for_a_turning_robot() -> None:
    c = _line([20, 30, 0, 0], [20, 30, 180, 0], 72)  # q1: module 2 swings round module 1 (radius 10 cm)
    timing = time_path(ROBOT, c, _stops(len(c)), MotionLimits(speed=5))
    configs, rates = timing.sample(np.linspace(0, timing.duration, 500))
    speed = np.linalg.norm(centre_rates(ROBOT, configs, rates), axis=-1)
    assert speed.max() <= 5 + 1e-9 and speed.max() > 4.9
    _, acc, _ = _peaks(timing)
    assert acc <= 20  # the centripetal part included: 5^2 / 10 = 2.5 cm/s^2 while cruising


def test_a_bend_keeps_the_whole_acceleration_vector_within_the_limit() -> None:
    """A quarter circle of radius 20 cm driven at speed: the centripetal part (v^2 / r) and the braking add up."""
    a = np.radians(np.linspace(0, 90, 120))
    c = np.column_stack((60 + 20 * np.cos(a), 30 + 20 * np.sin(a), np.zeros((len(a), 2))))
    c = np.vstack((_line([100, 10, 0, 0], c[0], 40)[:-1], c))
    lim = MotionLimits(speed=20, accel=20)
    timing = time_path(ROBOT, c, _stops(len(c)), lim)
    speed, acc, _ = _peaks(timing, 4000)
    assert acc <= 20
    assert speed.max() > 0.9 * np.sqrt(20 * 20)  # v^2 / r reaches the limit on the arc: about 20 cm/s


def test_the_robot_rests_at_every_stop() -> None:
    c = np.vstack((_line([20, 30, 0, 0], [60, 30, 0, 0], 80), _line([60, 30, 0, 0], [60, 50, 0, 0], 40)[1:]))
    stops = _stops(len(c))
    stops[80] = True
    timing = time_path(ROBOT, c, stops, MotionLimits())
    assert timing.x[timing.index[80]] == 0.0
    _, rates = timing.sample(np.array([timing.t[timing.index[80]]]))
    assert np.abs(rates).max() < 1e-9
    # two stops next to each other: the piece between them is still crossed, in finite time
    two = time_path(ROBOT, c[:3], np.array([True, True, True]), MotionLimits())
    assert np.isfinite(two.duration) and two.duration > 0
    assert _peaks(two)[1] <= 20
