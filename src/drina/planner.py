"""The facade: plan a whole mission (start, then each goal in order) with one engine."""

from __future__ import annotations

import dataclasses
import inspect
import time
from collections.abc import Callable
from dataclasses import replace
from typing import Any, Protocol

import numpy as np

from drina import memory_budget
from drina.errors import InputError
from drina.plan import Plan
from drina.problem import Limits, Pose, Problem
from drina.robot import Robot
from drina.search.base import LIMIT_REACHED, NO_PATH, SOLVED, Budget, ProgressCallback, SegmentResult
from drina.search.lattice import Lattice
from drina.search.options import option_names
from drina.search.paper import PaperEngine
from drina.snap import nearest_note, snapped
from drina.world.collision import CollisionChecker, explain_state
from drina.world.map import Map


class Engine(Protocol):
    name: str

    def search(
        self,
        checker: CollisionChecker,
        lattice: Lattice,
        start: tuple[int, ...],
        goal: tuple[int, ...],
        budget: Budget,
        segment: int = 0,
    ) -> SegmentResult: ...


def _fast_engine_class() -> type:
    from drina.search.fast import FastEngine

    return FastEngine


def _fast_engine(**options: Any) -> Engine:
    """The compiled engine (imported on first use: it loads numba)."""
    return _fast_engine_class()(**options)


#: :func:`accepted_options` reads the options of the class this factory makes
_fast_engine.options_of = _fast_engine_class  # type: ignore[attr-defined]


#: Engines by name; each factory takes the engine's keyword options.
ENGINES: dict[str, Callable[..., Engine]] = {"paper": PaperEngine, "fast": _fast_engine}
DEFAULT_ENGINE = "fast"


def register_engine(name: str, factory: Callable[..., Engine]) -> None:
    """Make an engine available to :func:`plan` and ``drina plan --engine``."""
    ENGINES[name] = factory


def accepted_options(factory: Callable[..., Engine] | None) -> set[str] | None:
    """The keyword options an engine factory takes, or None when it takes any (``**options``) or cannot tell.

    An engine class that declares its options (an ``Options`` dataclass, see
    :mod:`drina.search.options`) takes those; otherwise its signature says.

    A factory that only forwards its options may name what it makes as its
    ``options_of`` attribute (a function returning the engine class), whose
    signature is then read instead.
    """
    if factory is None:
        return None
    options_of = getattr(factory, "options_of", None)
    if options_of is not None:
        factory = options_of()
    declared = getattr(factory, "Options", None)
    if declared is not None and dataclasses.is_dataclass(declared):
        return option_names(declared)
    try:
        params = inspect.signature(factory).parameters.values()
    except (TypeError, ValueError):
        return None
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params):
        return None
    return {p.name for p in params if p.kind in (inspect.Parameter.KEYWORD_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD)}


def check_options(name: str, options: dict[str, Any] | Any, accepted: set[str] | None = None) -> None:
    """Raise InputError if engine ``name`` takes none of some of ``options`` (``accepted``: its options, if known)."""
    if accepted is None:
        accepted = accepted_options(ENGINES.get(name))
    unknown = sorted(k for k in options if accepted is not None and k not in accepted)
    if unknown:
        raise InputError(f"engine {name!r} takes no option {', '.join(unknown)} (it takes: {', '.join(sorted(accepted))})",
                         field="engine")


#: The angle steps (degrees) a mission may use.
ANGLE_STEP_RANGE = (0.01, 360.0)


def check_settings(problem: Problem) -> None:
    """Refuse a grid step or an angle step outside its sane range (named in the error)."""
    world, file = problem.world, problem.source
    top = min(world.width, world.height)
    if not 0 < world.resolution <= top:
        raise InputError(f"must be in (0, {top:g}] (at most the map's smaller side), got {world.resolution:g}",
                         field="map.resolution", file=file)
    lo, hi = ANGLE_STEP_RANGE
    if not lo <= problem.angle_step <= hi:
        raise InputError(f"must be in [{lo:g}, {hi:g}] degrees, got {problem.angle_step:g}",
                         field="planner.angle_step", file=file)


