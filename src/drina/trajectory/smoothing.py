"""Smoothing a plan in continuous space: shortcuts, then rounded corners, every step checked exactly.

A plan is a lattice path: its module traces are staircases and its hinges
may turn one way and back.  :func:`smooth_path` works on the configuration
``c = (x, y, q1, .., qn)`` (q1 unwrapped, so that it never jumps by 360):

1. **Shortcuts.**  Walking each leg of the plan (start to waypoint, waypoint
   to waypoint), from the current state it finds, by doubling and then
   bisecting, the farthest later state that a straight segment in
   configuration space reaches without collision and with no more module
   travel than the plan's own states in between.  Straight segments move
   every coordinate monotonically: staircases and needless hinge reversals
   are gone.  The pass runs again on the corners it left.
2. **Rounded corners.**  Each corner between two segments is replaced by a
   quadratic Bezier arc from a point before it to a point after it (the
   corner is the control point), so that the motion need not stop there.
   If the arc collides its reach is halved, up to three times; a corner that
   cannot be rounded stays and the robot stops at it.

Every piece is cut into sub-steps no larger than ``fraction`` of a planner
step (of ``map.resolution`` along each axis and of ``angle_step`` for each
angle) nor than :data:`MAX_SUBSTEP` (0.5 cm, 2.5 degrees), and each
sub-step is checked with the exact checker (:mod:`drina.world.collision`)
under the execution model of ``docs/kinematics.md`` (swept areas included),
and the whole result once more at the end.  A plan step that is not valid
cut into straight sub-steps is made as that model makes it (its move, then
each turn, the robot stopping in between).  The legs' first and last states
are the plan's, so start, waypoints and goal are reached exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from drina.costs import step_module_travel
from drina.plan import Plan
from drina.problem import Problem
from drina.world.collision import CollisionChecker

#: The largest sub-step (map units along each axis, degrees for each angle), whatever the planner's steps.
MAX_SUBSTEP = (0.5, 2.5)
#: How many times a corner's rounding arc is halved before the corner is kept.
ROUNDING_TRIES = 4


@dataclass
class SmoothPath:
    """A dense path in configuration space.

    ``configs`` has shape ``(K, n + 2)``: ``x, y, q1 .. qn`` (degrees, q1
    unwrapped).  ``stops[k]`` is True where the motion must come to rest
    (the ends, every waypoint, every corner that could not be rounded).
    ``segments`` holds ``(goal, first, last)`` indices into ``configs``.
    """

    configs: NDArray[np.float64]
    stops: NDArray[np.bool_]
    segments: list[tuple[int, int, int]]

    def to_plan(self, plan: Plan) -> Plan:
        """The path as a plan file (q1 wrapped to [-180, 180)): what :func:`drina.validate.validate_plan` reads."""
        c = self.configs
        q = c[:, 2:].copy()
        q[:, 0] = (q[:, 0] + 180.0) % 360.0 - 180.0
        stats = {"planner": "drina-smoothing", "smoothed_from": plan.stats.get("planner", "")}
        return Plan(plan.scenario, "solved", plan.robot, c[:, 0].copy(), c[:, 1].copy(), q,
                    list(self.segments), "", stats, source=plan.source)


def configs_of(plan: Plan) -> NDArray[np.float64]:
    """A plan's states as configurations ``(x, y, q1 unwrapped, q2 .. qn)``: shape ``(T, n + 2)``."""
    q = np.array(plan.qs, dtype=float)
    if len(q) > 1:
        d = (np.diff(q[:, 0]) + 180.0) % 360.0 - 180.0
        q[1:, 0] = q[0, 0] + np.cumsum(d)
    return np.column_stack((plan.xs, plan.ys, q))


