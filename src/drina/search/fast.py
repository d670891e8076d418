"""The fast engine: the paper's search space, compiled, with better heuristics and an anytime mode.

Same robot, map, lattice, successors (by default the paper's), goal test and
plan as :mod:`drina.search.paper`; what changes is how the work is done
(docs/engines.md describes the design):

* everything that depends only on the map and the goal is computed once per
  goal: the heuristic's distance fields, the obstacle clearance field, the
  bucketed obstacle edges, the angle tables of the kinematics;
* the search loop, the collision tests and the heuristic run compiled
  (numba, cached on disk; :mod:`drina.search.fast_kernels`), states are
  single ``int64`` keys in an open-addressing hash table, and each state's
  validity and ``h`` are computed once;
* a segment whose goal a single module cannot reach (the relaxation behind
  the paper's inner A*) ends at once with ``no_path``;
* every segment is searched from its start and from its goal at once, in
  alternating turns of a fixed amount of work; the first path wins
  (:func:`drina.search.fast_pair.both_ways`).  A search from the goal tests each step
  the way the robot will drive it, and its path is turned round;
* the anytime mode's ARA* iterations (:mod:`drina.search.fast_anytime`)
  and the shortcutting of the found path (:mod:`drina.search.shortcut`).

The options are declared in :class:`drina.search.fast_options.FastOptions`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Generator
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from drina.costs import module_travel, paper_g
from drina.errors import InputError
from drina.kinematics import module_centres
from drina.robot import Robot
from drina.search import fast_anytime as A
from drina.search import fast_kernels as K
from drina.search import window
from drina.search.base import LIMIT_REACHED, NO_PATH, SOLVED, Budget, Progress, SegmentResult
from drina.search.fast_anytime import admissible, next_weight  # noqa: F401 - part of this module's interface
from drina.search.fast_cells import _goal_labels, lattice_cell
from drina.search.fast_options import ALIGN_WEIGHT, ANGLE_WEIGHT, CAPABILITIES, STRAIGHT_WEIGHT, FastOptions
from drina.search.fast_state import (  # noqa: F401 - _nbytes and _grow are used by the tests through here
    _grow,
    _nbytes,
    _Paused,
    _resume,
    _reversed,
    _short_of_room,
    _start_search,
    _work,
)
from drina.search.fast_warm import warm_up
from drina.search.goal_fields import FieldCache, GoalFields, OutOfTime, check_time
from drina.search.lattice import Lattice, successor_moves
from drina.search.options import validated
from drina.search.shortcut import shortcut
from drina.search.stats import SegmentStats
from drina.search.window import WindowCache
from drina.world.collision import EPS, CollisionChecker
from drina.world.fast_geometry import Geo, build_geo, grid_clearance, make_work

HEURISTICS = {"paper": K.H_PAPER, "modules": K.H_MODULES}
COSTS = {"paper": K.COST_PAPER, "travel": K.COST_TRAVEL}

#: Steps are checked lazily (when their state leaves the queue) until, at a multiple of this many expansions, ...
LAZY_PROBATION = 2000
#: ... they have cost more than this many step tests per expansion (repairs of blocked states): then when generated.
LAZY_MAX_STEPS_PER_EXPANSION = 30

#: The successor sets whose paths are shortcut (by direct lattice paths of the same set).
SHORTCUT_SETS = ("paper", "diagonal")

#: The searches' turns (see fast_pair.both_ways), in state and step tests (the loop's main cost, counted, so
#: that a search's course never depends on the machine's speed): about half a second on the development machine.
SLICE = 60_000
#: (a work limit that never stops the loop)
NO_WORK_LIMIT = 1 << 62

#: The loop's first chunk, in expansions; later chunks are sized to take about CALL_S.
FIRST_CHUNK = 256
#: A successor set of more than FIRST_CHUNK_MOVES moves (five modules' paper set) is also called for a number of
#: children: its first call stops before the next pop once it has looked at FIRST_CHILDREN children (and repairs'
#: moves), later calls are sized to take about CALL_S and look at MIN_CHILDREN at least.
FIRST_CHUNK_MOVES = 1214
FIRST_CHILDREN = 2048
MIN_CHILDREN = 64
#: The time one call of the loop is sized to take, in seconds (chunks of expansions, and of children for large sets).
CALL_S = 0.1

#: A generous estimate of scipy's component labelling, per cell (22 ns measured on the 2-core development machine),
#: which cannot look at the clock: a labelling that would end past the deadline is not started (25 M cells of a
#: 50 m floor at 1 cm take about 0.55 s).
LABEL_SECONDS_PER_CELL = 4e-8

#: With ``successors="auto"``: the paper's set up to this many modules (1,214 moves for five), else ``local``.
AUTO_PAPER_MAX_MODULES = 5


@dataclass
class _Prepared:
    geo: Geo
    free1: NDArray[np.bool_]
    relaxed: NDArray[np.bool_]
    #: 8-connected components of ``relaxed`` (0: blocked), for the reachability test
    labels: NDArray[np.int32]
    #: 4-connected components of ``free1`` (0: blocked): module 1's reachability (the paper's inner search)
    labels4: NDArray[np.int32]


@dataclass
class _Run:
    """One direction's search in progress: what its set-up, its loop and its result share."""

    lattice: Lattice
    spec: K.Spec
    geo: Geo
    work: Any
    scratch: K.Scratch
    stats: SegmentStats
    t0: float
    #: the expansions this search may still make, and its memory cap (bytes)
    limit: int
    cap: float
    seg_deadline: float
    reverse: bool
    segment: int
    #: pause at the first solution (and, ``sliced``, at each turn) for fast_pair.both_ways
    pause: bool
    sliced: bool
    start_c: NDArray[np.int64]
    s_centres: NDArray[np.float64]
    h0: float
    queues: int
    st: K.SearchState | None = None
    weight: float = 1.0
    improvements: list[dict[str, Any]] = field(default_factory=list)
    completed: list[float] = field(default_factory=list)  # weights whose iteration finished
    best_path: NDArray[np.int64] | None = None  # node keys
    improving: bool = False  # in the anytime mode's improvement phase
    lazy: bool = True
    status: str = NO_PATH
    message: str = "the search space was exhausted"
    t_loop: float = 0.0
    #: children (and repairs' moves) the loop may look at in one call: bounded for large sets only
    children: int = NO_WORK_LIMIT