def _check_on_grid(lattice: Lattice, pose: Any, key: tuple[int, ...], field: str, file: str) -> None:
    """A pose whose key puts it elsewhere (a grid so coarse that the tolerance snaps it) is refused."""
    x, y, _ = lattice.states(np.asarray([key], dtype=np.int64))
    for axis, got, want in (("x", float(x[0]), pose.x), ("y", float(y[0]), pose.y)):
        if abs(got - want) > 1e-6:
            raise InputError(f"{axis} = {want:g} is off the grid of resolution {lattice.resolution:g} anchored at "
                             f"the start (the nearest grid position is {got:g})", field=field, file=file)


def check_problem(problem: Problem, lattice: Lattice | None = None,
                  checker: CollisionChecker | None = None) -> tuple[CollisionChecker, Lattice, list[tuple[int, ...]]]:
    """Validate start and goals against the map and the lattice; raise InputError if bad.

    An error names the nearest valid lattice state (see :mod:`drina.snap`) and,
    on a raster map, asks whether the image is inverted.  ``lattice`` (and
    ``checker``), from an earlier problem of the same robot and map, are kept
    when the start lies on that lattice, so that an engine's preparation for
    it is reused (:class:`Planner`).
    """
    check_settings(problem)
    checker = checker or CollisionChecker(problem.robot, problem.world)
    if lattice is not None and not _on_lattice(lattice, problem.start):
        lattice = None
    try:
        origin = lattice or Lattice(problem.robot, problem.world, problem.start, problem.angle_step)
    except InputError as exc:
        raise exc.located(file=problem.source) from None
    poses = [("start", problem.start)] + [(f"goals[{i}]", g) for i, g in enumerate(problem.goals)]
    for fieldname, pose in poses:
        why = explain_state(checker, pose.x, pose.y, pose.q)
        if why:
            note = nearest_note(checker, origin, pose) if "outside the map" not in why else ""
            hint = problem.world.inverted_hint(collides=fieldname == "start" and "collides" in why)
            raise InputError(f"the pose {why}{note}{hint}", field=fieldname, file=problem.source)
    try:
        lattice = origin
        keys = [lattice.key_of(g, field=f"goals[{i}]") for i, g in enumerate(problem.goals)]
    except InputError as exc:
        i = int(exc.field.removeprefix("goals[").rstrip("]"))
        exc.problem += nearest_note(checker, origin, problem.goals[i])
        raise exc.located(file=problem.source) from None
    for i, (g, k) in enumerate(zip(problem.goals, keys, strict=True)):
        _check_on_grid(lattice, g, k, f"goals[{i}]", problem.source)
    return checker, lattice, keys


def _on_lattice(lattice: Lattice, pose: Any) -> bool:
    """Whether ``pose`` is a state of ``lattice`` (whole cells and angle steps from its origin)."""
    try:
        key = lattice.key_of(pose, field="start")
    except InputError:
        return False
    x, y, q = lattice.states(np.asarray([key], dtype=np.int64))
    return abs(float(x[0]) - pose.x) <= 1e-6 and abs(float(y[0]) - pose.y) <= 1e-6


def _failed_leg(i: int, goals: int, status: str, why: str) -> str:
    """The message of a mission that stopped at goal ``i`` (0-based; numbered from 1 for people)."""
    if goals == 1:
        return why
    reached = "goal 1" if i == 1 else f"goals 1 to {i}"
    kept = f"; the plan keeps its way to {reached}" if i and status == LIMIT_REACHED else ""
    return f"goal {i + 1} of {goals}: {why}{kept}"