class _Smoother:
    def __init__(self, problem: Problem, fraction: float) -> None:
        self.robot = problem.robot
        self.checker = CollisionChecker(problem.robot, problem.world)
        n = problem.robot.modules
        h = min(problem.world.resolution * fraction, MAX_SUBSTEP[0])
        a = min(problem.angle_step * fraction, MAX_SUBSTEP[1])
        self.step = np.array([h, h] + [a] * n)  # the largest sub-step per coordinate
        self.fallbacks = 0  # legs whose smoothed version failed its last check (the plan's own states used)

    # -- pieces ------------------------------------------------------------------
    def line(self, a: NDArray, b: NDArray) -> NDArray:
        """Sub-steps from a to b: shape ``(m, D)``, a excluded, b included."""
        m = max(1, int(math.ceil(float(np.max(np.abs(b - a) / self.step)) - 1e-9)))
        f = np.arange(1, m + 1)[:, None] / m
        return a + f * (b - a)

    def arc(self, a: NDArray, v: NDArray, b: NDArray) -> NDArray:
        """Sub-steps along the quadratic Bezier a -> b with control point v: ``(m, D)``, a excluded.

        A coordinate's rate along the curve is at most twice its larger change
        on either side of v, so ``m`` such sub-steps stay within the sub-step size.
        """
        m = max(2, int(math.ceil(float(np.max(2.0 * np.maximum(np.abs(v - a), np.abs(b - v)) / self.step)) - 1e-9)))
        t = np.arange(1, m + 1)[:, None] / m
        return (1 - t) ** 2 * a + 2 * t * (1 - t) * v + t**2 * b

    def chain_ok(self, start: NDArray, pts: NDArray) -> bool:
        """Whether every state of ``pts`` and every sub-step from ``start`` through them is valid."""
        if not bool(np.all(self.checker.states_valid(pts[:, 0], pts[:, 1], pts[:, 2:]))):
            return False
        prev = np.vstack((start[None], pts[:-1]))
        return bool(np.all(self.checker.steps_valid(prev[:, 0], prev[:, 1], prev[:, 2:], pts[:, 0], pts[:, 1], pts[:, 2:])))

    def travel(self, pts: NDArray) -> float:
        return float(step_module_travel(self.robot, pts[:, 0], pts[:, 1], pts[:, 2:]).sum())

    # -- 1. shortcuts ----------------------------------------------------------------
    def shortcut(self, way: NDArray) -> tuple[list[NDArray], set[int]]:
        """Corner points of a shortcut path through ``way`` (first and last kept).

        The second value holds the pieces (by the index of their first corner)
        that are a step of ``way`` which is not valid as a straight line: they
        are to be made as the execution model makes them (:meth:`sequential`).
        """
        own = np.concatenate(([0.0], np.cumsum([self.travel(np.vstack((a[None], self.line(a, b))))
                                                for a, b in zip(way, way[1:])])))
        corners, whole = [way[0]], set()
        i, last = 0, len(way) - 1
        while i < last:
            def fits(j: int, i: int = i) -> bool:
                pts = self.line(way[i], way[j])
                shorter = self.travel(np.vstack((way[i][None], pts))) <= own[j] - own[i] + 1e-9
                return shorter and self.chain_ok(way[i], pts)
            good, span, bad = i + 1, 2, None
            if not fits(good):
                whole.add(len(corners) - 1)
                span = 0
            while good < last and span:
                j = min(i + span, last)
                if fits(j):
                    good, span = j, span * 2
                else:
                    bad = j
                    break
            if bad is not None:
                while bad - good > 1:
                    mid = (good + bad) // 2
                    if fits(mid):
                        good = mid
                    else:
                        bad = mid
            corners.append(way[good])
            i = good
        return corners, whole

    def sequential(self, a: NDArray, b: NDArray) -> tuple[NDArray, list[bool]]:
        """A step made as the execution model makes it: its linear move, then each angle's turn in chain order.

        Each phase changes one thing only, so its sub-steps sweep exactly what
        the phase sweeps; the robot stops between phases.
        """
        pts, stops, here = [], [], a.copy()
        for group in [[0, 1]] + [[j] for j in range(2, len(a))]:
            nxt = here.copy()
            nxt[group] = b[group]
            if np.allclose(nxt, here, atol=1e-12):
                continue
            piece = self.line(here, nxt)
            pts.append(piece)
            stops.extend([False] * (len(piece) - 1) + [True])
            here = nxt
        return np.vstack(pts), stops

    # -- 2. rounded corners ----------------------------------------------------------
    def rounded(self, corners: list[NDArray], whole: set[int]) -> tuple[NDArray, NDArray]:
        """The dense path through the corners with each corner rounded where it can be, and its stops."""
        pts = [corners[0][None]]
        stops = [True]
        here = corners[0]
        for k in range(1, len(corners)):
            v = corners[k]
            if k - 1 in whole:  # the previous corner was kept (see below): here is corners[k - 1]
                piece, st = self.sequential(here, v)
                pts.append(piece)
                stops.extend(st)
                here = v
                continue
            if k < len(corners) - 1 and k not in whole:
                rounded = self._round(here, corners[k - 1], v, corners[k + 1])
                if rounded is not None:
                    piece, here = rounded
                    pts.append(piece)
                    stops.extend([False] * len(piece))
                    continue
            # keep the corner (the leg's end, next to a whole step, or not roundable): a stop there
            piece = self._straight(here, v)
            pts.append(piece)
            stops.extend([False] * (len(piece) - 1) + [True])
            here = v
        return np.vstack(pts), np.array(stops)

    def _round(self, here: NDArray, before: NDArray, v: NDArray, after: NDArray) -> tuple[NDArray, NDArray] | None:
        """A checked way from ``here`` round corner ``v`` (between ``before`` and ``after``), and where it ends.

        The straight way on from the arc's end to ``after`` is checked too: if
        the next corner cannot be rounded, that is the way the robot goes (the
        shortcut checked the segment cut into sub-steps from ``v``, and a cut
        from elsewhere on it is other states and other sweeps).
        """
        for reach in 0.5 ** np.arange(1, ROUNDING_TRIES + 1):
            a = v + reach * (before - v)  # past the previous corner's arc, which ends by mid-segment
            b = v + reach * (after - v)
            lead = self._straight(here, a)
            bend = self.arc(a, v, b)
            tail = self._straight(b, after)
            if ((len(lead) == 0 or self.chain_ok(here, lead)) and self.chain_ok(a, bend)
                    and (len(tail) == 0 or self.chain_ok(b, tail))):
                return (np.vstack((lead, bend)) if len(lead) else bend), b
        return None

    def _straight(self, a: NDArray, b: NDArray) -> NDArray:
        if np.allclose(a, b, atol=1e-12):
            return np.zeros((0, len(a)))
        return self.line(a, b)

    def leg(self, way: NDArray) -> tuple[NDArray, NDArray]:
        corners, whole = self.shortcut(way)
        if len(corners) > 2:  # a second pass over the corners the first one kept
            corners, whole = self.shortcut(np.array(corners))
        dense, stops = self.rounded(corners, whole)
        if len(dense) < 2 or not self.chain_ok(dense[0], dense[1:]):  # a last check of the whole leg
            self.fallbacks += 1
            dense, stops = self._fallback(way)
        return dense, stops

    def _fallback(self, way: NDArray) -> tuple[NDArray, NDArray]:
        """The plan's own steps, each made as the execution model makes it (the robot stops at every state)."""
        pts, stops = [way[0][None]], [True]
        for a, b in zip(way, way[1:]):
            piece, st = self.sequential(a, b)
            pts.append(piece)
            stops.extend(st)
        return np.vstack(pts), np.array(stops)


