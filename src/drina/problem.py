"""A planning problem: robot, map, start, goals (waypoints) and the search's settings."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

from drina.robot import Robot
from drina.trajectory.limits import Drive
from drina.world.map import Map

if TYPE_CHECKING:
    from drina.simulate.obstacles import Surroundings


@dataclass(frozen=True)
class Pose:
    """A robot state: module 1's centre ``(x, y)`` and all angles ``q`` (degrees)."""

    x: float
    y: float
    q: tuple[float, ...]


@dataclass(frozen=True)
class Limits:
    """When a search gives up: wall-clock seconds and node expansions (for the whole mission)."""

    time_limit: float = 60.0
    max_expansions: int = 2_000_000


@dataclass(frozen=True)
class Problem:
    """Everything a planner needs. ``angle_step`` in degrees; the grid step is ``world.resolution``."""

    robot: Robot
    world: Map
    start: Pose
    goals: tuple[Pose, ...]
    limits: Limits = field(default_factory=Limits)
    angle_step: float = 5.0
    name: str = ""
    source: str = ""
    options: dict = field(default_factory=dict)
    #: what a correct planner answers, if the scenario says (``solved`` or ``no_path``; "" when unknown)
    expect: str = ""
    #: the family of a generated world (``drina generate``), "" for others
    world_family: str = ""
    #: The drives' limits and wheels (``robot.limits``, ``robot.wheels``): used by trajectories, not by the search.
    drive: Drive = field(default_factory=Drive)
    #: Every file the problem was read from (scenario, image, ROS map): outputs may not overwrite them.
    inputs: tuple[str, ...] = ()
    #: Unknown and moving obstacles and the sensor (``drina simulate``); None for a scenario without them.
    surroundings: Surroundings | None = None

    def with_settings(self, **changes: object) -> Problem:
        """A copy with some fields replaced (limits, angle_step, world, ...)."""
        return replace(self, **changes)