def _snap_option(problem: Problem, options: dict[str, Any]) -> bool:
    """``snap`` as given to :func:`plan` (taken out of the engine's options), else the scenario's ``planner.snap``."""
    value = options.pop("snap") if "snap" in options else problem.options.get("snap", False)
    if not isinstance(value, bool):
        where = {"field": "snap"} if "snap" not in problem.options else {"field": "planner.snap", "file": problem.source}
        raise InputError(f"must be true or false, got {value!r}"[:80], **where)
    return value


def _memory_cap(problem: Problem, options: dict[str, Any]) -> float:
    """``max_memory_gb`` as given to :func:`plan` (no file to name), else the scenario's, else the default."""
    if "max_memory_gb" in options:
        return memory_budget.max_memory_gb(options["max_memory_gb"], field="max_memory_gb")
    return memory_budget.max_memory_gb(problem.options.get("max_memory_gb"), file=problem.source)


def _make_engine(problem: Problem, engine: str | None, options: dict[str, Any]) -> tuple[str, Engine, list[str]]:
    """The engine's name, the engine, and the scenario options it does not take; the problem's size checked first."""
    from_scenario = dict(problem.options)
    scenario_engine = from_scenario.pop("engine", None)
    name = engine or scenario_engine or DEFAULT_ENGINE
    if name not in ENGINES:
        where = {"field": "planner.engine", "file": problem.source} if not engine else {"field": "engine"}
        raise InputError(f"unknown engine {name!r} (known: {', '.join(sorted(ENGINES))})", **where)
    factory = ENGINES[name]
    accepted = accepted_options(factory)
    limit_gb = _memory_cap(problem, options)
    if accepted is not None and "max_memory_gb" not in accepted:
        from_scenario.pop("max_memory_gb", None)  # a scenario-level field (the budget's) for an engine without one
    from_scenario.pop("snap", None)  # the planner's, not an engine's
    check_settings(problem)
    # A scenario's options may be meant for another engine: those this one does not take are left out (and noted);
    # options given here, for this engine, must be ones it takes.
    ignored = sorted(k for k in from_scenario if accepted is not None and k not in accepted and k not in options)
    opts = {k: v for k, v in from_scenario.items() if k not in ignored}
    opts.update(options)
    grid = _grid_bytes(problem, name, opts)
    memory_budget.check_problem(problem, limit_gb=limit_gb, grid=grid)
    check_options(name, options, accepted)
    try:
        eng = factory(**opts)
    except InputError as exc:
        # an option the scenario file set (and the caller did not): name the file
        key = exc.field.removeprefix("planner.")
        if key in from_scenario and key not in options and problem.source:
            exc.located(file=problem.source)
        raise
    successors = eng.successor_set(problem.robot.modules) if hasattr(eng, "successor_set") else None
    if isinstance(eng, PaperEngine):
        successors = "paper"
    memory_budget.check_problem(problem, successors=successors, limit_gb=limit_gb, grid=grid)
    return name, eng, ignored


#: Engines that plan a leg on a big map in a window about it (:mod:`drina.search.window`).
WINDOWED_ENGINES = {"fast"}


def _grid_bytes(problem: Problem, name: str, options: dict[str, Any]) -> float | None:
    """What engine ``name`` will allocate for the map's grids: the largest first window's for an engine that plans
    in windows (None: every grid array over the whole map, memory_budget's estimate)."""
    if name not in WINDOWED_ENGINES:
        return None
    from drina.search import window

    try:
        return window.first_windows_bytes(problem.robot, problem.world, problem.start, problem.goals,
                                          problem.angle_step)
    except InputError:
        return None  # a pose off the lattice: check_problem names it, after the whole map's estimate


