"""The drive loop of ``drina simulate``: plan on what is known, drive, sense, replan when the plan is no longer safe.

1. The first plan is made on the known map (the scenario's ``map.obstacles``)
   before any sensing.
2. At every state, the first time at the start, the robot senses
   (:class:`~drina.simulate.sensing.Knowledge`).  An obstacle sensed is
   checked against the rest of the plan; a known moving obstacle is
   predicted along its motion over ``sensor.horizon`` seconds and checked
   against the steps the robot makes in that time, at their times
   (:class:`~drina.simulate.route.Route`).
3. When the rest of the plan conflicts, the robot replans from its current
   state (every plan after the first counts in ``replans``), mending the plan
   where it can: a detour round the states that conflict, planned in a window
   of the map (:mod:`drina.simulate.local`), else the legs that conflict; for
   a moving obstacle it first waits, if waiting lets it drive on.  The map it
   plans on is the known one, with each known moving obstacle's sweep over
   the horizon as an obstacle (a shorter sweep for one that would otherwise
   cover the robot or a goal, down to none).  Planners are kept per known
   map (:class:`PlannerCache`), so that a replanning on a map already
   planned on reuses its preparation.
4. A step is driven only when it is clear of every known obstacle: of the
   static ones by the plan (made on a map holding them), of the moving ones
   at the step's time.  When the next step is not clear, or no plan gets
   past the moving obstacles, the robot waits (``tick`` seconds at a time,
   at most ``max_wait`` in a row) and tries again, getting out of a moving
   obstacle's way when it comes to the robot (:mod:`drina.simulate.evade`).
   When no path remains on the known map, or a planning call reaches its
   limit, it stops and says why.

Planning time is not simulated time: the simulated clock advances by the
motion's timing and the waits only, so that a run is the same on any machine
(the wall-clock time of each replanning is reported in ``replan_s``).
"""

from __future__ import annotations

import time
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import shapely

from drina.errors import InputError
from drina.kinematics import module_corners
from drina.plan import Plan
from drina.planner import Planner
from drina.problem import Pose, Problem
from drina.search.base import LIMIT_REACHED, NO_PATH, SOLVED
from drina.simulate.evade import Evader
from drina.simulate.local import back_in_map, in_window, shifted, window_margin, window_rect
from drina.simulate.route import Route, standing_clear, standing_conflict
from drina.simulate.sensing import Knowledge
from drina.world.map import Map

#: A simulated run's planner name in its plan file's ``stats.planner``.
PLANNER_NAME = "drina-simulate"
#: The waits (s) tried before replanning for a moving obstacle (up to ``Settings.wait_first``).
WAITS = (0.5, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 10.0, 15.0, 20.0, 30.0)


@dataclass(frozen=True)
class Settings:
    """How a run is driven: each planning call's ``time_limit`` (s), the wait ``tick`` (s), at most ``max_wait``
    seconds of waiting in a row, at most ``max_time`` simulated seconds in all."""

    time_limit: float = 60.0
    tick: float = 0.25
    max_wait: float = 60.0
    max_time: float = 3600.0
    #: Planners kept (one per known map).
    planners: int = 4
    #: A plan that meets a moving obstacle is not replanned when waiting at most this long (s) clears it.
    wait_first: float = 10.0
    #: At most one replanning for moving obstacles alone in this many simulated seconds (sensing a new
    #: obstacle on the plan replans at once).
    replan_every: float = 2.0
    #: The time limit (s) of a planning call while a known obstacle moves: a call that finds no way in it
    #: is not final (the obstacles move on), the robot waits and tries again.
    moving_time_limit: float = 0.25
    #: The robot steps out of the way when a moving obstacle would come to it within this many seconds.
    evade_within: float = 5.0
    #: A sensed obstacle on the plan: first a detour from this many states before the first state that meets it
    #: to this many after the last (within their leg), planned in a window with at most ``detour_time_limit`` s.
    rejoin: int = 15
    detour_time_limit: float = 0.2
    #: The robot stops only where the moving obstacles leave it alone until they stop, or for this many
    #: horizons (obstacles that move for ever).
    stand_horizons: float = 6.0


