"""The baseline's search: A* over (position, heading, shape) with rigid moves and in-place transitions.

A node is ``(ix, iy, h, s)``: module 1's centre on the lattice's grid, the
heading ``q1 = q1_start + h * heading_step`` and a shape ``s`` (the hinge angles
q2..qn) from a fixed set.  Its edges are the manoeuvres of
:mod:`drina.baseline.patterns`: a rigid move by one grid cell, a rigid turn by
``heading_step`` about module 1's centre, and the predefined in-place
transition to every other shape.  An edge can be taken at a position when its
whole footprint is free there (:mod:`drina.baseline.footprint`); those
answers are computed for the whole grid the first time a node of that heading
and shape is expanded, and kept for the rest of the mission.

``h`` is the shortest 4-connected path of a single module from the node's
cell to the goal cell (module 1's centre moves only by the linear moves) times
the cost of one move, plus the cheapest turn times the headings still to
turn: consistent, so A* returns the cheapest plan in this space.
"""

from __future__ import annotations

import heapq
import itertools
import math
import time
from collections import deque
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
import shapely
from numpy.typing import NDArray

from drina.baseline import footprint, patterns
from drina.baseline.patterns import Manoeuvre
from drina.errors import InputError
from drina.kinematics import module_corners
from drina.robot import Robot
from drina.search.base import LIMIT_REACHED, NO_PATH, SOLVED, Budget, Progress, SegmentResult
from drina.search.heuristics import single_module_free
from drina.search.lattice import Lattice
from drina.search.options import Capabilities, option, validated
from drina.world.collision import CollisionChecker
from drina.world.map import Map

OBJECTIVES = ("paper", "travel")