def plan(
    problem: Problem,
    engine: str | None = None,
    *,
    on_progress: ProgressCallback | None = None,
    progress_every: float = 0.5,
    spent: float = 0.0,
    **options: Any,
) -> Plan:
    """Plan the mission of ``problem``; always returns a Plan (solved or not).

    ``engine`` names an entry of :data:`ENGINES` (default: the scenario's
    ``planner.engine``, else :data:`DEFAULT_ENGINE`); ``options`` go to the
    engine (for example ``weight``).  The time and expansion limits apply to
    the whole mission.  ``snap=True`` (or the scenario's ``planner.snap``)
    moves a start or goal that is off the lattice or collides to the nearest
    valid lattice state (:mod:`drina.snap`); the plan's problem is then the
    snapped one, and ``stats.snapped`` says what moved.

    The time limit covers everything after the engine is made (its compiled
    code loaded): checking the poses, preparation, search and shortcutting;
    ``spent`` seconds already went to the mission before the call (``drina
    plan`` reading the map) and count against it too.
    """
    options = dict(options)
    snap = _snap_option(problem, options)
    name, eng, ignored = _make_engine(problem, engine, options)
    return run_mission(problem, name, eng, ignored=ignored, snap=snap, on_progress=on_progress,
                       progress_every=progress_every, spent=spent)


def run_mission(problem: Problem, name: str, eng: Engine, *, ignored: list[str] = (), snap: bool = False,
                on_progress: ProgressCallback | None = None, progress_every: float = 0.5, spent: float = 0.0,
                lattice: Lattice | None = None, checker: CollisionChecker | None = None) -> Plan:
    """Plan ``problem``'s mission with the engine ``eng`` (named ``name``), made already: :func:`plan`'s work.

    ``lattice`` and ``checker`` from an earlier mission in the same world are
    reused when the start lies on that lattice (see :class:`Planner`).
    """
    budget = Budget.of(problem.limits.time_limit, problem.limits.max_expansions, on_progress)
    budget.progress_every = progress_every
    t0 = budget.started
    budget.started -= max(spent, 0.0)
    budget.deadline -= max(spent, 0.0)
    notes: list[str] = []
    if snap:
        problem, notes = snapped(problem)
    checker, lattice, goal_keys = check_problem(problem, lattice, checker)
    start_key = lattice.key_of(problem.start, field="start")
    paths: list[np.ndarray] = []
    segments: list[tuple[int, int, int]] = []
    expansions = generated = 0
    status, message = SOLVED, ""
    seg_stats = []
    current = start_key
    n_states = 0
    for i, goal in enumerate(goal_keys):
        budget.segments_left = len(goal_keys) - i
        res = eng.search(checker, lattice, current, goal, budget, segment=i)
        expansions += res.expansions
        generated += res.generated
        seg_stats.append({"goal": i, "status": res.status, "expansions": res.expansions, **res.stats})
        if res.status != SOLVED:
            status = res.status
            message = _failed_leg(i, len(goal_keys), res.status, res.message)
            break
        path = res.path if not paths else res.path[1:]
        first = max(n_states - 1, 0)
        paths.append(path)
        n_states += len(path)
        segments.append((i, first, n_states - 1))
        current = goal
    elapsed = time.perf_counter() - t0
    stats: dict[str, Any] = {
        "planner": getattr(eng, "planner", "drina"),
        "engine": name,
        "expansions": expansions,
        "generated": generated,
        "time_s": round(elapsed, 6),
        "resolution": problem.world.resolution,
        "angle_step": problem.angle_step,
        "segments": seg_stats,
    }
    if spent > 0:
        stats["read_s"] = round(spent, 6)  # reading the map, before the call (not in time_s)
    if ignored:
        stats["ignored_options"] = ignored
    if notes:
        stats["snapped"] = notes
    if status == NO_PATH and problem.world.inverted_hint():
        message += problem.world.inverted_hint()
    if status == SOLVED or status == LIMIT_REACHED and paths:  # a stopped mission keeps the legs it solved
        keys = np.concatenate(paths, axis=0)
        xs, ys, qs = lattice.states(keys)
    else:
        xs = ys = np.zeros(0)
        qs = np.zeros((0, problem.robot.modules))
        segments = []
    return Plan(
        scenario=problem.name,
        status=status,
        robot=problem.robot,
        xs=xs,
        ys=ys,
        qs=qs,
        segments=segments,
        message=message,
        stats=stats,
        problem=problem,
    )