class PlannerCache:
    """One :class:`~drina.planner.Planner` per known map (its obstacles), the most recent ``size`` kept."""

    def __init__(self, problem: Problem, size: int) -> None:
        self.problem = problem
        self.size = size
        self._planners: OrderedDict[tuple, Planner] = OrderedDict()
        self.made = self.reused = 0

    def get(self, world: Map) -> Planner:
        key = tuple(o.wkb for o in world.obstacles)
        hit = self._planners.get(key)
        if hit is not None:
            self._planners.move_to_end(key)
            self.reused += 1
            return hit
        planner = self.fresh(world)
        self._planners[key] = planner
        while len(self._planners) > self.size:
            self._planners.popitem(last=False)
        return planner


    def fresh(self, world: Map) -> Planner:
        """A Planner for ``world``, not kept (a window's: no later query is made on the same one)."""
        options = {k: v for k, v in self.problem.options.items() if k != "engine"}
        self.made += 1
        return Planner(self.problem.robot, world, engine=self.problem.options.get("engine") or "fast",
                       angle_step=self.problem.angle_step, **options)


@dataclass(frozen=True)
class Fix:
    """What a replanning mends: the route ``old``, its states ``first`` to ``last`` no longer safe (``first`` -1:
    unknown), and the robot's state on it (``at``; None when the robot left it to get out of an obstacle's way)."""

    old: Route
    first: int
    last: int
    at: int | None


@dataclass
class Driven:
    """The states driven so far, with the time each was reached and left."""

    xs: list[float] = field(default_factory=list)
    ys: list[float] = field(default_factory=list)
    qs: list[np.ndarray] = field(default_factory=list)
    times: list[list[float]] = field(default_factory=list)

    def add(self, x: float, y: float, q: np.ndarray, t: float) -> None:
        self.xs.append(float(x))
        self.ys.append(float(y))
        self.qs.append(np.asarray(q, dtype=float))
        self.times.append([t, t])

    def __len__(self) -> int:
        return len(self.xs)