class BaselineSpace:
    """The baseline's search space for one robot, map and lattice, with the footprint answers it has computed.

    Nothing here depends on the cost being minimised, so the variants share
    one space (see :func:`space_for`).
    """

    def __init__(self, robot: Robot, world: Map, lattice: Lattice, heading_step: float) -> None:
        self.lattice = lattice
        self.robot = robot
        self.world = world
        step = lattice.angle_step
        k = heading_step / step
        if abs(k - round(k)) > 1e-9 or round(k) < 1 or lattice.heading_steps % round(k):
            raise InputError(
                f"must be a multiple of the angle step {step:g} that divides 360, got {heading_step:g}",
                field="planner.heading_step",
            )
        self.heading_step = float(heading_step)
        self.turn_keys = int(round(k))
        self.headings = lattice.heading_steps // self.turn_keys
        self.nx, self.ny = lattice.grid_shape
        gx, gy = lattice.grid_xy()
        self.px, self.py = (a.ravel() for a in np.meshgrid(gx, gy, indexing="ij"))
        self.points = shapely.points(self.px, self.py)
        self.parts = footprint.obstacle_parts(world)
        self.selfcheck = patterns.SelfCollision(robot)
        self._square: NDArray[np.bool_] | None = None
        self._state: dict[tuple[int, int], NDArray[np.bool_]] = {}
        self._base: dict[int, list[Manoeuvre]] = {}
        self._out: dict[tuple[int, int], list[Edge]] = {}
        self.shapes: list[tuple[int, ...]] = []
        self.shape_names: list[str] = []
        for name, q in robot.shapes.items():
            kq = self._shape_keys(q)
            if kq is not None:
                self.add_shape(kq, name)
        self.grids = 0
        self.grid_time = 0.0

    # -- naming states ---------------------------------------------------------
    def _shape_keys(self, q: tuple[float, ...]) -> tuple[int, ...] | None:
        lat = self.lattice
        k = (np.asarray(q[1:], dtype=float) - lat.q0[1:]) / lat.angle_step
        if np.any(np.abs(k - np.round(k)) > 1e-6):
            return None
        k = np.round(k).astype(np.int64)
        if np.any(k < lat.k_min) or np.any(k > lat.k_max):
            return None
        return tuple(int(v) for v in k)

    def add_shape(self, k: tuple[int, ...], name: str) -> int:
        """Index of the shape with hinge keys ``k``, added to the set if new."""
        if k in self.shapes:
            return self.shapes.index(k)
        self.shapes.append(k)
        self.shape_names.append(name)
        self._base.clear()  # every shape now has one more transition
        self._out.clear()
        return len(self.shapes) - 1

    def q_of(self, h: int, s: int) -> NDArray[np.float64]:
        lat = self.lattice
        q = np.empty(self.robot.modules)
        q[0] = lat.q0[0] + h * self.heading_step
        q[1:] = lat.q0[1:] + np.asarray(self.shapes[s]) * lat.angle_step
        return q

    def node_of_key(self, key: tuple[int, ...], name: str) -> tuple[int, int, int, int] | None:
        """``(ix, iy, h, s)`` of a lattice key, or None when its heading is not one of the baseline's."""
        if key[2] % self.turn_keys:
            return None
        s = self.add_shape(tuple(int(v) for v in key[3:]), name)
        return key[0] - self.lattice.ix_min, key[1] - self.lattice.iy_min, key[2] // self.turn_keys, s

    def key_of(self, ix: int, iy: int, h: int, s: int) -> NDArray[np.int64]:
        lat = self.lattice
        return np.array((ix + lat.ix_min, iy + lat.iy_min, h * self.turn_keys, *self.shapes[s]), dtype=np.int64)

    # -- footprints ------------------------------------------------------------
    def _free(self, pieces: NDArray[np.float64], mask: NDArray[np.bool_] | None) -> NDArray[np.bool_]:
        t0 = time.perf_counter()
        out = np.zeros(self.nx * self.ny, dtype=bool)
        idx = np.arange(out.size) if mask is None else np.flatnonzero(mask.ravel())
        if idx.size:
            out[idx] = footprint.footprint_free(self.world, self.parts, pieces, self.px[idx], self.py[idx], self.points[idx])
            self.grids += 1
        self.grid_time += time.perf_counter() - t0
        return out.reshape(self.nx, self.ny)

    def _grid_offsets(self, q: NDArray[np.float64]) -> list[tuple[int, int]] | None:
        """Each module's centre in whole grid cells when every square is axis-aligned, else None."""
        c = module_corners(self.robot, 0.0, 0.0, q)
        edge = c[:, 1] - c[:, 0]
        if np.any(np.abs(edge).min(axis=1) > 1e-9):
            return None
        cells = c.mean(axis=1) / self.lattice.resolution
        if np.any(np.abs(cells - np.round(cells)) > 1e-9):
            return None
        return [(int(a), int(b)) for a, b in np.round(cells)]

    def _aligned_square(self) -> NDArray[np.bool_]:
        """Where an axis-aligned module square centred on the grid position is valid."""
        if self._square is None:
            h = self.robot.side / 2.0
            sq = np.array([[[-h, -h], [h, -h], [h, h], [-h, h]]])
            self._square = self._free(patterns.pad(sq), None)
        return self._square

    def state_free(self, h: int, s: int) -> NDArray[np.bool_]:
        """Grid of the positions where shape ``s`` at heading ``h`` is valid.

        With every square axis-aligned on whole cells this is the AND of one
        square's grid shifted to each module (exact); otherwise the footprint
        test of the shape's squares.
        """
        got = self._state.get((h, s))
        if got is not None:
            return got
        q = self.q_of(h, s)
        if not self.selfcheck.ok(np.zeros((1, 2)), q[None, :]):
            got = np.zeros((self.nx, self.ny), dtype=bool)
        else:
            offsets = self._grid_offsets(q)
            if offsets is not None:
                sq = self._aligned_square()
                got = np.ones_like(sq)
                for dx, dy in offsets:
                    got &= shifted(sq, dx, dy)
            else:
                got = self._free(patterns.pad(module_corners(self.robot, 0.0, 0.0, q)), None)
        self._state[(h, s)] = got
        return got

    def manoeuvres(self, h: int, s: int) -> list[Manoeuvre]:
        """Every manoeuvre that starts in shape ``s`` at heading ``h`` (footprints not yet tested).

        Turns and transitions are built once per shape at heading 0 and
        rotated to the others; moves are built per heading (they stay on the grid).
        """
        rob, lat, sc = self.robot, self.lattice, self.selfcheck
        res, step = lat.resolution, lat.angle_step
        out = [patterns.move(rob, self.q_of(h, s), d, res, step, sc) for d in ((1, 0), (-1, 0), (0, 1), (0, -1))]
        base = self._base.get(s)
        if base is None:
            q = self.q_of(0, s)
            base = []
            if self.headings > 1:
                base += [patterns.turn(rob, q, sign, self.heading_step, res, step, sc) for sign in (1, -1)]
            for t in range(len(self.shapes)):
                if t != s:
                    m = patterns.transition(rob, q, self.q_of(0, t), f"{self.shape_names[s]} -> {self.shape_names[t]}",
                                            res, step, sc)
                    if m is not None:
                        base.append(m)
            self._base[s] = base
        return out + [patterns.rotated(m, h * self.heading_step) if h else m for m in base]

    def edges_from(self, h: int, s: int) -> list[Edge]:
        """Every edge out of heading ``h`` and shape ``s``, with the grid of positions where it is free.

        An edge needs both end states valid, so only those positions are
        tested; a rigid move of axis-aligned squares by one cell sweeps
        exactly the union of its end squares, so for those both ends suffice.
        """
        got = self._out.get((h, s))
        if got is not None:
            return got
        here = self.state_free(h, s)
        aligned = self._grid_offsets(self.q_of(h, s)) is not None and self.lattice.resolution <= self.robot.side
        got = []
        for m in self.manoeuvres(h, s):
            end = m.steps.sum(axis=0)
            h2 = (h + int(end[2]) // self.turn_keys) % self.headings
            if m.kind == patterns.TRANSITION:
                s2 = self.shapes.index(tuple(int(a + b) for a, b in zip(self.shapes[s], end[3:], strict=True)))
            else:
                s2 = s
            both = here & shifted(self.state_free(h2, s2), int(end[0]), int(end[1]))
            if not m.self_ok:
                ok = np.zeros_like(here)
            elif m.kind == patterns.MOVE and aligned:
                ok = both
            else:
                ok = self._free(m.pieces, both)
            got.append(Edge(int(end[0]), int(end[1]), h2, s2, ok, m))
        self._out[(h, s)] = got
        return got

    def min_turn_cost(self, objective: str) -> float:
        """The cheapest rigid turn of any shape (a lower bound per heading step still to turn)."""
        if self.headings <= 1:
            return 0.0
        costs = [m.cost(objective) for s in range(len(self.shapes)) for m in self.manoeuvres(0, s) if m.kind == patterns.TURN]
        return min(costs) if costs else 0.0


class Edge(NamedTuple):
    """An edge of the search: the change of cell, heading and shape, where it is free, and its manoeuvre."""

    dix: int
    diy: int
    heading: int
    shape: int
    free: NDArray[np.bool_]
    manoeuvre: Manoeuvre


def shifted(grid: NDArray[np.bool_], dx: int, dy: int) -> NDArray[np.bool_]:
    """``out[i, j] = grid[i + dx, j + dy]``, False where that falls outside the grid."""
    out = np.zeros_like(grid)
    nx, ny = grid.shape
    if abs(dx) >= nx or abs(dy) >= ny:
        return out
    out[max(0, -dx):nx - max(0, dx), max(0, -dy):ny - max(0, dy)] = grid[max(0, dx):nx - max(0, -dx), max(0, dy):ny - max(0, -dy)]
    return out


_SPACES: dict[tuple, BaselineSpace] = {}


def space_for(checker: CollisionChecker, lattice: Lattice, heading_step: float) -> BaselineSpace:
    """The search space of a mission, shared by the variants that plan the same problem one after another.

    Kept per (robot and map objects, start pose, angle step, heading step); only
    the most recent few are kept.
    """
    key = (id(checker.robot), id(checker.map), lattice.origin, lattice.angle_step, float(heading_step))
    sp = _SPACES.get(key)
    if sp is None or sp.world is not checker.map or sp.robot is not checker.robot:
        while len(_SPACES) >= 4:
            _SPACES.pop(next(iter(_SPACES)))
        sp = _SPACES[key] = BaselineSpace(checker.robot, checker.map, lattice, heading_step)
    return sp


def grid_distance(free: NDArray[np.bool_], goal: tuple[int, int]) -> NDArray[np.float64]:
    """4-connected BFS distance (in cells) from ``goal`` over ``free`` cells; inf where unreachable."""
    nx, ny = free.shape
    dist = np.full(free.shape, np.inf)
    if not (0 <= goal[0] < nx and 0 <= goal[1] < ny) or not free[goal]:
        return dist
    flat = free.ravel()
    d = np.full(flat.size, -1, dtype=np.int64)
    g = goal[0] * ny + goal[1]
    d[g] = 0
    queue = deque([g])
    while queue:
        c = queue.popleft()
        cx, cy = divmod(c, ny)
        for nb, inside in ((c + ny, cx + 1 < nx), (c - ny, cx > 0), (c + 1, cy + 1 < ny), (c - 1, cy > 0)):
            if inside and flat[nb] and d[nb] < 0:
                d[nb] = d[c] + 1
                queue.append(nb)
    dist.ravel()[d >= 0] = d[d >= 0]
    return dist


@dataclass(frozen=True)
class BaselineOptions:
    """The baseline's options."""

    cost: str = option("paper", "what the search minimises: `paper` (equation (6), as DRiNA* does) or `travel` "
                                "(module travel, closer to an energy objective)", choices=OBJECTIVES)
    heading_step: float = option(90.0, "the rigid turn in degrees (90: axis-aligned tetromino shapes on a grid)",
                                 low=0.0, high=360.0, open_low=True)


class BaselineEngine:
    """The predefined-pattern planner, as an engine of :func:`drina.plan` (options: :class:`BaselineOptions`)."""

    name = "baseline"
    Options = BaselineOptions
    #: optimal over its own pattern space, which is not the lattice's: its no_path proves nothing for DRiNA*
    capabilities = Capabilities(optimal_at_unit_weight=True, anytime=False, proves_no_path=False)

    def __init__(self, **options: Any) -> None:
        self.options = validated(BaselineOptions, options)
        self.cost = self.options.cost
        self.heading_step = self.options.heading_step

    def search(
        self,
        checker: CollisionChecker,
        lattice: Lattice,
        start: tuple[int, ...],
        goal: tuple[int, ...],
        budget: Budget,
        segment: int = 0,
    ) -> SegmentResult:
        sp = space_for(checker, lattice, self.heading_step)
        grids0, gtime0 = sp.grids, sp.grid_time
        empty = np.zeros((0, lattice.dims), dtype=np.int64)
        a = sp.node_of_key(start, "start" if segment == 0 else f"goal {segment - 1}")
        b = sp.node_of_key(goal, f"goal {segment}")
        if a is None or b is None:
            msg = (f"the goal's heading is not the start's plus a multiple of {sp.heading_step:g} degrees, "
                   "and the baseline turns only in those steps")
            return SegmentResult(NO_PATH, empty, 0, 0, msg, {"heading_step": sp.heading_step})
        free = single_module_free(lattice)
        dist = grid_distance(free, (b[0], b[1]))
        lin = lattice.resolution * (1.0 if self.cost == "paper" else float(sp.robot.modules))
        turn_lb = sp.min_turn_cost(self.cost)
        H = sp.headings
        paper = self.cost == "paper"
        nx, ny = sp.nx, sp.ny

        def encode(ix: int, iy: int, h: int, s: int) -> int:
            return ((s * H + h) * nx + ix) * ny + iy

        def hval(ix: int, iy: int, h: int) -> float:
            dh = abs(h - b[2]) % H
            return float(dist[ix, iy]) * lin + turn_lb * min(dh, H - dh)

        start_node, goal_node = encode(*a), encode(*b)
        h0 = hval(a[0], a[1], a[2])
        g_best: dict[int, float] = {start_node: 0.0}
        parent: dict[int, tuple[int, Manoeuvre] | None] = {start_node: None}
        closed: set[int] = set()
        tie = itertools.count()
        heap = [(h0, next(tie), start_node, a)]
        expansions = generated = 0
        status, message = NO_PATH, "the search space was exhausted"
        if not sp.state_free(a[2], a[3])[a[0], a[1]]:
            heap.clear()
            message = "the start is not valid in the baseline's model"
        elif not math.isfinite(h0):
            heap.clear()
            message = "a single module cannot reach the goal from the start"
        best_h, last_report = h0, time.perf_counter()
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
            _, _, node, (ix, iy, h, s) = heapq.heappop(heap)
            if node in closed:
                continue
            if node == goal_node:
                status, message = SOLVED, ""
                break
            closed.add(node)
            expansions += 1
            g = g_best[node]
            for dix, diy, h2, s2, ok, m in sp.edges_from(h, s):
                if not ok[ix, iy]:
                    continue
                jx, jy = ix + dix, iy + diy
                child = encode(jx, jy, h2, s2)
                g2 = g + (m.paper_g if paper else m.module_travel)
                if child in closed or g2 >= g_best.get(child, math.inf):
                    continue
                hv = hval(jx, jy, h2)
                generated += 1
                g_best[child] = g2
                parent[child] = (node, m)
                best_h = min(best_h, hv)
                heapq.heappush(heap, (g2 + hv, next(tie), child, (jx, jy, h2, s2)))
        budget.expansions -= expansions
        stats = {
            "heading_step": sp.heading_step,
            "cost": self.cost,
            "shapes": list(sp.shape_names),
            "footprint_grids": sp.grids - grids0,
            "footprint_time_s": round(sp.grid_time - gtime0, 6),
        }
        if status != SOLVED:
            return SegmentResult(status, empty, expansions, generated, message, stats)
        chain: list[Manoeuvre] = []
        cur = goal_node
        while parent[cur] is not None:
            prev, m = parent[cur]  # type: ignore[misc]
            chain.append(m)
            cur = prev
        chain.reverse()
        stats["manoeuvres"] = _summary(chain)
        path = _expand(lattice, sp.key_of(*a), chain)
        _check(checker, lattice, path)
        return SegmentResult(SOLVED, path, expansions, generated, "", stats)


def _expand(lattice: Lattice, start_key: NDArray[np.int64], chain: list[Manoeuvre]) -> NDArray[np.int64]:
    """Lattice keys of every step of the manoeuvres, from the start key."""
    steps = np.concatenate([m.steps for m in chain], axis=0) if chain else np.zeros((0, lattice.dims), dtype=np.int64)
    keys = start_key[None, :] + np.vstack((np.zeros((1, lattice.dims), dtype=np.int64), np.cumsum(steps, axis=0)))
    return lattice.wrap(keys)


def _summary(chain: list[Manoeuvre]) -> dict[str, int]:
    """How many moves, turns and transitions a plan makes (transitions by label)."""
    out: dict[str, int] = {}
    for m in chain:
        key = m.label.split(" (")[0] if m.kind == patterns.TRANSITION else m.kind
        out[key] = out.get(key, 0) + 1
    return out


def _check(checker: CollisionChecker, lattice: Lattice, keys: NDArray[np.int64]) -> None:
    """The footprint tests must agree with the collision checker on the final path; a disagreement is a bug."""
    x, y, q = lattice.states(keys)
    ok = checker.states_valid(x, y, q)
    if len(keys) > 1:
        ok[1:] &= checker.steps_valid(x[:-1], y[:-1], q[:-1], x[1:], y[1:], q[1:])
    if not bool(np.all(ok)):
        bad = int(np.flatnonzero(~ok)[0])
        raise RuntimeError(f"baseline: state or step {bad} of its own plan fails the collision checker (a bug)")
