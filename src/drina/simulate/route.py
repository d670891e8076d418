"""A plan being driven: when the robot reaches each of its states, and where it may collide.

The timing is the trajectory package's (:func:`drina.trajectory.timing.time_path`):
the fastest motion along the plan's states under the scenario's
``robot.limits``, at rest where it starts (after a replanning or a wait the
robot starts from rest) and at each waypoint.  A state's time is that of the
timed motion at that state.

Each step's footprint, per module, is the convex hull of the points that
hold what the module sweeps in the step's phases
(:func:`drina.world.collision.motion_pieces`): a superset of the region it
covers during the step, whatever its timing inside the step.  A moving
obstacle conflicts with a step when the region it sweeps during the step's
time comes closer than the map's inflation to that footprint.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry import Polygon

from drina.kinematics import module_corners
from drina.plan import Plan
from drina.problem import Problem
from drina.trajectory.smoothing import configs_of
from drina.trajectory.timing import time_path
from drina.world.collision import EPS, CollisionChecker, motion_pieces
from drina.world.map import Map

#: Footprints are made for this many steps at a time.
CHUNK = 32
#: Colliding states fewer than this many states apart belong to one run (one detour gets round them).
BLOCK_GAP = 10


def step_footprints(problem: Problem, xs: NDArray, ys: NDArray, qs: NDArray) -> NDArray:
    """Per step a -> a+1 and module: a polygon holding what the module sweeps (shape ``(T - 1, n)``, objects)."""
    n = problem.robot.modules
    count = len(xs) - 1
    if count <= 0:
        return np.empty((0, n), dtype=object)
    ends = module_corners(problem.robot, xs, ys, qs)
    points = [np.concatenate((ends[:-1], ends[1:]), axis=-2)]  # (T-1, n, 8, 2)
    for piece in motion_pieces(problem.robot, xs[:-1], ys[:-1], qs[:-1], xs[1:], ys[1:], qs[1:]):
        extra = np.repeat(ends[:-1][:, :, :1], piece.points.shape[2], axis=2)  # filler: a corner already in
        extra[piece.index] = piece.points
        points.append(extra)
    pts = np.concatenate(points, axis=2).reshape(count * n, -1, 2)
    return shapely.convex_hull(shapely.multipoints(pts)).reshape(count, n)


@dataclass
class Route:
    """The states of a plan, from the robot's current state, with their footprints and predicted times."""

    plan: Plan
    #: the scenario's index of the plan's first goal
    first_goal: int
    problem: Problem
    #: per state, its predicted time (s): from the last state the robot left from rest, if it never waits again
    times: NDArray[np.float64]
    #: the state the robot rests at (its times counted from rest there), -1 when it is moving
    rest_at: int = -1
    #: the last state whose time is predicted: the later ones are timed when first needed, stop to stop
    timed_to: int = -1
    #: the steps' footprints (:func:`step_footprints`), made when first needed, CHUNK steps at a time
    _hulls: dict[int, NDArray] = field(default_factory=dict)
    #: the timings of stretches from rest to rest: ``(a, b)`` -> the times of states ``a..b`` from ``a``'s
    _pieces: dict[tuple[int, int], NDArray] = field(default_factory=dict)

    @classmethod
    def of(cls, plan: Plan, problem: Problem, first_goal: int, t: float) -> Route:
        route = cls(plan, first_goal, problem, np.full(len(plan), np.nan))
        route.retime(problem, 0, t)
        return route

    def hulls(self, steps: NDArray[np.intp]) -> NDArray:
        """The footprints of ``steps`` (shape ``(len(steps), n)``)."""
        p = self.plan
        for c in np.unique(steps // CHUNK):
            if c not in self._hulls:
                a, b = c * CHUNK, min((c + 1) * CHUNK + 1, len(p))
                self._hulls[c] = step_footprints(self.problem, p.xs[a:b], p.ys[a:b], p.qs[a:b])
        return np.stack([self._hulls[j // CHUNK][j % CHUNK] for j in steps]) if len(steps) else \
            np.empty((0, self.problem.robot.modules), dtype=object)

    def __len__(self) -> int:
        return len(self.plan)

    def retime(self, problem: Problem, i: int, t: float) -> None:
        """Predict the times of states ``i..`` when the robot leaves state ``i`` from rest at time ``t`` (the
        stretch to the next waypoint now, the later ones when first needed: :meth:`timed_until`)."""
        if self.rest_at == i:  # timed from rest there already: only later
            self.times[i:self.timed_to + 1] += t - self.times[i]
            return
        self.rest_at, self.timed_to = i, i
        self.times[i] = t
        self.times[i + 1:] = np.nan
        self._extend()

    def _extend(self) -> bool:
        """Time the stretch after ``timed_to``, to the next waypoint (where the robot rests, so that what comes
        after does not change it: the trajectory package's timing from rest to rest); False at the end."""
        a = self.timed_to
        if a >= len(self) - 1:
            return False
        ends = [last for _, _, last in self.plan.segments if last > a]
        b = min(ends) if ends else len(self) - 1
        piece = self._pieces.get((a, b))
        if piece is None:
            configs = configs_of(self.plan)[a:b + 1]
            timing = time_path(self.problem.robot, configs, np.zeros(len(configs), dtype=bool),
                               self.problem.drive.limits)
            piece = self._pieces[(a, b)] = timing.t[timing.index]
        self.times[a:b + 1] = self.times[a] + piece
        self.timed_to = b
        return True

    def timed_until(self, until: float) -> NDArray[np.float64]:
        """The states' times, predicted at least up to time ``until`` (or the end); NaN beyond."""
        while self.times[self.timed_to] < until and self._extend():
            pass
        return self.times

    def time_of(self, k: int) -> float:
        """State ``k``'s predicted time."""
        while self.timed_to < k and self._extend():
            pass
        return float(self.times[k])

    def times_from_rest(self, problem: Problem, i: int, t: float, until: float) -> NDArray[np.float64]:
        """The states' times (up to time ``until`` at least) if the robot left state ``i`` from rest at time ``t``;
        the route's own are kept."""
        if self.rest_at == i:
            return self.timed_until(until - t + self.times[i]) + (t - self.times[i])
        saved = self.times.copy(), self.rest_at, self.timed_to
        self.retime(problem, i, t)
        out = self.timed_until(until).copy()
        self.times, self.rest_at, self.timed_to = saved
        return out

    def leg_goal(self, state: int) -> int:
        """The scenario goal whose leg holds ``state`` (the last goal when past them all)."""
        for g, _, last in self.plan.segments:
            if last >= state:
                return g + self.first_goal
        return self.plan.segments[-1][0] + self.first_goal

    def spliced(self, new: Plan, goal: int, upto: int) -> Plan:
        """``new`` (from the robot's state through scenario goals ``goal..upto``) followed by this route's own way
        on from goal ``upto`` through the goals after it."""
        end = self.goal_end(upto)
        old = self.plan
        shift = len(new) - 1 - end
        segments = list(new.segments)
        segments += [(g + self.first_goal - goal, a + shift, b + shift) for g, a, b in old.segments
                     if g + self.first_goal > upto]
        return replace(new, xs=np.concatenate((new.xs, old.xs[end + 1:])), ys=np.concatenate((new.ys, old.ys[end + 1:])),
                       qs=np.concatenate((new.qs, old.qs[end + 1:])), segments=segments)

    def repaired(self, i: int, a: int, way: Plan, m: int, goal: int) -> Plan:
        """This route's states ``i`` to ``a`` (without ``a``), then ``way`` (from state ``a``, or from elsewhere when
        ``i == a``: the robot's state off the route), then the route after state ``m`` (where ``way`` ends), its
        segments numbered from scenario goal ``goal``.  No goal lies strictly between ``a`` and ``m``."""
        old = self.plan
        tail = (a - i) + len(way) - 1 - m  # an old state k >= m is new state k + tail

        def new(k: int) -> int:
            return k - i if k <= a else k + tail

        segments = [(g + self.first_goal - goal, max(new(f), 0), new(last)) for g, f, last in old.segments
                    if g + self.first_goal >= goal]
        return replace(way, xs=np.concatenate((old.xs[i:a], way.xs, old.xs[m + 1:])),
                       ys=np.concatenate((old.ys[i:a], way.ys, old.ys[m + 1:])),
                       qs=np.concatenate((old.qs[i:a], way.qs, old.qs[m + 1:])), segments=segments)

    def leg_of(self, state: int) -> tuple[int, int]:
        """The first and the last state of the leg (segment) that holds ``state`` (past every goal: the last leg)."""
        for _, first, last in self.plan.segments:
            if last >= state:
                return first, last
        _, first, last = self.plan.segments[-1]
        return first, last

    def goal_end(self, goal: int) -> int:
        """The state that reaches scenario goal ``goal`` (an index into this route), or -1."""
        for g, _, last in self.plan.segments:
            if g + self.first_goal == goal:
                return last
        return -1

    def static_conflict(self, problem: Problem, i: int, obstacles: list[Polygon]) -> tuple[int, int]:
        """The first state at or after ``i`` (or step ending there) that collides with one of ``obstacles``, and
        the last of the run of such states it begins (runs less than BLOCK_GAP states apart are one);
        ``(-1, -1)`` if none does."""
        if not obstacles or i >= len(self):
            return -1, -1
        w = problem.world
        only = Map(w.width, w.height, tuple(obstacles), w.resolution, w.inflation)
        checker = CollisionChecker(problem.robot, only)
        p = self.plan
        ok = checker.states_valid(p.xs[i:], p.ys[i:], p.qs[i:])
        if len(p) - i > 1:
            ok[1:] &= checker.steps_valid(p.xs[i:-1], p.ys[i:-1], p.qs[i:-1], p.xs[i + 1:], p.ys[i + 1:], p.qs[i + 1:])
        bad = np.flatnonzero(~ok)
        if not len(bad):
            return -1, -1
        breaks = np.flatnonzero(np.diff(bad) >= BLOCK_GAP)
        return int(bad[0]) + i, int(bad[breaks[0]] if len(breaks) else bad[-1]) + i

    def moving_conflict(self, problem: Problem, i: int, moving: list, until: float,
                        times: NDArray[np.float64] | None = None) -> tuple[int, int]:
        """The first step ``j >= i`` starting before ``until`` whose footprint a moving obstacle of ``moving``
        (pairs ``(index, MovingObstacle)``) comes within the inflation of, during the step's time, and that
        obstacle's index; ``(-1, -1)`` if none.  ``times``: the states' times, if not the route's own."""
        if not moving or i >= len(self) - 1:
            return -1, -1
        t = self.timed_until(until) if times is None else times
        known = int(np.flatnonzero(~np.isnan(t))[-1])  # the last state timed
        last = int(np.searchsorted(t[:known + 1], until, side="right"))
        steps = np.arange(i, min(max(last, i + 1), known))
        infl = problem.world.inflation
        hulls = self.hulls(steps)
        first = None
        for k, ob in moving:
            sweeps = ob.sweeps(t[steps], t[steps + 1])
            d = shapely.distance(hulls, sweeps[:, None])
            hit = d < infl - EPS
            if infl == 0:
                hit |= shapely.area(shapely.intersection(hulls, sweeps[:, None])) > EPS
            rows = np.flatnonzero(hit.any(axis=1))
            if len(rows) and (first is None or steps[rows[0]] < first[0]):
                first = (int(steps[rows[0]]), int(k))
        return first if first is not None else (-1, -1)


def standing_conflict(problem: Problem, x: float, y: float, q: NDArray, moving: list, t0: float, t1: float) -> int:
    """The moving obstacle (of pairs ``(index, MovingObstacle)``) that comes within the inflation of the robot
    standing at ``(x, y, q)`` during ``[t0, t1]``, or -1."""
    squares = shapely.polygons(module_corners(problem.robot, x, y, np.asarray(q, dtype=float)))
    for k, ob in moving:
        sweep = ob.sweep(t0, t1)
        if float(np.min(shapely.distance(squares, sweep))) < problem.world.inflation - EPS or \
                float(np.max(shapely.area(shapely.intersection(squares, sweep)))) > EPS:
            return int(k)
    return -1


def standing_clear(problem: Problem, xs: NDArray, ys: NDArray, qs: NDArray, moving: list, t0: NDArray,
                   t1: NDArray) -> NDArray[np.bool_]:
    """For each state ``k`` (``xs[k], ys[k], qs[k]``), whether every moving obstacle of ``moving`` keeps the
    inflation from the robot standing there during ``[t0[k], t1[k]]`` (:func:`standing_conflict`, for many)."""
    ok = np.ones(len(xs), dtype=bool)
    if not len(xs):
        return ok
    squares = shapely.polygons(module_corners(problem.robot, np.asarray(xs, dtype=float), np.asarray(ys, dtype=float),
                                              np.asarray(qs, dtype=float)))  # (m, n)
    infl = problem.world.inflation
    for _, ob in moving:
        sweeps = ob.sweeps(t0, t1)[:, None]
        ok &= np.min(shapely.distance(squares, sweeps), axis=1) >= infl - EPS
        ok &= np.max(shapely.area(shapely.intersection(squares, sweeps)), axis=1) <= EPS
    return ok
