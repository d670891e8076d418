"""robot.limits and robot.wheels: defaults, and limits that cannot be met rejected naming the field."""

from __future__ import annotations

import pytest

from drina.errors import InputError
from drina.scenario import parse_scenario
from drina.trajectory.limits import MotionLimits, Wheels, parse_drive

BASE = {
    "format": "drina-scenario/1",
    "robot": {"modules": 2, "side": 10},
    "map": {"size": [100, 60]},
    "start": {"x": 20, "y": 30, "q": [0, 0]},
    "goals": [{"x": 60, "y": 30, "q": [0, 0]}],
}


def _scenario(**robot: object) -> dict:
    return {**BASE, "robot": {**BASE["robot"], **robot}}


def test_defaults_are_a_smorphi_modules() -> None:
    drive = parse_scenario(BASE).drive
    assert drive.limits == MotionLimits(speed=20.0, accel=20.0, hinge_rate=30.0, hinge_accel=60.0)
    assert drive.wheels == Wheels(radius=3.0, base=7.0, track=7.0)


def test_given_values_are_read() -> None:
    drive = parse_scenario(_scenario(limits={"speed": 12.5, "hinge_rate": 45}, wheels={"radius": 2.4})).drive
    assert drive.limits.speed == 12.5 and drive.limits.hinge_rate == 45.0 and drive.limits.accel == 20.0
    assert drive.wheels.radius == 2.4 and drive.wheels.base == 7.0


@pytest.mark.parametrize(("section", "key", "value"), [
    ("limits", "speed", 0), ("limits", "speed", -3), ("limits", "hinge_rate", 0.0), ("limits", "accel", -1),
    ("limits", "hinge_accel", "fast"), ("wheels", "radius", 0), ("wheels", "base", float("inf")),
])
def test_limits_that_cannot_be_met_name_the_field(section: str, key: str, value: object) -> None:
    with pytest.raises(InputError) as err:
        parse_scenario(_scenario(**{section: {key: value}}))
    assert err.value.field == f"robot.{section}.{key}"


def test_unknown_fields_are_rejected() -> None:
    with pytest.raises(InputError, match="unknown field") as err:
        parse_drive({"speed": 10, "top_speed": 30})
    assert err.value.field == "robot.limits.top_speed"
    with pytest.raises(InputError):
        parse_drive(None, [1, 2])


def test_limits_built_in_python_are_checked_too() -> None:
    with pytest.raises(InputError) as err:
        MotionLimits(speed=-1.0)
    assert err.value.field == "robot.limits.speed"
    with pytest.raises(InputError):
        Wheels(track=0.0)
