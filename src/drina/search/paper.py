"""The paper's DRiNA* (Algorithm 1), kept faithful so it can be run and measured as written.

Outer A* over lattice keys ``(ix, iy, k1..kn)``.  Successors: the 5 linear
moves times the 3^n hinge moves, minus the null move.  ``g`` by equation (6)
(see :mod:`drina.costs`), ``h`` by equation (8): the inner single-module A*
path length from the child's position to the goal plus ``L`` times the summed
angle differences (radians).  A child is kept when it is inside the map and
the joint ranges, collision-free, and (unlike the paper, which checks states
only) when the step to it is collision-free along its motion.  The goal test
is the exact goal key.

Choices the paper leaves open: ties in ``f`` go to the larger ``g`` (deeper
node) and then to the older entry; children whose inner A* finds no path
(``h`` infinite) can never reach the goal and are dropped.
"""

from __future__ import annotations

import heapq
import itertools
import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from drina.search.base import LIMIT_REACHED, NO_PATH, SOLVED, Budget, Progress, SegmentResult
from drina.search.heuristics import InnerAStar, single_module_free
from drina.search.lattice import Lattice, paper_moves
from drina.search.options import Capabilities, option, validated
from drina.world.collision import CollisionChecker


@dataclass(frozen=True)
class PaperOptions:
    """The paper engine's one option."""

    weight: float = option(1.0, "`f = g + weight * h`: 1 is the paper's optimal search, 0 Dijkstra's")


class PaperEngine:
    """DRiNA* as in the paper: vectorised over each node's children, plain Python otherwise."""

    name = "paper"
    Options = PaperOptions
    capabilities = Capabilities(optimal_at_unit_weight=True, anytime=False, proves_no_path=True)

    def __init__(self, **options: Any) -> None:
        self.options = validated(PaperOptions, options)
        self.weight = self.options.weight

    def search(
        self,
        checker: CollisionChecker,
        lattice: Lattice,
        start: tuple[int, ...],
        goal: tuple[int, ...],
        budget: Budget,
        segment: int = 0,
    ) -> SegmentResult:
        robot = checker.robot
        moves = paper_moves(robot.modules)
        free = single_module_free(lattice)
        gcell = (goal[0] - lattice.ix_min, goal[1] - lattice.iy_min)
        inner = InnerAStar(free, gcell, lattice.resolution)
        step_rad = math.radians(lattice.angle_step)
        side = robot.side
        res = lattice.resolution
        turns = lattice.heading_steps
        goal_k = np.asarray(goal[2:], dtype=np.int64)
        move_cost = res * np.abs(moves[:, :2]).sum(axis=1) + side * step_rad * np.abs(moves[:, 2:]).sum(axis=1)

        def angle_h(keys: np.ndarray) -> np.ndarray:
            d = np.abs(keys[:, 2:] - goal_k)
            d[:, 0] = np.minimum(d[:, 0], turns - d[:, 0])
            return side * step_rad * d.sum(axis=1)

        def h_of(keys: np.ndarray) -> np.ndarray:
            pos = np.array(
                [inner((int(k[0]) - lattice.ix_min, int(k[1]) - lattice.iy_min)) for k in keys], dtype=float
            ) if len(keys) else np.zeros(0)
            return pos + angle_h(keys)

        start_arr = np.asarray(start, dtype=np.int64)[None, :]
        h0 = float(h_of(start_arr)[0])
        best_h = h0
        parent: dict[tuple[int, ...], tuple[int, ...] | None] = {start: None}
        g_best: dict[tuple[int, ...], float] = {start: 0.0}
        closed: set[tuple[int, ...]] = set()
        tie = itertools.count()
        heap: list[tuple[float, float, int, tuple[int, ...]]] = [(self.weight * h0, -0.0, next(tie), start)]
        expansions = generated = 0
        last_report = time.perf_counter()
        status, message = NO_PATH, "the search space was exhausted"
        if not math.isfinite(h0):
            heap.clear()
            message = "a single module cannot reach the goal from the start"
        t_loop = time.perf_counter()
        while heap:
            if expansions >= budget.expansions:
                status, message = LIMIT_REACHED, "expansion limit reached"
                break
            now = time.perf_counter()
            if now >= budget.deadline:
                status, message = LIMIT_REACHED, "time limit reached"
                break
            if budget.on_progress is not None and now - last_report >= budget.progress_every:
                last_report = now
                budget.on_progress(Progress(expansions, generated, best_h, now - budget.started, segment))
            _, neg_g, _, key = heapq.heappop(heap)
            if key in closed:
                continue
            if key == goal:
                status, message = SOLVED, ""
                break
            closed.add(key)
            expansions += 1
            g_cur = g_best[key]
            cur = np.asarray(key, dtype=np.int64)
            children = lattice.wrap(cur + moves)
            ok = lattice.in_bounds(children)
            idx = np.flatnonzero(ok)
            idx = np.array([i for i in idx if tuple(children[i]) not in closed], dtype=np.intp)
            if idx.size == 0:
                continue
            kids = children[idx]
            x, y, q = lattice.states(kids)
            valid = checker.states_valid(x, y, q)
            kids, idx = kids[valid], idx[valid]
            if idx.size == 0:
                continue
            px, py, pq = lattice.states(cur[None, :])
            m = len(idx)
            step_ok = checker.steps_valid(
                np.repeat(px, m), np.repeat(py, m), np.repeat(pq, m, axis=0), x[valid], y[valid], q[valid]
            )
            kids, idx = kids[step_ok], idx[step_ok]
            generated += len(idx)
            hs = h_of(kids)
            gs = g_cur + move_cost[idx]
            for kid, g, h in zip(kids, gs, hs, strict=True):
                if not math.isfinite(h):
                    continue
                t = tuple(int(v) for v in kid)
                if g < g_best.get(t, math.inf):
                    g_best[t] = float(g)
                    parent[t] = key
                    best_h = min(best_h, float(h))
                    heapq.heappush(heap, (float(g + self.weight * h), -float(g), next(tie), t))
        budget.expansions -= expansions
        loop_s = time.perf_counter() - t_loop
        stats = {"inner_searches": inner.calls, "h_start": h0, "weight": self.weight, "loop_s": round(loop_s, 6)}
        if status != SOLVED:
            return SegmentResult(status, np.zeros((0, lattice.dims), dtype=np.int64), expansions, generated, message, stats)
        path = [goal]
        while parent[path[-1]] is not None:
            path.append(parent[path[-1]])  # type: ignore[arg-type]
        return SegmentResult(SOLVED, np.array(path[::-1], dtype=np.int64), expansions, generated, "", stats)