def smooth_path(plan: Plan, problem: Problem, *, fraction: float = 0.5) -> SmoothPath:
    """The motion of the plan's states smoothed in continuous space (see the module's description)."""
    if len(plan) == 0:
        raise ValueError("a plan without states cannot be smoothed")
    sm = _Smoother(problem, fraction)
    way = configs_of(plan)
    legs = plan.segments or [(0, 0, len(plan) - 1)]
    parts: list[NDArray] = [way[:1]]
    stops: list[NDArray] = [np.array([True])]
    segments = []
    at = 0
    for goal, first, last in legs:
        if last > first:
            dense, st = sm.leg(way[first:last + 1])
            parts.append(dense[1:])
            stops.append(st[1:])
            segments.append((goal, at, at + len(dense) - 1))
            at += len(dense) - 1
        else:
            segments.append((goal, at, at))
    configs = np.vstack(parts)
    # the plan's waypoints are exact: leg ends are copied, not recomputed
    return SmoothPath(configs, np.concatenate(stops), segments)


def hinge_reversals(configs: NDArray[np.float64]) -> int:
    """How many times any angle (q1 .. qn) changes its direction of turning, summed over the angles."""
    d = np.diff(np.asarray(configs)[:, 2:], axis=0)
    total = 0
    for col in d.T:
        s = np.sign(col[np.abs(col) > 1e-9])
        total += int(np.count_nonzero(s[1:] != s[:-1]))
    return total
