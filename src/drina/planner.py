"""The facade: plan a whole mission (start, then each goal in order) with one engine."""

from __future__ import annotations

import inspect
import time
from collections.abc import Callable
from typing import Any, Protocol

import numpy as np

from drina.errors import InputError
from drina.plan import Plan
from drina.problem import Problem
from drina.search.base import SOLVED, Budget, ProgressCallback, SegmentResult
from drina.search.lattice import Lattice
from drina.search.paper import PaperEngine
from drina.world.collision import CollisionChecker, explain_state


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

    A factory that only forwards its options may name what it makes as its
    ``options_of`` attribute (a function returning the engine class), whose
    signature is then read instead.
    """
    if factory is None:
        return None
    options_of = getattr(factory, "options_of", None)
    if options_of is not None:
        factory = options_of()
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


def check_problem(problem: Problem) -> tuple[CollisionChecker, Lattice, list[tuple[int, ...]]]:
    """Validate start and goals against the map and the lattice; raise InputError if bad."""
    checker = CollisionChecker(problem.robot, problem.world)
    poses = [("start", problem.start)] + [(f"goals[{i}]", g) for i, g in enumerate(problem.goals)]
    for fieldname, pose in poses:
        why = explain_state(checker, pose.x, pose.y, pose.q)
        if why:
            raise InputError(f"the pose {why}", field=fieldname, file=problem.source)
    try:
        lattice = Lattice(problem.robot, problem.world, problem.start, problem.angle_step)
        keys = [lattice.key_of(g, field=f"goals[{i}]") for i, g in enumerate(problem.goals)]
    except InputError as exc:
        raise exc.located(file=problem.source) from None
    return checker, lattice, keys


def plan(
    problem: Problem,
    engine: str | None = None,
    *,
    on_progress: ProgressCallback | None = None,
    progress_every: float = 0.5,
    **options: Any,
) -> Plan:
    """Plan the mission of ``problem``; always returns a Plan (solved or not).

    ``engine`` names an entry of :data:`ENGINES` (default: the scenario's
    ``planner.engine``, else :data:`DEFAULT_ENGINE`); ``options`` go to the
    engine (for example ``weight``).  The time and expansion limits apply to
    the whole mission.
    """
    from_scenario = dict(problem.options)
    name = engine or from_scenario.pop("engine", None) or DEFAULT_ENGINE
    from_scenario.pop("engine", None)
    if name not in ENGINES:
        raise InputError(f"unknown engine {name!r} (known: {', '.join(sorted(ENGINES))})", field="engine")
    factory = ENGINES[name]
    accepted = accepted_options(factory)
    # A scenario's options may be meant for another engine: those this one does not take are left out (and noted);
    # options given here, for this engine, must be ones it takes.
    ignored = sorted(k for k in from_scenario if accepted is not None and k not in accepted and k not in options)
    check_options(name, options, accepted)
    opts = {k: v for k, v in from_scenario.items() if k not in ignored}
    opts.update(options)
    try:
        eng = factory(**opts)
    except InputError as exc:
        # an option the scenario file set (and the caller did not): name the file
        key = exc.field.removeprefix("planner.")
        if key in from_scenario and key not in options and problem.source:
            exc.located(file=problem.source)
        raise
    t0 = time.perf_counter()
    checker, lattice, goal_keys = check_problem(problem)
    budget = Budget.of(problem.limits.time_limit, problem.limits.max_expansions, on_progress)
    budget.progress_every = progress_every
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
            message = f"goal {i}: {res.message}" if len(goal_keys) > 1 else res.message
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
    if ignored:
        stats["ignored_options"] = ignored
    if status == SOLVED:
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
