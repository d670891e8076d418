"""What the robot knows, and when: the map as planned on, grown by what the sensor finds.

The robot starts knowing the scenario's ``map.obstacles`` (and rasters).
At every state it senses: an unknown or moving obstacle becomes known once
any part of it is within ``sensor.range`` of any module centre (a moving
obstacle at its place at that time; from then on its motion is known and
predicted).  A known map is a :class:`~drina.world.map.Map`; its
``version`` changes with every obstacle sensed.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry import Polygon

from drina.kinematics import module_centres
from drina.problem import Problem
from drina.simulate.obstacles import Surroundings
from drina.world.map import Map


@dataclass(frozen=True)
class Sensed:
    """One obstacle sensed: ``kind`` ``unknown`` or ``moving``, its index in the scenario's list, the time (s)."""

    kind: str
    index: int
    t: float


class Knowledge:
    """The obstacles known so far, of one problem."""

    def __init__(self, problem: Problem) -> None:
        self.problem = problem
        self.surroundings: Surroundings = problem.surroundings or Surroundings()
        self.known_unknown: list[int] = []
        self.known_moving: list[int] = []
        self.version = 0
        self._static = problem.world

    def sense(self, x: float, y: float, q: NDArray[np.float64], t: float) -> list[Sensed]:
        """Sense at state ``(x, y, q)`` at time ``t``: the obstacles that became known (in scenario order)."""
        s = self.surroundings
        reach = s.sensor.range
        robot = self.problem.robot
        # no module centre is farther than this from module 1's: obstacles beyond it need no closer look
        span = robot.modules * robot.side * 1.5
        found = []
        centres = None
        for kind, polys, known in (("unknown", s.unknown, self.known_unknown),
                                   ("moving", [m.at(t) for m in s.moving], self.known_moving)):
            todo = [i for i in range(len(polys)) if i not in known]
            if todo:
                far = shapely.distance(np.asarray([polys[i] for i in todo], dtype=object), shapely.points(x, y))
                todo = [i for i, d in zip(todo, far, strict=True) if d <= reach + span]
            if not todo:
                continue
            if centres is None:
                centres = shapely.multipoints(module_centres(robot, x, y, np.asarray(q, dtype=float)))
            d = shapely.distance(np.asarray([polys[i] for i in todo], dtype=object), centres)
            for i, di in zip(todo, d, strict=True):
                if di <= reach:
                    known.append(i)
                    found.append(Sensed(kind, i, t))
        if any(f.kind == "unknown" for f in found):
            self._static = replace(self.problem.world,
                                   obstacles=self.problem.world.obstacles + tuple(s.unknown[i] for i in self.known_unknown))
        if found:
            self.version += 1
        return found

    @property
    def static_map(self) -> Map:
        """The scenario's map with the unknown obstacles sensed so far (no moving ones)."""
        return self._static

    def moving_sweeps(self, t0: float, t1: float) -> list[tuple[int, Polygon]]:
        """Each known moving obstacle's index and the region it sweeps in ``[t0, t1]``."""
        return [(i, self.surroundings.moving[i].sweep(t0, t1)) for i in self.known_moving]


def true_map(problem: Problem) -> Map:
    """The map as it truly is, unknown obstacles included (moving ones are not: they have no one place)."""
    s = problem.surroundings
    if s is None or not s.unknown:
        return problem.world
    return replace(problem.world, obstacles=problem.world.obstacles + tuple(s.unknown))
