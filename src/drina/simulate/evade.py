"""Getting out of a known moving obstacle's way: the robot stands, and an obstacle's predicted motion comes to it.

An *escape* is a short way from the robot's state, driven as one motion from
rest to rest (timed by :func:`drina.trajectory.timing.time_path` under the
scenario's limits): back along the states the robot drove, or straight aside
(a translation in one of the eight grid directions, one grid cell a state,
its shape kept), or one step on along its plan.  Each is checked on the known
static map (every state and step, :class:`~drina.world.collision.CollisionChecker`)
and against every known moving obstacle at the times its steps are driven.

Of the escapes that end where the robot may then stand until the obstacles
stop (``stand`` seconds: :meth:`drina.simulate.drive.Simulation._stand_for`),
the one that gets there first is taken; failing any, the one that ends where
the next obstacle comes latest, if later than at the robot's state now.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from drina.problem import Problem
from drina.simulate.route import standing_conflict, step_footprints
from drina.trajectory.timing import time_path
from drina.world.collision import EPS, CollisionChecker
from drina.world.map import Map

#: The distances (cm) an escape aside tries, in order: the first that ends clear of the obstacles wins.
ASIDE_CM = (2.0, 4.0, 7.0, 10.0, 14.0, 19.0, 25.0, 32.0, 40.0, 50.0, 60.0)
#: The numbers of states an escape back along the states driven tries.
BACK_STATES = (1, 2, 4, 8, 12, 16, 24, 32, 40)
#: The eight grid directions of an escape aside.
DIRECTIONS = ((1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1))

State = tuple[float, float, np.ndarray]


@dataclass(frozen=True)
class Escape:
    """The states of an escape after the robot's own (``states[0]`` is the first step's end), their arrival times,
    how it goes (``back``, ``aside``, ``on``) and whether it ends where the robot may stand for ``stand`` seconds."""

    states: list[State]
    times: list[float]
    kind: str
    safe: bool
    #: when (roughly, from below) the first obstacle comes to the robot standing at the escape's end (inf: none)
    next_hit: float


class Evader:
    """The escapes of one problem's robot on its known map (rebuilt when the map's ``version`` changes)."""

    def __init__(self, problem: Problem) -> None:
        self.problem = problem
        self._checker: tuple[int, CollisionChecker] | None = None

    def checker(self, world: Map, version: int) -> CollisionChecker:
        """The exact checker of the known static map ``world`` (of that ``version``)."""
        if self._checker is None or self._checker[0] != version:
            self._checker = (version, CollisionChecker(self.problem.robot, world))
        return self._checker[1]

    def threat(self, state: State, t: float, known: list, span: float) -> tuple[int, float] | None:
        """The moving obstacle of ``known`` (pairs ``(index, MovingObstacle)``) that comes to the robot standing at
        ``state`` from ``t`` within ``span`` seconds, and (roughly, from below) when; None if none does."""
        x, y, q = state
        for h in (span / 16, span / 8, span / 4, span / 2, span):
            k = standing_conflict(self.problem, x, y, q, known, t, t + h)
            if k >= 0:
                return k, t + h / 2
        return None

    def timed(self, states: list[State], known: list, checker: CollisionChecker, t: float) -> list[float] | None:
        """The arrival times of ``states`` (the robot's first) driven from rest to rest from ``t``, if every step is
        clear of the known map and of the moving obstacles ``known`` at its time; else None."""
        xs = np.array([s[0] for s in states], dtype=float)
        ys = np.array([s[1] for s in states], dtype=float)
        qs = np.array([s[2] for s in states], dtype=float)
        if not np.all(checker.steps_valid(xs[:-1], ys[:-1], qs[:-1], xs[1:], ys[1:], qs[1:])):
            return None
        configs = np.column_stack((xs, ys, qs))
        configs[1:, 2] = configs[0, 2] + np.cumsum((np.diff(configs[:, 2]) + 180.0) % 360.0 - 180.0)
        timing = time_path(self.problem.robot, configs, np.zeros(len(states), dtype=bool), self.problem.drive.limits)
        times = t + timing.t[timing.index]
        hulls = step_footprints(self.problem, xs, ys, qs)
        for _, ob in known:
            sweeps = ob.sweeps(times[:-1], times[1:])
            if float(np.min(shapely.distance(hulls, sweeps[:, None]))) < self.problem.world.inflation + EPS:
                return None
        return [float(v) for v in times]

    def best(self, here: State, t: float, known: list, checker: CollisionChecker, *, trail: list[State],
             ahead: State | None, hit: float, stand: float, span: float) -> Escape | None:
        """The escape to take from ``here`` at ``t`` (see the module doc), or None when none improves on standing.

        ``trail`` holds the states driven (the robot's last), ``ahead`` the plan's next state (or None), ``hit``
        when the first obstacle comes to the robot where it stands, ``stand`` how long an escape's end must stay
        clear to be safe, ``span`` how far ahead a threat at an unsafe end is looked for.
        """
        found: list[Escape] = []
        for kind, ways in (("back", self._backs(trail)), ("on", [[here, ahead]] if ahead is not None else []),
                           ("aside", self._asides(here, checker))):
            for way in ways:  # shortest first: the first safe one of each kind is the best of its kind
                escape = self._tried(way, kind, t, known, checker, stand, span)
                if escape is not None:
                    found.append(escape)
                    if escape.safe:
                        break
        safe = [e for e in found if e.safe]
        if safe:
            return min(safe, key=lambda e: e.times[-1])
        better = [e for e in found if e.next_hit > hit + 1e-9]
        return max(better, key=lambda e: e.next_hit) if better else None

    def _tried(self, way: list[State], kind: str, t: float, known: list, checker: CollisionChecker, stand: float,
               span: float) -> Escape | None:
        times = self.timed(way, known, checker, t)
        if times is None:
            return None
        end, arrive = way[-1], times[-1]
        if standing_conflict(self.problem, end[0], end[1], end[2], known, arrive, arrive + stand) < 0:
            return Escape(way[1:], times[1:], kind, True, math.inf)
        there = self.threat(end, arrive, known, span)
        return Escape(way[1:], times[1:], kind, False, math.inf if there is None else there[1])

    @staticmethod
    def _backs(trail: list[State]) -> list[list[State]]:
        """Ways back along the states driven (``trail``, the robot's state last), shortest first."""
        return [[trail[-1 - b] for b in range(count + 1)] for count in BACK_STATES if count < len(trail)]

    def _asides(self, here: State, checker: CollisionChecker) -> list[list[State]]:
        """Straight ways aside in the eight grid directions, each as far as it stays clear of the known map (per
        direction the distances of ASIDE_CM), shortest first."""
        x, y, q = here
        res = self.problem.world.resolution
        top = max(1, int(round(ASIDE_CM[-1] / res)))
        cells = sorted({max(1, int(round(d / res))) for d in ASIDE_CM})
        steps = np.arange(top + 1, dtype=float)
        qs = np.repeat(np.asarray(q, dtype=float)[None, :], top + 1, axis=0)
        ways: list[tuple[int, list[State]]] = []
        for dx, dy in DIRECTIONS:
            xs, ys = x + dx * res * steps, y + dy * res * steps
            ok = checker.states_valid(xs, ys, qs)
            ok[1:] &= checker.steps_valid(xs[:-1], ys[:-1], qs[:-1], xs[1:], ys[1:], qs[1:])
            reach = int(np.argmin(ok)) - 1 if not ok.all() else top  # the last state of an unbroken clear run
            for c in cells:
                if c <= reach:
                    ways.append((c, [(float(xs[k]), float(ys[k]), qs[k]) for k in range(c + 1)]))
        return [w for _, w in sorted(ways, key=lambda cw: cw[0])]
