"""The fast engine: the paper's search space, compiled, with better heuristics and an anytime mode.

Same robot, map, lattice, successors (by default the paper's), goal test and
plan as :mod:`drina.search.paper`; what changes is how the work is done:

* everything that depends only on the map and the goal is computed once per
  segment: the heuristic's distance fields, the obstacle clearance field, the
  bucketed obstacle edges, the angle tables of the kinematics;
* the search loop, the collision tests and the heuristic run compiled
  (numba, cached on disk), states are single ``int64`` keys in an
  open-addressing hash table, and each state's validity and ``h`` are
  computed once, when it is first generated;
* a segment whose goal a single module cannot reach (the relaxation behind
  the paper's inner A*) ends at once with ``no_path``;
* every segment is searched from its start and from its goal at once, in
  alternating turns of a fixed amount of work; the first path wins
  (:meth:`FastEngine._interleaved`).  A search from the goal tests each step
  the way the robot will drive it, and its path is turned round.

Options (all keyword arguments of :class:`FastEngine`, and fields of a
scenario's ``planner:`` section; ``docs/engines.md`` has the details):

``weight`` (default 5)
    ``f = g + weight * h``.
``heuristic`` (default ``modules``)
    ``paper``: equation (8), module 1's 4-connected free-space distance to its
    goal cell plus ``L * sum |dq|`` (radians).  ``modules``: the sum over all
    modules of each centre's free-space distance to its goal centre (one
    Dijkstra field per module) plus the same angle term.
``cost`` (default ``travel``)
    ``paper``: equation (6).  ``travel``: module travel, the distance moved by
    all module centres.
``successors`` (default ``auto``: ``paper`` up to five modules, ``local`` above)
    ``paper``: the 5 * 3^n - 1 moves; ``diagonal``: those and the diagonal
    linear moves, 9 * 3^n - 1; ``local``: 30 n - 16 moves; ``single``: 4 + 10 n
    moves that change at most one hinge (see :mod:`drina.search.lattice`).
``anytime`` (default False)
    After the first solution, lower the weight and continue (ARA*) until the
    time limit; each improvement is reported in the stats with the bound it
    proves when the heuristic is admissible for the cost.
``shortcut`` (default True)
    Replace stretches of the found path by cheaper direct lattice paths
    (:mod:`drina.search.shortcut`; paper and diagonal successor sets).
``refine`` (default False)
    In the anytime mode: half of the improvement time goes to searches
    inside a tube about the best path (:func:`path_tube`), each result
    shortcut and kept when cheaper.
``split`` (default False)
    In the anytime mode: half of the improvement time goes to planning the
    best path's two halves again, each from the state in the middle of the
    path outwards (see :meth:`FastEngine._split_halves`); the joined path is
    kept when cheaper.
``paper_seed`` (default unset)
    True: find the first path on the paper's moves (a subset of the
    diagonal set's, so a path of the diagonal lattice), shortcut it on
    diagonal moves, and let the diagonal search improve on it (pruned by its
    cost); unset: so for ``successors="diagonal"`` in the anytime mode;
    False: never.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import time
from collections.abc import Generator
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage

from drina.costs import module_travel, paper_g
from drina.errors import InputError
from drina.kinematics import module_centres
from drina.robot import Robot
from drina.search import fast_kernels as K
from drina.search import window
from drina.search.base import LIMIT_REACHED, NO_PATH, SOLVED, Budget, Progress, SegmentResult, check_number, check_weight
from drina.search.fast_improve import REFINE_SHARE, SPLIT_SHARE, Improvements
from drina.search.fast_state import (  # noqa: F401 - _nbytes and _grow are used by the tests through here
    _compacted,
    _grow,
    _nbytes,
    _Paused,
    _rehash,
    _resume,
    _reversed,
    _short_of_room,
    _start_search,
    _work,
)
from drina.search.fast_tube import _goal_labels, _grid_position, lattice_cell, path_tube  # noqa: F401
from drina.search.goal_fields import FieldCache, GoalFields, OutOfTime, check_time
from drina.search.lattice import Lattice, successor_moves
from drina.search.shortcut import shortcut
from drina.search.window import WindowCache
from drina.world.collision import EPS, CollisionChecker
from drina.world.fast_geometry import Geo, build_geo, grid_clearance, make_work

HEURISTICS = {"paper": K.H_PAPER, "modules": K.H_MODULES}
COSTS = {"paper": K.COST_PAPER, "travel": K.COST_TRAVEL}

#: (heuristic, cost) pairs whose heuristic is consistent (hence admissible) for that cost model.
CONSISTENT = {("paper", "paper")}

DEFAULTS: dict[str, Any] = {
    "weight": 5.0,
    "heuristic": "modules",
    "cost": "travel",
    "successors": "auto",
    "anytime": False,
}

#: Lazy step checks are dropped for the rest of a search when, after this many expansions, ...
LAZY_PROBATION = 2000
#: ... they have cost more than this many step tests per expansion (repairs of blocked states).
LAZY_MAX_STEPS_PER_EXPANSION = 30

#: The anytime mode stops improving this share of its time (at most SHORTCUT_RESERVE_MAX_S) before its
#: deadline, for shortcutting the final path.
SHORTCUT_RESERVE = 0.05
SHORTCUT_RESERVE_MAX_S = 1.0

#: The successor sets whose paths are shortcut (by direct lattice paths of the same set).
SHORTCUT_SETS = ("paper", "diagonal")



#: The searches' turns (see FastEngine._interleaved), in state and step tests (the loop's main cost, counted, so
#: that a search's course never depends on the machine's speed): about half a second on the development machine.
SLICE = 60_000
#: (a work limit that never stops the loop)
NO_WORK_LIMIT = 1 << 62


#: With ``successors="auto"``: the paper's set up to this many modules (1,214 moves for five), else ``local``.
AUTO_PAPER_MAX_MODULES = 5


def admissible(heuristic: str, cost: str) -> bool:
    """Whether ``heuristic`` never overestimates the remaining ``cost`` (and is consistent)."""
    return (heuristic, cost) in CONSISTENT


def next_weight(w: float) -> float:
    """The anytime mode's weight schedule: halve the excess over 1, then 1."""
    nxt = 1.0 + (w - 1.0) / 2.0
    return 1.0 if nxt < 1.1 else nxt