class FastEngine:
    """The compiled DRiNA* engine (options: :class:`FastOptions`)."""

    name = "fast"
    Options = FastOptions
    capabilities = CAPABILITIES

    def __init__(self, **options: Any) -> None:
        self._set(validated(FastOptions, options))
        self._prepared: dict[int, tuple[Lattice, _Prepared]] = {}
        self._field_cache = FieldCache()
        self._windows = WindowCache()  # a big map's windows (drina.search.window)
        # before any budget starts: compiling (first run after installing) or loading the kernels
        # from numba's disk cache must not eat the caller's time limit
        warm_up()

    def _set(self, options: FastOptions) -> None:
        self.options = options
        self.weight, self.heuristic, self.cost = options.weight, options.heuristic, options.cost
        self.successors, self.anytime, self.shortcut = options.successors, options.anytime, options.shortcut
        self.max_memory = options.max_memory_gb * 1e9

    # -- preparation (once per lattice, then once per goal) --------------------------
    def _prepare(self, lattice: Lattice, budget: Budget | None = None, segment: int = 0) -> _Prepared:
        """What depends on the map only: the collision tables, the free-cell masks and their components.

        With ``budget``, the deadline is checked between the steps (raising :class:`OutOfTime`).
        """
        hit = self._prepared.get(id(lattice))
        if hit is not None and hit[0] is lattice:
            return hit[1]
        robot = lattice.robot
        nx, ny = lattice.grid_shape
        check_time(budget, window.describe(lattice, "collision tables"), segment)
        theta0 = np.cumsum(np.asarray(lattice.q0, dtype=float))
        geo = build_geo(robot, lattice.world, theta0, lattice.angle_step, (lattice.origin.x, lattice.origin.y),
                        lattice.resolution)
        check_time(budget, "clearance grid", segment, nx * ny)
        gx, gy = lattice.grid_xy()
        # exact wherever it is below the cap, which lies above both masks' thresholds: the masks are exact
        cap = robot.side / 2.0 + lattice.world.inflation + 2.0 * lattice.resolution
        clearance = grid_clearance(lattice.world, gx[0], gy[0], lattice.resolution, nx, ny, cap=cap)
        # as heuristics.single_module_free (which the paper engine's inner A* uses), compiled
        free1 = clearance >= robot.side / 2.0 - EPS
        # every module centre of a valid state lies within res/sqrt2 of a grid point of this mask
        relaxed = clearance >= robot.side / 2.0 - lattice.resolution / math.sqrt(2.0) - EPS
        del clearance
        check_time(budget, "free-space components", segment, nx * ny, LABEL_SECONDS_PER_CELL)
        labels, _ = ndimage.label(relaxed, structure=np.ones((3, 3), dtype=bool))
        check_time(budget, "module 1's free-space components", segment, nx * ny, LABEL_SECONDS_PER_CELL)
        labels4, _ = ndimage.label(free1)
        prep = _Prepared(geo, free1, relaxed, labels, labels4)
        self._prepared = {id(lattice): (lattice, prep)}
        return prep

    def _fields(self, lattice: Lattice, prep: _Prepared, goal: tuple[int, ...], need_fields: bool,
                budget: Budget | None = None, segment: int = 0, start: tuple[int, ...] | None = None) -> GoalFields:
        """The heuristic's distance fields toward ``goal``, made once per goal (see :class:`FieldCache`)."""
        return self._field_cache.get(lattice, prep.free1, prep.relaxed, goal, need_fields, self.heuristic == "paper",
                                     budget, segment, start)

    def _spec(self, lattice: Lattice, prep: _Prepared, goal: tuple[int, ...], need_fields: bool = True,
              reverse: bool = False, budget: Budget | None = None, segment: int = 0,
              start: tuple[int, ...] | None = None) -> tuple[K.Spec, NDArray[np.float64]]:
        robot = lattice.robot
        n = robot.modules
        T = lattice.heading_steps
        nx, ny = lattice.grid_shape
        lo = np.array([lattice.ix_min, lattice.iy_min, 0, *lattice.k_min], dtype=np.int64)
        size = np.array([nx, ny, T, *(lattice.k_max - lattice.k_min + 1)], dtype=np.int64)
        if math.prod(int(s) for s in size) >= 2**62:
            raise InputError(
                "the lattice has too many states for 64-bit keys (use a coarser angle step or a smaller map)",
                field="planner.angle_step",
            )
        stride = np.ones(len(size), dtype=np.int64)
        for t in range(len(size) - 2, -1, -1):
            stride[t] = stride[t + 1] * size[t + 1]
        moves = successor_moves(self.successor_set(n), n)
        res = lattice.resolution
        step_rad = math.radians(lattice.angle_step)
        move_cost = res * np.abs(moves[:, :2]).sum(axis=1) + robot.side * step_rad * np.abs(moves[:, 2:]).sum(axis=1)
        move_lin = np.any(moves[:, :2] != 0, axis=1)
        goal_c = np.asarray(goal, dtype=np.int64)
        goal_key = int(((goal_c - lo) * stride).sum())
        made = self._fields(lattice, prep, goal, need_fields, budget, segment, start)
        field4, mfields, centres = made.field4, made.mfields, made.centres
        x0 = lattice.origin.x + lattice.ix_min * res
        y0 = lattice.origin.y + lattice.iy_min * res
        coef = self._angle_coef(lattice)
        shape_k = np.zeros(n - 1, dtype=np.int64)
        straight = straight_shape(robot)
        if straight is not None:
            shape_k = np.round((np.asarray(straight[1:]) - lattice.q0[1:]) / lattice.angle_step).astype(np.int64)
        frame = K.Frame(float(x0), float(y0), float(res), float(coef), float(robot.side * step_rad * STRAIGHT_WEIGHT),
                        float(ALIGN_WEIGHT), float(robot.side), bool(reverse),
                        *(float(v) for v in made.grid))
        spec = K.Spec(moves, move_lin, move_cost, lo, size, stride, goal_c, goal_key, HEURISTICS[self.heuristic],
                      COSTS[self.cost], field4, mfields, frame, shape_k)
        return spec, centres

    # -- search ------------------------------------------------------------------------
    def search(
        self,
        checker: CollisionChecker,
        lattice: Lattice,
        start: tuple[int, ...],
        goal: tuple[int, ...],
        budget: Budget,
        segment: int = 0,
    ) -> SegmentResult:
        # a big map's leg in windows about it, each searched both ways (drina.search.window)
        return window.search(self, lattice, start, goal, budget, segment, self._windows)

    def _shortcuts(self, lattice: Lattice, keys: NDArray[np.int64]) -> bool:
        """Whether a path of ``keys`` gets shortcut (the option, a successor set with direct paths, a stretch)."""
        return self.shortcut and self.successor_set(lattice.robot.modules) in SHORTCUT_SETS and len(keys) > 2

    def _search(
        self,
        lattice: Lattice,
        start: tuple[int, ...],
        goal: tuple[int, ...],
        budget: Budget,
        segment: int = 0,
        reverse: bool = False,
        pause: bool = False,
        spent_before: int = 0,
        mem_cap: float | None = None,
        sliced: bool = False,
    ) -> Generator[_Paused, int, SegmentResult]:
        """One direction's search (a generator: with ``pause``, it yields at its first solution).

        With ``reverse`` the search runs from ``start`` (the segment's goal) to
        ``goal`` (the segment's start), testing each step in the direction the
        robot will drive it; its path is returned in the search's order.

        ``spent_before`` expansions of the limit are someone else's; ``mem_cap``
        replaces the engine's memory cap; with ``sliced`` it also yields at
        each turn of SLICE tests.  Resumed with ``send(n)``, it takes ``n``
        more expansions off its limit (spent by the other direction).
        """
        run = self._begin(lattice, start, goal, budget, segment, reverse, spent_before,
                          self.max_memory if mem_cap is None else mem_cap, pause, sliced)
        if isinstance(run, SegmentResult):
            return run
        run.st = _start_search(run.spec, run.geo, run.work, run.start_c, run.s_centres, run.h0, self.weight,
                               run.queues)
        run.t_loop = time.perf_counter()
        yield from self._iterations(run, budget)
        return self._finish(run, budget)

    def _begin(self, lattice: Lattice, start: tuple[int, ...], goal: tuple[int, ...], budget: Budget, segment: int,
               reverse: bool, spent_before: int, cap: float, pause: bool,
               sliced: bool) -> _Run | SegmentResult:
        """A search's set-up: preparation, the start's h, the single-module test; or the result that ends it."""
        t0 = time.perf_counter()
        robot = lattice.robot
        queues = 2 if self._use_straight_queue(robot) else 1
        empty = np.zeros((0, lattice.dims), dtype=np.int64)
        try:
            prep = self._prepare(lattice, budget, segment)
            spec, goal_centres = self._spec(lattice, prep, goal, need_fields=self.heuristic == "modules" or queues > 1,
                                            reverse=reverse, budget=budget, segment=segment, start=start)
        except OutOfTime as stop:
            return SegmentResult(LIMIT_REACHED, empty, 0, 0, f"time limit reached while preparing ({stop})",
                                 {"prepare_s": round(time.perf_counter() - t0, 6)})
        stats: SegmentStats = {
            "weight": self.weight, "heuristic": self.heuristic, "cost": self.cost,
            "successors": self.successor_set(robot.modules), "moves": int(len(spec.moves)), "anytime": self.anytime,
            "admissible": admissible(self.heuristic, self.cost),
        }
        start_c = np.asarray(start, dtype=np.int64)
        sx, sy, sq = lattice.states(start_c[None, :])
        s_centres = module_centres(robot, sx[0], sy[0], sq[0])
        at_goal = int(K.encode(spec, start_c)) == spec.goal_key
        h0 = 0.0 if at_goal else float(K.heuristic(spec, start_c, s_centres, lattice.heading_steps))
        stats["h_start"] = h0
        # a single module's relaxation: no path for it means no path for the robot
        blocked = self._unreachable(lattice, spec, prep, s_centres, goal_centres)
        stats["prepare_s"] = round(time.perf_counter() - t0, 6)
        if blocked:
            return SegmentResult(NO_PATH, empty, 0, 0, f"a single module cannot reach the goal: {blocked}", stats)
        stats["queues"] = queues
        return _Run(lattice, spec, prep.geo, make_work(robot.modules), K.new_scratch(robot.modules, len(spec.moves)),
                    stats, t0, budget.expansions - spent_before,
                    cap, budget.deadline, reverse, segment, pause, sliced, start_c, s_centres, h0,
                    queues, weight=self.weight)

    def _iterations(self, run: _Run, budget: Budget) -> Generator[_Paused, int, None]:
        """The loop in chunks, to the first path and (anytime mode) through ARA*'s iterations; pauses as asked."""
        # the deadline is looked at between calls only, and one expansion of a large set can cost a lot (eight
        # modules' paper set, 32,804 children: up to 0.7 s; and a repair looks at as many moves), so the calls of
        # such a search end after so many children and repairs' moves, whatever their chunk of expansions
        chunk = FIRST_CHUNK
        if len(run.spec.moves) > FIRST_CHUNK_MOVES:
            run.children = FIRST_CHILDREN
        slice_end = SLICE
        last_report = time.perf_counter()
        while True:
            st = run.st
            assert st is not None
            now = time.perf_counter()
            stop = self._stop_reason(run, now)
            if stop:
                run.status, run.message = LIMIT_REACHED, stop
                return
            if budget.on_progress is not None and now - last_report >= budget.progress_every:
                last_report = now
                self._report(run, budget, now)
            before = int(st.ctr[K.C_EXP])
            slicing = run.sliced and run.best_path is None
            if slicing and _work(st) >= slice_end:
                # another search's turn (see fast_pair.both_ways); resumed, its expansions come off the limit
                run.limit -= yield _Paused(None, before, int(st.ctr[K.C_GEN]), _nbytes(st),
                                           time.perf_counter() - run.t_loop)
                slice_end = _work(st) + SLICE
                continue
            stop_at = self._lazy_probation(run, before, min(run.limit, before + chunk))
            # lazy step checks until the first solution; the anytime mode's later iterations re-parent states
            # whose descendants may lie on the returned path, so they check every step when they offer it
            code, grown, chunk = self._chunk(run, stop_at, chunk, self.anytime, run.lazy and not run.completed,
                                             slice_end if slicing else NO_WORK_LIMIT)
            if code == K.NEED_ROOM:
                if grown is None:
                    run.status, run.message = LIMIT_REACHED, f"memory limit ({run.cap / 1e9:g} GB) reached"
                    return
                run.st = grown
                continue
            if code != K.SOLVED and code != K.EXHAUSTED:
                continue
            if code == K.EXHAUSTED and run.best_path is None:
                return
            # an iteration is over: a solution, or (after one) nothing cheaper than the incumbent
            path, bound = self._iteration_over(run, code)
            if not self.anytime or run.weight <= 1.0 or bound == 1.0:
                return
            if not run.improving:
                run.improving = True
                if run.pause:
                    # hand over (see fast_pair.both_ways); resumed, the other search's expansions come off the limit
                    run.limit -= yield _Paused(K.decode_many(run.spec, path), int(st.ctr[K.C_EXP]),
                                               int(st.ctr[K.C_GEN]), _nbytes(st), time.perf_counter() - run.t_loop)
                run.seg_deadline = A.improvement_deadline(budget, time.perf_counter(), self.shortcut)
                if self._drop_angle_term(run):
                    K.recompute_h(st, run.spec, run.geo)
            if A.prunes(self.heuristic, self.cost):
                # no state whose g + h reaches the incumbent's cost can lead to a cheaper path
                st.fv[K.V_PRUNE] = run.improvements[-1]["cost"]
            run.weight = next_weight(run.weight)
            K.ara_restart(st, run.weight)

    def _drop_angle_term(self, run: _Run) -> bool:
        """For the improvement phase, the spec without the module heuristic's angle term; whether it changed."""
        spec = A.without_angle_term(run.spec, self.heuristic)
        if spec is None:
            return False
        run.spec = spec
        return True

    @staticmethod
    def _stop_reason(run: _Run, now: float) -> str:
        """What limit, if any, stops the search now ('' for none)."""
        if now >= run.seg_deadline:
            return "time limit reached"
        assert run.st is not None
        return "expansion limit reached" if run.st.ctr[K.C_EXP] >= run.limit else ""

    @staticmethod
    def _report(run: _Run, budget: Budget, now: float) -> None:
        st = run.st
        assert st is not None and budget.on_progress is not None
        best = f"best cost {run.improvements[-1]['cost']:.1f}" if run.improving and run.improvements else ""
        budget.on_progress(Progress(int(st.ctr[K.C_EXP]), int(st.ctr[K.C_GEN]), float(st.fv[K.V_BEST_H]),
                                    now - budget.started, run.segment,
                                    phase="improving" if run.improving else "searching", detail=best))

    @staticmethod
    def _lazy_probation(run: _Run, before: int, stop_at: int) -> int:
        """Drop the lazy step checks where repairs cost more than they save; the chunk's end (at a probation mark)."""
        if not run.lazy or run.completed:
            return stop_at
        st = run.st
        assert st is not None
        # the lazy steps' probation is judged at whole multiples of it, whatever the chunks' timing
        if before >= LAZY_PROBATION and before % LAZY_PROBATION == 0 and \
                st.ctr[K.C_STEP_TESTS] > LAZY_MAX_STEPS_PER_EXPANSION * before:
            run.lazy = False  # check steps when generated from now on
            run.stats["lazy_steps_dropped_at"] = before
        return min(stop_at, (before // LAZY_PROBATION + 1) * LAZY_PROBATION)

    def _iteration_over(self, run: _Run, code: int) -> tuple[NDArray[np.int64], float | None]:
        """Record an ended iteration (its path if cheaper, the bound it proves); (its path, the bound)."""
        st = run.st
        assert st is not None
        run.completed.append(run.weight)
        bound = None
        if run.stats["admissible"]:
            bound = A.bound_of(st, run.weight, float(st.fv[K.V_GOAL_G]) if code == K.SOLVED
                               else run.improvements[-1]["cost"])
        if code == K.SOLVED:
            path = K.path_nodes(st, int(st.ctr[K.C_GOAL]))
            # the path's own cost: an ancestor improved after the goal was reached makes it cheaper than g
            cost = min(float(st.fv[K.V_GOAL_G]), self._path_cost(run.lattice, run.spec, path))
        else:
            assert run.best_path is not None
            path, cost = run.best_path, run.improvements[-1]["cost"]
        if A.improved(run.improvements, cost, bound):
            run.best_path = path
            run.improvements.append({"time_s": round(time.perf_counter() - run.t0, 6), "weight": run.weight,
                                     "cost": cost, "bound": bound, "expansions": int(st.ctr[K.C_EXP])})
        run.status, run.message = SOLVED, ""
        return path, bound

    def _finish(self, run: _Run, budget: Budget) -> SegmentResult:
        """The search's result: its work taken off the budget, its stats, its path shortcut."""
        st, stats = run.st, run.stats
        assert st is not None
        if run.status == LIMIT_REACHED and run.best_path is not None:
            # what ended the improvements: "time limit", "expansion limit" or "memory limit"
            stats["stopped"] = "memory limit" if run.message.startswith("memory") else \
                "time limit" if run.message.startswith("time") else "expansion limit"
            run.status, run.message = SOLVED, ""
        stats["loop_s"] = round(time.perf_counter() - run.t_loop, 6)
        expansions = int(st.ctr[K.C_EXP])
        generated = int(st.ctr[K.C_GEN])
        budget.expansions -= expansions
        stats["nodes"] = int(st.ctr[K.C_NODES])
        stats["state_tests"] = int(st.ctr[K.C_STATE_TESTS])
        stats["step_tests"] = int(st.ctr[K.C_STEP_TESTS])
        stats["memory_mb"] = round(_nbytes(st) / 1e6, 1)
        stats["search_s"] = round(time.perf_counter() - run.t0, 6)
        stats["optimal"] = False
        if run.improvements:
            final = run.improvements[-1]
            stats["final_weight"] = final["weight"]
            stats["cost_value"] = final["cost"]
            stats["bound"] = final["bound"]
            stats["optimal"] = bool(stats["admissible"] and ((run.completed and min(run.completed) <= 1.0)
                                                             or final["bound"] == 1.0))
            if self.anytime:
                stats["improvements"] = run.improvements
                stats["weights_completed"] = run.completed
        if run.status != SOLVED or run.best_path is None:
            return SegmentResult(run.status, np.zeros((0, run.lattice.dims), dtype=np.int64), expansions, generated,
                                 run.message, dict(stats))
        keys = K.decode_many(run.spec, run.best_path)
        if self._shortcuts(run.lattice, keys):
            keys = self._shortcut(run.lattice, run.geo, run.work, keys, stats, budget.deadline, run.reverse)
        return SegmentResult(SOLVED, keys, expansions, generated, "", dict(stats))

    @staticmethod
    def _chunk(run: _Run, limit: int, chunk: int, anytime: bool, lazy: bool,
               work_limit: int = NO_WORK_LIMIT) -> tuple[int, K.SearchState | None, int]:
        """One call of the compiled loop, up to ``limit`` expansions and ``work_limit`` state and step tests in all;
        (its code, state, next chunk).

        The next chunk is sized to take about CALL_S.  When the loop asks for
        room the state comes back grown, or None if that would pass the
        memory cap.
        """
        st = run.st
        assert st is not None
        t0 = time.perf_counter()
        before, seen = int(st.ctr[K.C_EXP]), int(st.ctr[K.C_SEEN])
        code = K.run(st, run.spec, run.geo, run.work, run.scratch, limit, anytime, lazy, work_limit, run.children)
        took = time.perf_counter() - t0
        done = int(st.ctr[K.C_EXP]) - before
        if done and took > 0:
            chunk = int(min(max(1, done * CALL_S / took), 1 << 20))
        seen = int(st.ctr[K.C_SEEN]) - seen
        if run.children < NO_WORK_LIMIT and seen and took > 0:
            run.children = int(min(max(MIN_CHILDREN, seen * CALL_S / took), 1 << 24))
        if code != K.NEED_ROOM:
            return code, st, chunk
        return code, _grow(st, run.cap, len(run.spec.moves)), chunk

    def _angle_coef(self, lattice: Lattice) -> float:
        """The heuristics' angle-term coefficient (per angle step)."""
        step_rad = math.radians(lattice.angle_step)
        return lattice.robot.side * step_rad * (ANGLE_WEIGHT if self.heuristic == "modules" else 1.0)

    def _shortcut(self, lattice: Lattice, geo: Geo, work: Any, keys: NDArray[np.int64], stats: dict[str, Any],
                  deadline: float, reverse: bool = False, partial: bool | None = None) -> NDArray[np.int64]:
        """The found path with its wiggles cut out (:mod:`drina.search.shortcut`); the stats say what it saved.

        A reverse search's path (``reverse``) is shortcut the way the robot
        drives it, and returned in the search's order.  ``partial`` (default:
        in the anytime mode) runs the second, partial phase too.
        """
        if partial is None:
            partial = self.anytime
        if reverse:
            return np.ascontiguousarray(self._shortcut(lattice, geo, work, np.ascontiguousarray(keys[::-1]), stats,
                                                       deadline, partial=partial)[::-1])
        t0 = time.perf_counter()
        before = self._path_cost(lattice, None, keys)
        out, passes = shortcut(geo, work, keys, (lattice.origin.x, lattice.origin.y), lattice.resolution,
                               COSTS[self.cost], lattice.robot.side * math.radians(lattice.angle_step),
                               deadline=deadline, partial=partial,
                               diagonal=self.successor_set(lattice.robot.modules) == "diagonal")
        after = self._path_cost(lattice, None, out)
        if not after < before:
            out, after = keys, before
        stats["shortcut"] = {"partial": partial, "cost_before": before, "cost_after": after,
                             "states_before": int(len(keys)),
                             "states_after": int(len(out)), "passes": passes,
                             "time_s": round(time.perf_counter() - t0, 6)}
        stats["cost_value"] = after
        return out

    def _path_cost(self, lattice: Lattice, spec: K.Spec | None, path: NDArray[np.int64]) -> float:
        """The cost of a path of node keys (with ``spec``) or of lattice coordinates (``spec=None``)."""
        x, y, q = lattice.states(path if spec is None else K.decode_many(spec, path))
        if self.cost == "travel":
            return module_travel(lattice.robot, x, y, q)
        return paper_g(lattice.robot, x, y, q)

    def successor_set(self, modules: int) -> str:
        """The successor set used for a robot of ``modules`` modules (resolves ``auto``)."""
        if self.successors != "auto":
            return self.successors
        return "paper" if modules <= AUTO_PAPER_MAX_MODULES else "local"

    def _use_straight_queue(self, robot: Robot) -> bool:
        """Whether the second open list runs: for a robot with a straight shape, unless it would void optimality."""
        return straight_shape(robot) is not None and not (admissible(self.heuristic, self.cost) and self.weight <= 1.0)

    def _unreachable(self, lattice: Lattice, spec: K.Spec, prep: _Prepared, centres: NDArray[np.float64],
                     goal_centres: NDArray[np.float64]) -> str:
        """Which module (if any) cannot reach its goal even alone; '' when all can.

        Module 1 by the paper's inner search (its 4-connected field); every
        module by the 8-connected components of the relaxed mask, which are
        exactly the cells its 16-connected field reaches from the goal.
        """
        i, j = lattice_cell(lattice, centres[0])
        gi, gj = spec.goal[0] - lattice.ix_min, spec.goal[1] - lattice.iy_min
        # module 1's 4-connected field from the goal cell reaches exactly the goal cell's component of free1
        if prep.labels4[gi, gj] == 0 or prep.labels4[i, j] != prep.labels4[gi, gj]:
            return "module 1"
        labels = prep.labels
        for m, (c, g) in enumerate(zip(centres, goal_centres, strict=True)):
            si, sj = lattice_cell(lattice, c)
            here = labels[si, sj]
            if here == 0 or here not in _goal_labels(lattice, labels, g):
                return f"module {m + 1}"
        return ""


def straight_shape(robot: Robot) -> tuple[float, ...] | None:
    """The robot's straight (narrowest) shape: its 'I' if it has one, else all hinges at 0 if that is allowed."""
    if "I" in robot.shapes:
        return tuple(robot.shapes["I"])
    q = (0.0,) * robot.modules
    try:
        return robot.check_angles(q)
    except InputError:
        return None