class Simulation:
    """One run of a problem with surroundings (see the module doc); :meth:`run` returns the driven plan."""

    def __init__(self, problem: Problem, settings: Settings = Settings(),
                 on_event: Callable[[dict[str, Any]], None] | None = None) -> None:
        self.problem = problem
        self.settings = settings
        self.on_event = on_event
        self.knowledge = Knowledge(problem)
        self.planners = PlannerCache(problem, settings.planners)
        self.driven = Driven()
        self.events: list[dict[str, Any]] = []
        self.replan_s: list[float] = []
        self.replan_cpu_s: list[float] = []  # the processor time of each (this thread's: a loaded machine's waits left out)
        self.plans = 0
        self.expansions = 0
        self.t = 0.0
        self.goal = 0  # the next goal to reach (scenario index)
        self.i = 0  # the robot's state in the route
        self.route: Route | None = None
        self.segments: list[tuple[int, int, int]] = []
        self.status, self.message = SOLVED, ""
        self.waited = 0.0
        self._replan_after = -1.0  # no replanning for moving obstacles alone before this time (s)
        self._failure: tuple[str, str, bool] = (SOLVED, "", False)  # the last failed planning: status, why, moving
        self.trail: list[tuple[float, float, np.ndarray]] = []  # the way back: the states driven forward
        self.evader = Evader(problem)
        #: the plan the robot left (got out of an obstacle's way, or it meets a sensed obstacle) and the last of its
        #: states no longer to be driven: a replanning plans the way back onto it, or its leg, and keeps the rest
        self._left: Fix | None = None
        self._unchecked: list[int] = []  # static obstacles sensed and not yet checked against the plan

    # -- events --------------------------------------------------------------------------
    def event(self, what: str, message: str, **fields: Any) -> None:
        e = {"t": round(self.t, 6), "state": max(len(self.driven) - 1, 0), "event": what, **fields, "message": message}
        self.events.append(e)
        if self.on_event is not None:
            self.on_event(e)

    # -- where the robot is --------------------------------------------------------------
    def _here(self) -> tuple[float, float, np.ndarray]:
        return self.driven.xs[-1], self.driven.ys[-1], self.driven.qs[-1]

    def _goal_label(self, g: int) -> str:
        return f"goal {g + 1} of {len(self.problem.goals)}"

    # -- planning --------------------------------------------------------------------------
    def _horizon_sweeps(self, x: float, y: float, q: np.ndarray) -> list[shapely.Geometry]:
        """Each known moving obstacle's sweep over the horizon, shortened so as to leave the robot and the goals free."""
        s = self.knowledge.surroundings
        keep = [shapely.polygons(module_corners(self.problem.robot, x, y, q))]
        for g in self.problem.goals[self.goal:]:
            keep.append(shapely.polygons(module_corners(self.problem.robot, g.x, g.y, np.asarray(g.q))))
        free = shapely.union_all(np.concatenate(keep))
        room = self.problem.world.inflation + 1e-6
        sweeps = []
        for k in self.knowledge.known_moving:
            if not s.moving[k].moves_after(self.t):  # it has stopped: an obstacle like any other
                sweeps.append(s.moving[k].at(self.t))
                continue
            for h in [s.sensor.horizon / 2**e for e in range(5)] + [0.0]:
                sweep = s.moving[k].sweep(self.t, self.t + h)
                if shapely.distance(sweep, free) >= room:
                    sweeps.append(sweep)
                    break
            # else it is at the robot or a goal now: left to the check of each step at its time
        return sweeps

    def plan(self, reason: str, fix: Fix | None = None, local: bool = False) -> bool:
        """Plan from the current state (or the start) through the goals left; whether a plan was made.

        With ``fix`` (a route whose states up to ``fix.last`` are no longer safe), only the way to the end of
        that state's leg is planned again, and the old route's way on from there is kept (it is checked as the
        rest of the route always is).  With ``local``, a detour round the states that are no longer safe, back
        onto the old route, is tried first (:meth:`_detour`).
        """
        old = fix.old if fix is not None else None
        conflict = fix.last if fix is not None else -1
        first = self.plans == 0
        started, cpu = time.perf_counter(), time.thread_time()
        if first:
            x, y, q = self.problem.start.x, self.problem.start.y, np.asarray(self.problem.start.q, dtype=float)
            sweeps: list = []
        else:
            x, y, q = self._here()
            sweeps = self._horizon_sweeps(x, y, q)
        static = self.knowledge.static_map
        world = replace(static, obstacles=static.obstacles + tuple(sweeps)) if sweeps else static
        upto = old.leg_goal(conflict) if old is not None and conflict >= 0 else len(self.problem.goals) - 1
        goals = list(self.problem.goals[self.goal:upto + 1])
        detour = self._detour(fix, world, (x, y, q)) if local and fix is not None and not first else None
        try:
            if detour is not None:
                result = detour
            else:
                result = self.planners.get(world).solve(
                    Pose(float(x), float(y), tuple(float(v) for v in q)), goals, time_limit=self._time_limit(),
                    max_expansions=self.problem.limits.max_expansions, name=self.problem.name)
        except InputError as exc:
            if first:
                raise exc.located(file=self.problem.source) from None
            result = None
            why = exc.problem
            if exc.field.startswith("goals["):
                g = self.goal + int(exc.field.removeprefix("goals[").split("]")[0])
                why = f"{self._goal_label(g)} is no longer reachable: it {exc.problem.removeprefix('the pose ')}"
        self.plans += 1
        if result is not None:
            self.expansions += int(result.stats.get("expansions", 0))
            if result.solved:
                if detour is None and old is not None and upto < len(self.problem.goals) - 1:
                    result = old.spliced(result, self.goal, upto)
                self.route = Route.of(result, self.problem, self.goal, self.t)
                self.i = 0
        latency = time.perf_counter() - started
        if not first:
            self.replan_s.append(round(latency, 6))
            self.replan_cpu_s.append(round(time.thread_time() - cpu, 6))
        solved = result is not None and result.solved
        status = result.status if result is not None else NO_PATH
        if result is not None and not solved:
            why = result.message or status
        text = f"{'planned' if first else 'replanned'} ({reason}): {status}"
        if not solved:
            text += f" ({why})"
        self.event("planned" if first else "replanned", text + f" in {1000 * latency:.0f} ms", reason=reason,
                   status=status, latency_s=round(latency, 6), moving_sweeps=len(sweeps), detour=detour is not None)
        if not solved:
            s = self.knowledge.surroundings
            self._failure = (status, why, any(s.moving[k].moves_after(self.t) for k in self.knowledge.known_moving))
        return solved

    def _detour(self, fix: Fix, world: Map, here: tuple) -> Plan | None:
        """The old route mended round its states that are no longer safe: from ``rejoin`` states before the first
        of them (the robot's state at the earliest; the robot's state when it is off the route) to ``rejoin``
        states after the last, within their leg (:meth:`_way_to`); None when there is none (the leg is then
        planned again)."""
        old, rejoin = fix.old, self.settings.rejoin
        if fix.at is None:  # off the route: back onto it, before the next goal
            a = i = fix.last
            first, last = old.leg_of(a)
            start = Pose(float(here[0]), float(here[1]), tuple(float(v) for v in here[2]))
        else:
            i = fix.at
            first, last = old.leg_of(max(fix.first, i))
            if old.leg_of(fix.last) != (first, last) or fix.first <= i:
                return None  # the states to mend span a goal, or begin at the robot's
            a = max(i, fix.first - rejoin, first)
            p = old.plan
            start = Pose(float(p.xs[a]), float(p.ys[a]), tuple(float(v) for v in p.qs[a]))
        m = min(fix.last + rejoin, last)
        if m <= a:
            return None
        p = old.plan
        target = Pose(float(p.xs[m]), float(p.ys[m]), tuple(float(v) for v in p.qs[m]))
        way = self._way_to(world, start, target)
        return old.repaired(i, a, way, m, self.goal) if way is not None else None

    def _way_to(self, world: Map, start: Pose, target: Pose) -> Plan | None:
        """A way from ``start`` to ``target`` on ``world`` planned in a window about them (:mod:`drina.simulate.local`;
        the whole map for a raster map), with at most ``detour_time_limit`` seconds; None if none was found."""
        limit = min(self._time_limit(), self.settings.detour_time_limit)
        corner = (0.0, 0.0)
        if world.raster is None:
            rect = window_rect(self.problem, world, [start, target], window_margin(self.problem))
            world, corner = in_window(world, rect)
            planner = self.planners.fresh(world)
        else:
            planner = self.planners.get(world)
        try:
            way = planner.solve(shifted(start, corner), [shifted(target, corner)], time_limit=limit,
                                name=self.problem.name)
        except InputError:
            return None  # the state to rejoin lies in what was sensed
        self.expansions += int(way.stats.get("expansions", 0))
        return back_in_map(way, corner) if way.solved else None

    def _time_limit(self) -> float:
        """A planning call's time limit: ``time_limit``; ``moving_time_limit`` while a known obstacle moves."""
        s = self.knowledge.surroundings
        if any(s.moving[k].moves_after(self.t) for k in self.knowledge.known_moving):
            return min(self.settings.time_limit, self.settings.moving_time_limit)
        return self.settings.time_limit

    # -- sensing and checking ----------------------------------------------------------------
    def sense(self) -> list:
        x, y, q = self._here()
        found = self.knowledge.sense(x, y, q, self.t)
        for f in found:
            name = "map.unknown_obstacles" if f.kind == "unknown" else "map.moving_obstacles"
            self.event("sensed", f"sensed {name}[{f.index}]", kind=f.kind, obstacle=f.index)
        return found

    def conflict(self, found: list) -> tuple[str, bool, int, int]:
        """Why the rest of the route is no longer safe ("" if it is), whether a static obstacle is the reason,
        and the route's first and last state that must be planned again (-1 if not known)."""
        r = self.route
        self._unchecked += [f.index for f in found if f.kind == "unknown"]
        if r is None:  # checked against the plan made next (which may keep some of the plan it left)
            return "no plan", False, -1, -1
        s = self.knowledge.surroundings
        new_static = [s.unknown[i] for i in self._unchecked]
        self._unchecked = []
        j, last = r.static_conflict(self.problem, self.i, new_static)
        if j >= 0:  # a detour round the first run of states that meet it, else that run's leg planned again
            return f"the plan meets a sensed obstacle at its state {j - self.i} ahead", True, j, last
        moving = [(k, s.moving[k]) for k in self.knowledge.known_moving]
        j, k = r.moving_conflict(self.problem, self.i, moving, self.t + s.sensor.horizon)
        if j >= 0:
            why = f"map.moving_obstacles[{k}] is predicted on the plan {r.times[j] - self.t:.2f} s ahead"
            return why, False, -1, j + 1
        return "", False, -1, -1

    # -- moving ----------------------------------------------------------------------------
    def step(self) -> None:
        r = self.route
        assert r is not None
        self.i += 1
        self.t = r.time_of(self.i)
        p = r.plan
        self.driven.add(p.xs[self.i], p.ys[self.i], p.qs[self.i], self.t)
        self.trail.append((float(p.xs[self.i]), float(p.ys[self.i]), np.asarray(p.qs[self.i], dtype=float)))
        self.waited = 0.0

    def evade(self) -> bool:
        """When a known moving obstacle is about to come to the standing robot (within ``evade_within``
        seconds): get out of its way, back along the states driven, aside, or one step on
        (:class:`~drina.simulate.evade.Evader`); whether the robot moved."""
        s = self.knowledge.surroundings
        known = [(k, s.moving[k]) for k in self.knowledge.known_moving]
        if not known:
            return False
        here = self._here()
        span = self.settings.evade_within
        threat = self.evader.threat(here, self.t, known, span)
        if threat is None:
            return False
        k, hit = threat
        r = self.route
        ahead = None
        if r is not None and self.i + 1 < len(r):
            p = r.plan
            ahead = (float(p.xs[self.i + 1]), float(p.ys[self.i + 1]), np.asarray(p.qs[self.i + 1], dtype=float))
        checker = self.evader.checker(self.knowledge.static_map, self.knowledge.version)
        stand = self._stand_for([(j, ob) for j, ob in known if ob.moves_after(self.t)])
        escape = self.evader.best(here, self.t, known, checker, trail=self.trail, ahead=ahead, hit=hit, stand=stand,
                                  span=span)
        if escape is None:
            return False
        for state, arrive in zip(escape.states, escape.times, strict=True):
            if escape.kind == "back":
                self.trail.pop()
            else:
                self.trail.append(state)
            self.t = arrive
            self.driven.add(state[0], state[1], state[2], self.t)
        if escape.kind == "on" and r is not None:
            self.i += 1
            r.retime(self.problem, self.i, self.t)
        else:
            if r is not None:
                self._left = Fix(r, self.i, self.i, None)
            self.route = None  # off the plan: the next one starts here
            self._replan_after = self.t
        how = {"back": f"stepped {len(escape.states)} back", "aside": f"moved {len(escape.states)} steps aside",
               "on": "stepped on"}[escape.kind]
        self.event("evaded", f"{how}: map.moving_obstacles[{k}] comes to the robot", obstacle=k, how=escape.kind,
                   safe=escape.safe)
        return True

    def wait(self, why: str) -> bool:
        """Stand still for a tick; False when the robot has waited too long (the run stops)."""
        s = self.knowledge.surroundings
        x, y, q = self._here()
        t0, t1 = self.t, self.t + self.settings.tick
        k = standing_conflict(self.problem, x, y, q, [(k, s.moving[k]) for k in self.knowledge.known_moving], t0, t1)
        if k >= 0:
            self.event("warning", f"map.moving_obstacles[{k}] comes within the inflation of the standing robot",
                       obstacle=k)
        if self.waited == 0.0:
            self.event("waiting", f"waiting: {why}")
        self.t = t1
        self.waited += self.settings.tick
        self.driven.times[-1][1] = self.t
        if self.route is not None:
            self.route.retime(self.problem, self.i, self.t)
        if self.waited >= self.settings.max_wait:
            self.stop(NO_PATH, f"no path remains: {why} for {self.settings.max_wait:g} s")
            return False
        return True

    def stop(self, status: str, message: str) -> None:
        self.status, self.message = status, message
        self.event("stopped", message, status=status)

    def reached(self) -> bool:
        """Note the goals the robot is at; whether the mission is done."""
        r = self.route
        while r is not None and self.goal < len(self.problem.goals) and r.goal_end(self.goal) == self.i:
            first = self.segments[-1][2] if self.segments else 0
            self.segments.append((self.goal, first, len(self.driven) - 1))
            self.event("reached", f"reached {self._goal_label(self.goal)}", goal=self.goal)
            self.goal += 1
        return self.goal == len(self.problem.goals)

    def run(self) -> Plan:
        if not self.plan("the known map"):
            status, why, _ = self._failure
            self.stop(status, why)
            return self.result()
        p = self.route.plan  # type: ignore[union-attr]
        self.driven.add(p.xs[0], p.ys[0], p.qs[0], 0.0)
        self.trail.append((float(p.xs[0]), float(p.ys[0]), np.asarray(p.qs[0], dtype=float)))
        horizon = self.knowledge.surroundings.sensor.horizon
        while not self.reached():
            found = self.sense()
            why, static, first, j = self.conflict(found)
            old = self.route
            if static:
                self.route = None  # the rest of the plan meets a known obstacle: never driven
            fix = Fix(old, first, j, self.i) if old is not None and j >= 0 else None
            if static and fix is not None:
                self._left = fix
            if why and (static or self.t >= self._replan_after):
                if not static and old is not None and self._waiting_clears(old):  # no other way is looked for
                    self._replan_after = self.t + min(horizon, self.settings.replan_every)
                else:
                    if not self._replan(why, fix, static):
                        break
                    self._replan_after = self.t + min(horizon, self.settings.replan_every)
                    if self.route is not None:
                        continue  # the new plan is checked as any plan is, before a step is made
            if self.t > self.settings.max_time:
                self.stop(LIMIT_REACHED, f"the run passed {self.settings.max_time:g} simulated seconds")
                break
            if self._next_step_clear():
                self.step()
            elif not self.evade() and not self.wait(why or "the way ahead is blocked"):
                break
        return self.result()

    def _replan(self, why: str, fix: Fix | None, static: bool) -> bool:
        """Replan (:meth:`plan`); whether the run goes on.  Off its plan (it got out of an obstacle's way, or a
        sensed obstacle meets the plan and no replanning has yet found a way), the robot mends the plan it left
        (:attr:`_left`) rather than planning every goal again."""
        local = static
        if fix is None and self._left is not None:
            fix, local = self._left, True
        if self.plan(why, fix, local=local):
            self._left = None
            if fix is not None:  # the plan keeps some of the old one: checked again against what is known
                self._unchecked = list(self.knowledge.known_unknown)
            return True
        return self._may_wait()

    def _waiting_clears(self, r: Route) -> bool:
        """Whether, after waiting where it is (up to ``wait_first`` s), the robot may drive on along the route
        (:meth:`_may_go`): then the moving obstacles pass by, and no other way is looked for."""
        if self.i >= len(r) - 1:
            return False
        horizon = self.knowledge.surroundings.sensor.horizon
        base = r.times_from_rest(self.problem, self.i, self.t, self.t + self.settings.wait_first + horizon)
        return any(self._may_go(r, base + w, self.t + w) for w in WAITS if w <= self.settings.wait_first)

    def _may_wait(self) -> bool:
        """After a failed replanning: whether the run goes on (waiting for moving obstacles to pass) or stops."""
        status, why, blocked_by_moving = self._failure
        if status in (NO_PATH, LIMIT_REACHED) and blocked_by_moving:
            return True
        self.stop(status, f"no path remains: {why}" if status == NO_PATH else why)
        return False

    def _next_step_clear(self) -> bool:
        """Whether the robot may make the route's next step now.

        Not when a known moving obstacle comes to it during the step; and only when the route, clear of the
        moving obstacles from here, holds a state within the horizon where the robot could stand until the
        obstacles stop (:meth:`_stand_for`), or the mission's end: the robot never commits to a way on which
        it might have to stop where a moving obstacle is about to pass (it crosses a lane only when it can
        get to its other side).
        """
        r = self.route
        if r is None or self.i >= len(r) - 1:
            return False
        return self._may_go(r, r.timed_until(self.t + self.knowledge.surroundings.sensor.horizon), self.t)

    def _may_go(self, r: Route, times: np.ndarray, now: float) -> bool:
        """Whether the robot at the route's state ``self.i`` may step on at ``now``, the states then reached at
        ``times`` (see :meth:`_next_step_clear`)."""
        s = self.knowledge.surroundings
        known = [(k, s.moving[k]) for k in self.knowledge.known_moving]
        if not known:
            return True
        horizon = s.sensor.horizon
        j, _ = r.moving_conflict(self.problem, self.i, known, now + horizon, times)  # (those that stopped too)
        if j == self.i:
            return False
        moving = [(k, ob) for k, ob in known if ob.moves_after(now)]
        if not moving:
            return j < 0
        last = j if j >= 0 else len(r) - 1
        ahead = np.arange(self.i + 1, last + 1)
        within = times[ahead] <= now + horizon  # (NaN: not timed, beyond the horizon)
        ahead = ahead[:len(within) if within.all() else int(np.argmin(within))]
        if len(ahead) and ahead[-1] == len(r) - 1:
            return True
        p = r.plan
        t = times[ahead]
        return bool(standing_clear(self.problem, p.xs[ahead], p.ys[ahead], p.qs[ahead], moving, t,
                                   t + self._stand_for(moving, now)).any())

    def _stand_for(self, moving: list, now: float | None = None) -> float:
        """How long a place must stay clear of the moving obstacles for the robot to stop there (from ``now``,
        default the clock): until they all stop moving (a path's last time), at least the horizon, at most
        ``stand_horizons`` horizons."""
        horizon = self.knowledge.surroundings.sensor.horizon
        now = self.t if now is None else now
        ends = [ob.path[-1][2] - now if ob.velocity is None else np.inf for _, ob in moving]
        return float(min(max(max(ends, default=0.0), horizon), self.settings.stand_horizons * horizon))

    # -- the answer -----------------------------------------------------------------------------
    def result(self) -> Plan:
        d = self.driven
        n = self.problem.robot.modules
        qs = np.asarray(d.qs, dtype=float).reshape(-1, n)
        stats: dict[str, Any] = {
            "planner": PLANNER_NAME,
            "engine": self.problem.options.get("engine") or "fast",
            "expansions": self.expansions,
            "generated": 0,
            "time_s": round(sum(self.replan_s), 6),
            "resolution": self.problem.world.resolution,
            "angle_step": self.problem.angle_step,
            "replans": self.plans - 1 if self.plans else 0,
            "replan_s": self.replan_s,
            "replan_cpu_s": self.replan_cpu_s,
            "planners_made": self.planners.made,
            "planners_reused": self.planners.reused,
            "sim_time_s": round(self.t, 6),
            "times": [[round(a, 6), round(b, 6)] for a, b in d.times],
            "events": self.events,
        }
        return Plan(self.problem.name, self.status, self.problem.robot, np.asarray(d.xs, dtype=float),
                    np.asarray(d.ys, dtype=float), qs, list(self.segments), self.message, stats, problem=self.problem)


def simulate(problem: Problem, *, time_limit: float | None = None, settings: Settings | None = None,
             on_event: Callable[[dict[str, Any]], None] | None = None) -> Plan:
    """Drive ``problem``'s mission, sensing its unknown and moving obstacles and replanning; the plan of what was
    driven (status ``solved`` when every goal was reached), with ``stats.replans``, ``replan_s`` and ``events``.

    ``time_limit`` limits each planning call (default: the scenario's ``planner.time_limit``).
    """
    base = settings or Settings(time_limit=problem.limits.time_limit)
    if time_limit is not None:
        base = replace(base, time_limit=float(time_limit))
    return Simulation(problem, base, on_event).run()