@dataclass
class _Prepared:
    geo: Geo
    free1: NDArray[np.bool_]
    relaxed: NDArray[np.bool_]
    #: 8-connected components of ``relaxed`` (0: blocked), for the reachability test
    labels: NDArray[np.int32]
    #: 4-connected components of ``free1`` (0: blocked): module 1's reachability (the paper's inner search)
    labels4: NDArray[np.int32]


class FastEngine(Improvements):
    """The compiled DRiNA* engine (see the module doc for the options)."""

    name = "fast"

    def __init__(
        self,
        weight: float = DEFAULTS["weight"],
        heuristic: str = DEFAULTS["heuristic"],
        cost: str = DEFAULTS["cost"],
        successors: str = DEFAULTS["successors"],
        anytime: bool = DEFAULTS["anytime"],
        angle_weight: float = 1.0,
        straight_queue: bool | None = None,
        straight_weight: float = 25.0,
        align_weight: float = 5.0,
        lazy_steps: bool = True,
        max_memory_gb: float = 1.5,
        shortcut: bool = True,
        refine: bool = False,
        split: bool = False,
        paper_seed: bool | None = None,
    ) -> None:
        check_weight(weight)
        if heuristic not in HEURISTICS:
            raise InputError(f"unknown heuristic {heuristic!r} (known: {', '.join(HEURISTICS)})", field="planner.heuristic")
        if cost not in COSTS:
            raise InputError(f"unknown cost {cost!r} (known: {', '.join(COSTS)})", field="planner.cost")
        for name, value in (("anytime", anytime), ("shortcut", shortcut), ("refine", refine), ("split", split),
                            ("lazy_steps", lazy_steps)):
            if not isinstance(value, bool):
                raise InputError(f"must be true or false, got {value!r}", field=f"planner.{name}")
        if paper_seed is not None and not isinstance(paper_seed, bool):
            raise InputError(f"must be true, false or unset, got {paper_seed!r}", field="planner.paper_seed")
        if paper_seed and successors != "diagonal":
            raise InputError("paper_seed needs successors: diagonal (the paper's moves are a subset of those only)",
                             field="planner.paper_seed")
        if straight_queue is not None and not isinstance(straight_queue, bool):
            raise InputError(f"must be true, false or unset, got {straight_queue!r}", field="planner.straight_queue")
        for name, value in (("angle_weight", angle_weight), ("straight_weight", straight_weight),
                            ("align_weight", align_weight)):
            check_number(value, f"planner.{name}")
        check_number(max_memory_gb, "planner.max_memory_gb", zero=False)
        if successors != "auto":
            successor_moves(successors, 2)  # validates the name
        self.weight = float(weight)
        self.heuristic = heuristic
        self.cost = cost
        self.successors = successors
        self.anytime = anytime
        self.angle_weight = float(angle_weight)
        self.straight_queue = straight_queue
        self.straight_weight = float(straight_weight)
        self.align_weight = float(align_weight)
        self.lazy_steps = bool(lazy_steps)
        self.max_memory = float(max_memory_gb) * 1e9
        self.shortcut = shortcut
        self.refine = refine
        self.split = split
        self.paper_seed = paper_seed
        self._prepared: dict[int, tuple[Lattice, _Prepared]] = {}
        self._field_cache = FieldCache()  # shared with the copies that seed searches make
        self._windows = WindowCache()  # a big map's windows (drina.search.window), shared as the field cache
        # before any budget starts: compiling (first run after installing) or loading the kernels
        # from numba's disk cache must not eat the caller's time limit
        warm_up()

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
        check_time(budget, "free-space components", segment, nx * ny)
        labels, _ = ndimage.label(relaxed, structure=np.ones((3, 3), dtype=bool))
        check_time(budget, "module 1's free-space components", segment, nx * ny)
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
        fparams = np.array([x0, y0, res, coef, robot.side * step_rad * self.straight_weight, self.align_weight, robot.side,
                            1.0 if reverse else 0.0, *made.grid])
        no_tube = np.zeros((1, 1, n), dtype=np.int64)
        spec = K.Spec(moves, move_lin, move_cost, lo, size, stride, goal_c, goal_key, HEURISTICS[self.heuristic],
                      COSTS[self.cost], field4, mfields, fparams, shape_k, no_tube, no_tube)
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
        # a big map's leg in windows about it, each searched by _interleaved (drina.search.window)
        return window.search(self, lattice, start, goal, budget, segment, self._windows)

    def _interleaved(self, lattice: Lattice, start: tuple[int, ...], goal: tuple[int, ...], budget: Budget,
                     segment: int) -> SegmentResult:
        """Search from the start and from the goal at once, in turns of SLICE state and step tests each.

        Each search keeps its own state and half the memory cap.  The first
        path found wins, and in the anytime mode its search goes on improving
        it with the rest of the time; a search that exhausts its space, or
        finds a module that cannot reach its goal, proves that there is no
        path.  A confined start and a confined goal are each hard for the
        search that begins there and easy for the one that ends there (a
        weighted search's heuristic pulls every module towards its goal with
        no regard for how the start's shape must change), so the pair turns
        each direction's slow cases into the other's quick ones, at about
        twice the work of the better one.  Every expansion of both counts
        against the limits.
        """
        cap = self.max_memory / 2
        ends = ((start, goal), (goal, start))
        runs: list = [None, None]  # each made when it first runs, so that it starts with the other's work counted
        spent = [0, 0]  # each search's expansions as of its last pause
        owed = [0, 0]  # the other's expansions since this one last ran
        started = [False, False]
        ended: list[SegmentResult | None] = [None, None]
        turn = 0
        while True:
            i = turn if ended[turn] is None else 1 - turn
            turn = 1 - i
            try:
                if not started[i]:
                    runs[i] = self._search(lattice, *ends[i], budget, segment, reverse=i == 1, pause=self.anytime,
                                           sliced=True, mem_cap=cap, spent_before=owed[i])
                got = runs[i].send(owed[i]) if started[i] else next(runs[i])
            except StopIteration as stop:
                res = ended[i] = stop.value
                self._owe(owed, i, res.expansions - spent[i])
                spent[i] = res.expansions
                if res.status != LIMIT_REACHED or not res.message.startswith("memory") or ended[1 - i] is not None:
                    return self._winner(runs, i, res, spent, ended, budget)
                continue  # out of its memory share: the other goes on alone
            started[i] = True
            owed[i] = 0
            self._owe(owed, i, got.expansions - spent[i])
            spent[i] = got.expansions
            if got.keys is not None:  # the first path (anytime mode): improve it, the other search dropped
                self._drop(runs, 1 - i, spent, ended, budget, lattice.dims)
                return self._winner(runs, i, _resume(runs[i], owed[i]), spent, ended, budget)

    @staticmethod
    def _drop(runs: list, t: int, spent: list[int], ended: list[SegmentResult | None], budget: Budget,
              dims: int) -> None:
        """Close search ``t`` (if still running) and take its expansions off the budget (a paused search has not)."""
        if ended[t] is None:
            if runs[t] is not None:
                runs[t].close()
            budget.expansions -= spent[t]
            ended[t] = SegmentResult("stopped", np.zeros((0, dims), dtype=np.int64), spent[t], 0)

    @staticmethod
    def _owe(owed: list[int], i: int, n: int) -> None:
        """Search ``i`` made ``n`` more expansions: each other search takes them off its limit when it next runs."""
        for t in range(len(owed)):
            if t != i:
                owed[t] += n

    def _winner(self, runs: list, i: int, res: SegmentResult, spent: list[int], ended: list[SegmentResult | None],
                budget: Budget) -> SegmentResult:
        """The segment's result from search ``i``'s, with the other's work counted (and its search closed)."""
        j = 1 - i
        self._drop(runs, j, spent, ended, budget, res.path.shape[1] if res.path.ndim == 2 else 2)
        other = ended[j]
        assert other is not None
        names = ("forward", "reverse")
        res.stats["search"] = names[i]
        res.stats["searches"] = {names[i]: {"expansions": res.expansions, "ended": res.status, "won": True},
                                 names[j]: {"expansions": other.expansions, "ended": other.status}}
        res.expansions += other.expansions
        res.generated += other.generated
        return _reversed(res) if i == 1 else res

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
        first_deadline: float | None = None,
        spent_before: int = 0,
        mem_cap: float | None = None,
        sliced: bool = False,
    ) -> Generator[_Paused, int, SegmentResult]:
        """One direction's search (a generator: with ``pause``, it yields once, at its first solution).

        With ``reverse`` the search runs from ``start`` (the segment's goal) to
        ``goal`` (the segment's start), testing each step in the direction the
        robot will drive it; its path is returned in the search's order.

        ``first_deadline`` ends the search if no path is found by then;
        ``spent_before`` expansions of the limit are someone else's; ``mem_cap``
        replaces the engine's memory cap.  Resumed with ``send(n)``, it takes
        ``n`` more expansions off its limit (spent by the other direction).
        """
        t0 = time.perf_counter()
        robot = lattice.robot
        n = robot.modules
        queues = 2 if self._use_straight_queue(robot) else 1
        try:
            prep = self._prepare(lattice, budget, segment)
            spec, goal_centres = self._spec(lattice, prep, goal, need_fields=self.heuristic == "modules" or queues > 1,
                                            reverse=reverse, budget=budget, segment=segment, start=start)
        except OutOfTime as stop:
            return SegmentResult(LIMIT_REACHED, np.zeros((0, lattice.dims), dtype=np.int64), 0, 0,
                                 f"time limit reached while preparing ({stop})",
                                 {"prepare_s": round(time.perf_counter() - t0, 6)})
        geo = prep.geo
        work = make_work(n)
        stats: dict[str, Any] = {
            "weight": self.weight,
            "heuristic": self.heuristic,
            "cost": self.cost,
            "successors": self.successor_set(n),
            "moves": int(len(spec.moves)),
            "anytime": self.anytime,
            "admissible": admissible(self.heuristic, self.cost),
        }
        start_c = np.asarray(start, dtype=np.int64)
        sx, sy, sq = lattice.states(start_c[None, :])
        s_centres = module_centres(robot, sx[0], sy[0], sq[0])
        start_key = int(K.encode(spec, start_c))
        h0 = float(K.heuristic(spec, start_c, s_centres, lattice.heading_steps)) if start_key != spec.goal_key else 0.0
        stats["h_start"] = h0
        # a single module's relaxation: no path for it means no path for the robot
        blocked = self._unreachable(lattice, spec, prep, s_centres, goal_centres)
        stats["prepare_s"] = round(time.perf_counter() - t0, 6)
        empty = np.zeros((0, lattice.dims), dtype=np.int64)
        if blocked:
            return SegmentResult(NO_PATH, empty, 0, 0, f"a single module cannot reach the goal: {blocked}", stats)
        stats["queues"] = queues
        limit = budget.expansions - spent_before
        cap = self.max_memory if mem_cap is None else mem_cap
        chunk = 256
        slice_end = SLICE
        improvements: list[dict[str, Any]] = []
        completed: list[float] = []  # weights whose iteration finished
        weight = self.weight
        best_path: NDArray[np.int64] | None = None
        seg_deadline = budget.deadline
        lazy = self.lazy_steps
        refine_deadline: float | None = None
        split_deadline: float | None = None
        status, message = NO_PATH, "the search space was exhausted"
        improving = False  # in the anytime mode's improvement phase
        seeded = self._seeds(n)
        seed_exp = seed_gen = 0
        seed_loop = 0.0
        if seeded:
            # the first path on the paper's moves (a subset of this set's), then this set's search improves on it
            sres = self._seed_search(lattice, start, goal, budget, segment, reverse, first_deadline, spent_before, cap)
            seed_exp, seed_gen = sres.expansions, sres.generated
            seed_loop = float(sres.stats.get("loop_s", 0.0))
            seed_stats: dict[str, Any] = {"successors": "paper", "moves": sres.stats.get("moves"),
                                          "status": sres.status, "expansions": seed_exp,
                                          "search_s": sres.stats.get("search_s"), "loop_s": seed_loop}
            if sres.status != SOLVED:
                # no path (a module cannot reach its goal) or a limit: the seed's outcome is the segment's
                budget.expansions -= seed_exp
                return SegmentResult(sres.status, empty, seed_exp, seed_gen, sres.message,
                                     {**sres.stats, **stats, "seed": seed_stats})
            keys0 = sres.path
            cost0 = seed_stats["cost"] = self._path_cost(lattice, None, keys0)
            if self.anytime and self._shortcuts(lattice, keys0):
                # on this set's direct paths: the incumbent that prunes the search below
                keys0 = self._shortcut(lattice, geo, work, keys0, {}, budget.deadline, reverse)
                cost0 = seed_stats["cost_after_shortcut"] = self._path_cost(lattice, None, keys0)
            stats["seed"] = seed_stats
            best_path = np.array([K.encode(spec, row) for row in keys0], dtype=np.int64)
            improvements.append({"time_s": round(time.perf_counter() - t0, 6), "weight": self.weight, "cost": cost0,
                                 "bound": None, "expansions": seed_exp, "successors": "paper"})
            status, message = SOLVED, ""
            limit -= seed_exp
            if self.anytime:
                improving = True
                if pause:
                    limit -= yield _Paused(keys0, seed_exp, seed_gen, 0, seed_loop)
                seg_deadline, refine_deadline, split_deadline = self._improvement_deadlines(budget, time.perf_counter())
                if self._drop_angle_term(spec):
                    h0 = float(K.heuristic(spec, start_c, s_centres, lattice.heading_steps))
        st = _start_search(spec, geo, work, start_c, s_centres, h0, self.weight, queues)
        if seeded and self._prunes():
            st.fv[K.V_PRUNE] = improvements[-1]["cost"]
        last_report = time.perf_counter()
        t_loop = time.perf_counter()
        while not seeded or self.anytime:
            now = time.perf_counter()
            if now >= seg_deadline or (first_deadline is not None and best_path is None and now >= first_deadline):
                status, message = LIMIT_REACHED, "time limit reached"
                break
            if st.ctr[K.C_EXP] >= limit:
                status, message = LIMIT_REACHED, "expansion limit reached"
                break
            if budget.on_progress is not None and now - last_report >= budget.progress_every:
                last_report = now
                best = f"best cost {improvements[-1]['cost']:.1f}" if improving and improvements else ""
                budget.on_progress(Progress(int(st.ctr[K.C_EXP]), int(st.ctr[K.C_GEN]), float(st.fv[K.V_BEST_H]),
                                            now - budget.started, segment,
                                            phase="improving" if improving else "searching", detail=best))
            before = int(st.ctr[K.C_EXP])
            slicing = sliced and best_path is None
            if slicing and _work(st) >= slice_end:
                # another search's turn (see _interleaved); resumed, its expansions come off the limit
                limit -= yield _Paused(None, before, int(st.ctr[K.C_GEN]), _nbytes(st), time.perf_counter() - t_loop)
                slice_end = _work(st) + SLICE
                continue
            stop_at = min(limit, before + chunk)
            if lazy and not completed:
                # the lazy steps' probation is judged at whole multiples of it, whatever the chunks' timing
                if before >= LAZY_PROBATION and before % LAZY_PROBATION == 0 and \
                        st.ctr[K.C_STEP_TESTS] > LAZY_MAX_STEPS_PER_EXPANSION * before:
                    lazy = False  # repairs cost more than the lazy checks save here: check steps when generated
                    stats["lazy_steps_dropped_at"] = before
                stop_at = min(stop_at, (before // LAZY_PROBATION + 1) * LAZY_PROBATION)
            # lazy step checks until the first solution; the anytime mode's later iterations re-parent states
            # whose descendants may lie on the returned path, so they check every step when they offer it
            code, grown, chunk = self._chunk(st, spec, geo, work, stop_at, chunk, self.anytime,
                                             lazy and not completed, cap, slice_end if slicing else NO_WORK_LIMIT)
            if code == K.NEED_ROOM:
                if grown is None:
                    status, message = LIMIT_REACHED, f"memory limit ({cap / 1e9:g} GB) reached"
                    break
                st = grown
                continue
            if code != K.SOLVED and code != K.EXHAUSTED:
                continue
            if code == K.EXHAUSTED and best_path is None:
                break
            # an iteration is over: a solution, or (after one) nothing cheaper than the incumbent
            completed.append(weight)
            bound = self._bound(st, weight, float(st.fv[K.V_GOAL_G]) if code == K.SOLVED
                                else improvements[-1]["cost"]) if stats["admissible"] else None
            if code == K.SOLVED:
                path = K.path_nodes(st, int(st.ctr[K.C_GOAL]))
                # the path's own cost: an ancestor improved after the goal was reached makes it cheaper than g
                cost = min(float(st.fv[K.V_GOAL_G]), self._path_cost(lattice, spec, path))
            else:
                path, cost = best_path, improvements[-1]["cost"]
            if not improvements or cost < improvements[-1]["cost"] - 1e-9 or (
                    bound is not None and bound < (improvements[-1]["bound"] or math.inf)):
                best_path = path
                improvements.append({
                    "time_s": round(time.perf_counter() - t0, 6),
                    "weight": weight,
                    "cost": cost,
                    "bound": bound,
                    "expansions": int(st.ctr[K.C_EXP]),
                })
            status, message = SOLVED, ""
            if not self.anytime or weight <= 1.0 or bound == 1.0:
                break
            if not improving:
                improving = True
                if pause:
                    # hand over (see _interleaved); resumed, the other search's expansions come off the limit
                    limit -= yield _Paused(K.decode_many(spec, path), int(st.ctr[K.C_EXP]), int(st.ctr[K.C_GEN]),
                                           _nbytes(st), time.perf_counter() - t_loop)
                    now = time.perf_counter()
                seg_deadline, refine_deadline, split_deadline = self._improvement_deadlines(budget, now)
                if self._drop_angle_term(spec):
                    K.recompute_h(st, spec, geo)
            if self._prunes():
                # no state whose g + h reaches the incumbent's cost can lead to a cheaper path
                st.fv[K.V_PRUNE] = improvements[-1]["cost"]
            weight = next_weight(weight)
            K.ara_restart(st, weight)
        if status == LIMIT_REACHED and best_path is not None:
            # what ended the improvements: "time limit", "expansion limit" or "memory limit"
            stats["stopped"] = "memory limit" if message.startswith("memory") else \
                "time limit" if message.startswith("time") else "expansion limit"
            status, message = SOLVED, ""
        stats["loop_s"] = round(time.perf_counter() - t_loop + seed_loop, 6)
        expansions = int(st.ctr[K.C_EXP]) + seed_exp
        budget.expansions -= expansions
        stats["nodes"] = int(st.ctr[K.C_NODES])
        stats["state_tests"] = int(st.ctr[K.C_STATE_TESTS])
        stats["step_tests"] = int(st.ctr[K.C_STEP_TESTS])
        stats["memory_mb"] = round(_nbytes(st) / 1e6, 1)
        stats["search_s"] = round(time.perf_counter() - t0, 6)
        if improvements:
            final = improvements[-1]
            stats["final_weight"] = final["weight"]
            stats["cost_value"] = final["cost"]
            stats["bound"] = final["bound"]
            stats["optimal"] = bool(stats["admissible"] and ((completed and min(completed) <= 1.0)
                                                             or final["bound"] == 1.0))
            if self.anytime:
                stats["improvements"] = improvements
                stats["weights_completed"] = completed
        else:
            stats["optimal"] = False
        if status != SOLVED or best_path is None:
            return SegmentResult(status, empty, expansions, int(st.ctr[K.C_GEN]) + seed_gen, message, stats)
        keys = K.decode_many(spec, best_path)
        if self._shortcuts(lattice, keys):
            keys = self._shortcut(lattice, geo, work, keys, stats, budget.deadline, reverse)
        generated = int(st.ctr[K.C_GEN]) + seed_gen
        if refine_deadline is not None and not stats["optimal"] and len(keys) > 2:
            st = grown = None  # the tube searches get the memory cap to themselves
            keys = self._refine(lattice, spec, geo, work, keys, stats, refine_deadline, budget)
            # the tube searches' expansions and loop time count with the first search's
            expansions += stats["refine"]["expansions"]
            stats["loop_s"] = round(stats["loop_s"] + stats["refine"]["loop_s"], 6)
        if split_deadline is not None and not stats["optimal"] and len(keys) > 2:
            st = grown = None  # the halves' searches get the memory cap to themselves
            keys = self._split_halves(lattice, keys, stats, split_deadline, budget, segment, reverse)
            expansions += stats["split"]["expansions"]
            generated += stats["split"]["generated"]
            stats["loop_s"] = round(stats["loop_s"] + stats["split"]["loop_s"], 6)
        return SegmentResult(SOLVED, keys, expansions, generated, "", stats)

    def _improvement_deadlines(self, budget: Budget, now: float) -> tuple[float, float | None, float | None]:
        """When the anytime mode's ARA* iterations, its tube refinement and its split re-planning (if on) must stop."""
        # the improvement phase gets this segment's share of the remaining time
        seg_deadline = now + budget.share_left(now)
        if self.shortcut:
            # leave the shortcutting of the final path some of that time
            seg_deadline -= min(SHORTCUT_RESERVE_MAX_S, SHORTCUT_RESERVE * (seg_deadline - now))
        split_deadline = None
        if self.split:
            # the split re-planning gets the last share of it
            split_deadline, seg_deadline = seg_deadline, now + (1.0 - SPLIT_SHARE) * (seg_deadline - now)
        if not self.refine:
            return seg_deadline, None, split_deadline
        # and the tube refinement its share of what is left
        return now + (1.0 - REFINE_SHARE) * (seg_deadline - now), seg_deadline, split_deadline

    def _drop_angle_term(self, spec: K.Spec) -> bool:
        """For the improvement phase: the module heuristic's angle term overestimates module travel, so drop it.

        Returns whether it was dropped (then h must be computed again)."""
        if self.heuristic != "modules" or spec.fparams[K.P_ANGLE_COEF] <= 0:
            return False
        spec.fparams[K.P_ANGLE_COEF] = 0.0
        return True

    def _seeds(self, modules: int) -> bool:
        """Whether the first path is sought on the paper's moves (option ``paper_seed``)."""
        if self.paper_seed is None:
            return self.anytime and self.successor_set(modules) == "diagonal"
        return self.paper_seed

    def _seed_search(self, lattice: Lattice, start: tuple[int, ...], goal: tuple[int, ...], budget: Budget,
                     segment: int, reverse: bool, first_deadline: float | None, spent_before: int,
                     mem_cap: float) -> SegmentResult:
        """The first path on the paper's moves: this search without its anytime mode, shortcutting or refinement.

        Same weight, heuristic, cost, queues, step checks and direction; its
        path is in the search's order.  Its expansions are left on ``budget``
        (the caller counts them with its own).
        """
        eng = copy.copy(self)  # shares the map's preparation, which does not depend on the moves
        eng.successors, eng.paper_seed, eng.max_memory = "paper", False, mem_cap
        eng.anytime = eng.shortcut = eng.refine = eng.split = False
        return _resume(eng._search(lattice, start, goal, dataclasses.replace(budget), segment, reverse=reverse,
                                   first_deadline=first_deadline, spent_before=spent_before))

    def _chunk(self, st: K.SearchState, spec: K.Spec, geo: Geo, work: Any, limit: int, chunk: int, anytime: bool,
               lazy: bool, cap: float, work_limit: int = NO_WORK_LIMIT) -> tuple[int, K.SearchState | None, int]:
        """One call of the compiled loop, up to ``limit`` expansions and ``work_limit`` state and step tests in all;
        (its code, state, next chunk).

        The next chunk is sized to take about 0.1 s.  When the loop asks for
        room the state comes back grown, or None if that would pass the
        memory cap.
        """
        t0 = time.perf_counter()
        before = int(st.ctr[K.C_EXP])
        code = K.run(st, spec, geo, work, limit, anytime, lazy, work_limit)
        took = time.perf_counter() - t0
        done = int(st.ctr[K.C_EXP]) - before
        if done and took > 0:
            chunk = int(min(max(64, done * 0.1 / took), 1 << 20))
        if code != K.NEED_ROOM:
            return code, st, chunk
        return code, _grow(st, cap, len(spec.moves)), chunk

    def _angle_coef(self, lattice: Lattice) -> float:
        """The heuristics' angle-term coefficient (per angle step)."""
        step_rad = math.radians(lattice.angle_step)
        return lattice.robot.side * step_rad * (self.angle_weight if self.heuristic == "modules" else 1.0)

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

    @staticmethod
    def _bound(st: K.SearchState, weight: float, cost: float) -> float:
        """The suboptimality bound that ARA*'s OPEN and INCONS prove for a path of ``cost`` (h consistent)."""
        lb = float(K.lower_bound_open(st))
        return 1.0 if lb >= cost else min(weight, cost / lb) if lb > 0 else weight

    def _prunes(self) -> bool:
        """Whether h (in the improvement phase) never overestimates the cost, so that states may be pruned by it.

        The paper's pair is consistent; the module heuristic without its angle
        term is the sum of each module's free-space distance to its goal, which
        no path of the modules can beat, up to the field's discretisation (a
        16-connected grid, interpolated bilinearly): so for module travel the
        pruning is a close approximation, and the stats claim no bound for it.
        """
        return admissible(self.heuristic, self.cost) or (self.heuristic, self.cost) == ("modules", "travel")

    def successor_set(self, modules: int) -> str:
        """The successor set used for a robot of ``modules`` modules (resolves ``auto``)."""
        if self.successors != "auto":
            return self.successors
        return "paper" if modules <= AUTO_PAPER_MAX_MODULES else "local"

    def _use_straight_queue(self, robot: Robot) -> bool:
        if straight_shape(robot) is None:
            return False
        if self.straight_queue is not None:
            return bool(self.straight_queue)
        # default: on, except where it would void an optimality claim
        return not (admissible(self.heuristic, self.cost) and self.weight <= 1.0)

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


_WARM = False


def warm_up() -> None:
    """Compile, or load from numba's disk cache, every kernel of the engine: once per process.

    Two tiny searches (two modules, three grid steps past a box), an anytime
    one and an optimal one, run the search loop, its restarts, the heuristic
    fields, the collision tests, the bound and the shortcutting; what growing
    the search's arrays calls from Python is compiled on its own.  :class:`FastEngine` calls it when it is created, which
    :func:`drina.plan` does before the mission's time limit starts: the first
    plan after installing spends a few minutes compiling, later processes
    about a second loading, and neither counts against the limit.
    """
    global _WARM
    if _WARM:
        return
    _WARM = True  # first: the warm-up's own engine must not warm up again
    from shapely.geometry import box

    from drina.problem import Pose
    from drina.world.map import Map

    robot = Robot(2, 10.0)
    world = Map(100.0, 60.0, (box(45.0, 0.0, 55.0, 15.0),), resolution=5.0, inflation=1.0)
    start, goal = Pose(20.0, 30.0, (0.0, 0.0)), Pose(35.0, 30.0, (0.0, 0.0))
    lattice = Lattice(robot, world, start, 90.0)
    # The default search (two queues, anytime), and an optimal one (one queue, admissible heuristic: its bound).
    for engine in (FastEngine(weight=2.0, anytime=True), FastEngine(weight=1.0, heuristic="paper", cost="paper")):
        # No time limit: on a fresh cache, compiling takes minutes, and a search whose deadline passed while
        # it compiled would stop before the kernels that run after its loop (shortcutting) were compiled.
        res = engine.search(CollisionChecker(robot, world), lattice, lattice.key_of(start, field="start"),
                            lattice.key_of(goal, field="goal"), Budget.of(math.inf, 100_000))
        if res.status != SOLVED:  # pragma: no cover - the warm-up problem is solvable
            raise RuntimeError(f"drina's warm-up search ended {res.status}: {res.message}")
    # The search above is too small for its arrays to grow: compile what growing them calls from Python too
    # (the room test, the rehash of a grown table, the compaction of full queues).
    state = K.new_state(1, 1, 4, 1.0)
    _short_of_room(state, 1)
    K.rehash(state.htab, state.nkey, 1)
    K.compact_queues(state)


def straight_shape(robot: Robot) -> tuple[float, ...] | None:
    """The robot's straight (narrowest) shape: its 'I' if it has one, else all hinges at 0 if that is allowed."""
    if "I" in robot.shapes:
        return tuple(robot.shapes["I"])
    q = (0.0,) * robot.modules
    try:
        return robot.check_angles(q)
    except InputError:
        return None