PoseLike = Pose | tuple[float, float, tuple[float, ...]] | list


def _pose(p: PoseLike, field: str) -> Pose:
    """A Pose from a Pose or ``(x, y, q)``."""
    if isinstance(p, Pose):
        return p
    try:
        x, y, q = p
        return Pose(float(x), float(y), tuple(float(v) for v in q))
    except (TypeError, ValueError):
        raise InputError(f"must be a Pose or (x, y, q), got {p!r}"[:120], field=field) from None


class Planner:
    """One robot in one world, prepared once, answering many queries (replanning, benchmarking, servers).

    ``Planner(robot, world, engine="fast", resolution=None, angle_step=None,
    **options)`` makes the engine at once (its compiled code loaded, so that
    no query pays for it); :meth:`solve` plans a mission from a start through
    goals and returns a :class:`~drina.plan.Plan`, as :func:`plan` does.  A
    query whose start lies on the first query's lattice (whole grid cells and
    angle steps from it, as every state of a plan does) reuses what the
    engine prepared for that lattice: the map's collision tables, the
    clearance grid and masks, and the heuristic fields of its recent goals.
    ``resolution`` (default: the world's) is the grid step, ``angle_step``
    (default 5) the hinge step in degrees; ``options`` are the engine's.
    """

    def __init__(self, robot: Robot, world: Map, engine: str = DEFAULT_ENGINE, resolution: float | None = None,
                 angle_step: float | None = None, **options: Any) -> None:
        if resolution is not None:
            world = replace(world, resolution=float(resolution))
        self.robot = robot
        self.world = world
        self.angle_step = 5.0 if angle_step is None else float(angle_step)
        self.options = dict(options)
        self._snap = _snap_option(self._problem(None, ()), self.options)
        self.engine_name, self.engine, _ = _make_engine(self._problem(None, ()), engine, dict(self.options))
        self._lattice: Lattice | None = None
        self._checker: CollisionChecker | None = None

    def _problem(self, start: Pose | None, goals: tuple[Pose, ...], limits: Limits | None = None,
                 name: str = "") -> Problem:
        """A problem in this planner's world (a placeholder pose where none is given: for the engine's checks)."""
        zero = Pose(0.0, 0.0, (0.0,) * self.robot.modules)
        return Problem(self.robot, self.world, start or zero, goals or (zero,), limits or Limits(), self.angle_step,
                       name=name)

    def solve(self, start: PoseLike, goals: PoseLike | list[PoseLike], *, time_limit: float = Limits.time_limit,
              max_expansions: int = Limits.max_expansions, on_progress: ProgressCallback | None = None,
              name: str = "") -> Plan:
        """Plan from ``start`` through ``goals`` (one pose or a list), within the limits, for the whole mission."""
        if isinstance(goals, Pose) or (isinstance(goals, tuple) and len(goals) == 3 and not isinstance(goals[0], Pose)
                                       and isinstance(goals[2], (tuple, list))):
            goals = [goals]
        problem = self._problem(_pose(start, "start"), tuple(_pose(g, f"goals[{i}]") for i, g in enumerate(goals)),
                                Limits(float(time_limit), int(max_expansions)), name)
        if self._lattice is None and not self._snap:
            # the first query's lattice (and checker), kept for the next queries that start on it: made here, so
            # that what the engine prepares for this query (keyed by the lattice) serves them too
            self._checker, self._lattice, _ = check_problem(problem)
        result = run_mission(problem, self.engine_name, self.engine, snap=self._snap, on_progress=on_progress,
                             lattice=self._lattice, checker=self._checker)
        if self._lattice is None and result.problem is problem:
            self._checker, self._lattice, _ = check_problem(problem)
        return result
