"""What the robot's drives can do: the scenario's ``robot.limits`` and ``robot.wheels`` (see docs/trajectory.md).

drina's defaults are those of a Smorphi module: every module centre at most
20 cm/s, every hinge at most 30 degrees/s.  The acceleration limits and the
wheel geometry are drina's own defaults for a 10 cm module; give your
robot's figures in the scenario.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from drina.errors import InputError


@dataclass(frozen=True)
class MotionLimits:
    """Speed and acceleration bounds: cm/s and cm/s^2 for every module centre, deg/s and deg/s^2 for every hinge."""

    speed: float = 20.0
    accel: float = 20.0
    hinge_rate: float = 30.0
    hinge_accel: float = 60.0

    def __post_init__(self) -> None:
        for key in ("speed", "accel", "hinge_rate", "hinge_accel"):
            _positive({key: getattr(self, key)}, key, 0.0, "robot.limits")


@dataclass(frozen=True)
class Wheels:
    """A module's mecanum wheels (cm): wheel radius, ``base`` front-to-rear axle distance, ``track`` left-to-right."""

    radius: float = 3.0
    base: float = 7.0
    track: float = 7.0

    def __post_init__(self) -> None:
        for key in ("radius", "base", "track"):
            _positive({key: getattr(self, key)}, key, 0.0, "robot.wheels")


@dataclass(frozen=True)
class Drive:
    """Limits and wheels together: what a trajectory needs besides the path."""

    limits: MotionLimits = field(default_factory=MotionLimits)
    wheels: Wheels = field(default_factory=Wheels)


def _positive(d: dict, key: str, default: float, field_name: str) -> float:
    v = d.get(key, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise InputError(f"must be a finite number, got {v!r}", field=f"{field_name}.{key}")
    if v <= 0:
        raise InputError(f"must be positive (a limit of {v!r} cannot be met)", field=f"{field_name}.{key}")
    return float(v)


def _section(raw: Any, name: str, allowed: tuple[str, ...]) -> dict:
    if raw is None:
        return {}
    if not isinstance(raw, dict):
        raise InputError(f"must be a mapping (key: value), got {type(raw).__name__}", field=name)
    for k in raw:
        if k not in allowed:
            raise InputError(f"unknown field (allowed here: {', '.join(allowed)})", field=f"{name}.{k}")
    return raw


def parse_drive(limits: Any = None, wheels: Any = None) -> Drive:
    """Read ``robot.limits`` and ``robot.wheels`` (either may be None); every value must be positive."""
    lim = _section(limits, "robot.limits", ("speed", "accel", "hinge_rate", "hinge_accel"))
    whl = _section(wheels, "robot.wheels", ("radius", "base", "track"))
    d_lim, d_whl = MotionLimits(), Wheels()
    return Drive(
        MotionLimits(**{k: _positive(lim, k, getattr(d_lim, k), "robot.limits")
                        for k in ("speed", "accel", "hinge_rate", "hinge_accel")}),
        Wheels(**{k: _positive(whl, k, getattr(d_whl, k), "robot.wheels") for k in ("radius", "base", "track")}),
    )
