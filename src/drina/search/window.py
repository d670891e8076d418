"""A leg of a mission on a big map, planned in a window of the map: preparation in proportion to the leg.

Every per-map array of the fast engine (collision tables, clearance grid,
masks, their components, the heuristic's fields) covers its lattice's grid.
On a map of more than :data:`WINDOW_MIN_CELLS` lattice positions (a 50 m x
50 m floor at 1 cm has 25 M) a leg is first searched in a *window*: the
rectangle about its start and goal robots, widened by a margin
(:func:`first_margin`).  The window is a map of its own (:func:`window_world`:
the obstacles near it, clipped and moved to its corner) whose outer wall is
the window's edge, with a lattice anchored so that its keys are the full
lattice's (:class:`WindowLattice`): the engine prepares and searches it as
any map, at the window's size, and its plan is a plan of the full map (a
state valid in the window keeps the inflation from the window's edge, so
every obstacle it could touch is in the window's map).

A search that ends ``no_path`` in a window proves nothing (the way round may
lie outside), so the window grows (its margin doubled) and the leg is
searched again, up to the whole map, where ``no_path`` is proved; a search
stopped by a limit is not retried.  Windows are kept (:class:`WindowCache`):
a later leg, or a later :meth:`drina.Planner.solve`, whose window fits in the
last one is planned in it, with what the engine prepared for it.  On a big
map the module fields are made on a grid :func:`field_scale` times coarser
than the lattice's (see :mod:`drina.search.goal_fields`).  Smaller maps (every
shipped scenario and test world) are planned on the whole lattice as before.

This module imports no compiled code (the planner's memory check reads it).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely

from drina.kinematics import module_centres
from drina.memory_budget import field_bytes, human, prep_bytes
from drina.problem import Pose
from drina.search.base import LIMIT_REACHED, NO_PATH, Budget, SegmentResult
from drina.search.lattice import Lattice
from drina.world.map import Map

if TYPE_CHECKING:
    from drina.search.fast import FastEngine

#: Maps of more lattice positions than this are planned in windows, and get coarser module fields.
WINDOW_MIN_CELLS = 2_000_000
#: A window's first margin about its leg's robots: this many robot lengths (n modules x side), or ...
MARGIN_ROBOTS = 2.0
#: ... this share of the leg's length (start to goal), whichever is larger.
MARGIN_SHARE = 0.25
#: On a big map, the module fields have at most about this many cells each (see field_scale).
FIELD_CELLS = 250_000


class WindowLattice(Lattice):
    """The lattice of a window of ``full``'s map: the same keys (positions counted from the same start)."""

    def __init__(self, full: Lattice, cells: tuple[int, int, int, int]) -> None:
        ix0, iy0, ix1, iy1 = cells
        res = full.resolution
        x0, y0 = full.origin.x + ix0 * res, full.origin.y + iy0 * res
        world = window_world(full.world, (x0, y0, full.origin.x + ix1 * res, full.origin.y + iy1 * res))
        origin = Pose(full.origin.x - x0, full.origin.y - y0, full.origin.q)
        super().__init__(full.robot, world, origin, full.angle_step)
        # the window's corner lies on the full lattice, so its bounds are exactly these cells
        self.ix_min, self.iy_min, self.ix_max, self.iy_max = ix0, iy0, ix1, iy1
        self.full = full
        self.cells = cells
        #: the window's lower-left corner in the full map
        self.corner = (x0, y0)


def window_world(world: Map, rect: tuple[float, float, float, float]) -> Map:
    """The map of the window ``rect = (x0, y0, x1, y1)`` of ``world``, its corner moved to (0, 0).

    Its wall is the window's edge; its obstacles are ``world``'s clipped to the
    window grown by the inflation and a margin (so that every obstacle point
    within the inflation of the window is kept, and distances up to that margin
    are exact), as polygons.
    """
    x0, y0, x1, y1 = rect
    m = world.inflation + 2.0 * world.resolution + 1.0
    near = world.tree.query(shapely.box(x0 - m, y0 - m, x1 + m, y1 + m))
    obstacles = []
    for k in sorted(int(v) for v in near):
        clipped = shapely.clip_by_rect(world.obstacles[k], x0 - m, y0 - m, x1 + m, y1 + m)
        for part in shapely.get_parts(clipped):
            if isinstance(part, shapely.Polygon) and not part.is_empty and part.area > 0:
                obstacles.append(shapely.transform(part, lambda c: c - np.array([x0, y0])))
    return Map(x1 - x0, y1 - y0, tuple(obstacles), world.resolution, world.inflation, raster=world.raster,
               raster_occupied=world.raster_occupied)


def is_big(lattice: Lattice) -> bool:
    """Whether ``lattice``'s map is planned in windows (more than WINDOW_MIN_CELLS positions)."""
    full = getattr(lattice, "full", lattice)
    nx, ny = full.grid_shape
    return nx * ny > WINDOW_MIN_CELLS


def field_scale(lattice: Lattice) -> int:
    """How many lattice cells one module-field cell spans: 1 on a small map, else an odd number that keeps the
    fields near FIELD_CELLS cells (odd, so that each coarse cell's block of lattice cells is centred on it)."""
    if not is_big(lattice):
        return 1
    nx, ny = lattice.grid_shape
    k = max(1, math.ceil(math.sqrt(nx * ny / FIELD_CELLS)))
    return k if k % 2 == 1 else k + 1


def _robot_box(lattice: Lattice, keys: list[tuple[int, ...]]) -> tuple[float, float, float, float]:
    """The box of the module centres of ``keys``' states, grown by a module side (map coordinates)."""
    x, y, q = lattice.states(np.asarray(keys, dtype=np.int64))
    pts = np.concatenate([module_centres(lattice.robot, x[t], y[t], q[t]) for t in range(len(keys))])
    side = lattice.robot.side
    return (float(pts[:, 0].min()) - side, float(pts[:, 1].min()) - side, float(pts[:, 0].max()) + side,
            float(pts[:, 1].max()) + side)


def first_margin(lattice: Lattice, start: tuple[int, ...], goal: tuple[int, ...]) -> float:
    """A leg's first window margin: MARGIN_ROBOTS robot lengths, or MARGIN_SHARE of the leg, whichever is larger."""
    d = math.hypot(start[0] - goal[0], start[1] - goal[1]) * lattice.resolution
    return max(MARGIN_ROBOTS * lattice.robot.modules * lattice.robot.side, MARGIN_SHARE * d)


def window_cells(lattice: Lattice, start: tuple[int, ...], goal: tuple[int, ...],
                 margin: float) -> tuple[int, int, int, int] | None:
    """The lattice cells ``(ix0, iy0, ix1, iy1)`` of a leg's window with ``margin``; None when it is the whole map."""
    bx0, by0, bx1, by1 = _robot_box(lattice, [start, goal])
    res, o = lattice.resolution, lattice.origin
    cells = (max(lattice.ix_min, math.floor((bx0 - margin - o.x) / res)),
             max(lattice.iy_min, math.floor((by0 - margin - o.y) / res)),
             min(lattice.ix_max, math.ceil((bx1 + margin - o.x) / res)),
             min(lattice.iy_max, math.ceil((by1 + margin - o.y) / res)))
    if cells == (lattice.ix_min, lattice.iy_min, lattice.ix_max, lattice.iy_max):
        return None
    return cells


def describe(lattice: Lattice, what: str) -> str:
    """``what``, and for a window its size (for the progress line)."""
    if not isinstance(lattice, WindowLattice):
        return what
    nx, ny = lattice.grid_shape
    res = lattice.resolution / 100.0
    return f"{what} of a window of {nx * res:.4g} m x {ny * res:.4g} m"


def _inside(inner: tuple[int, int, int, int], outer: tuple[int, int, int, int]) -> bool:
    return outer[0] <= inner[0] and outer[1] <= inner[1] and inner[2] <= outer[2] and inner[3] <= outer[3]


def lattice_bytes(lattice: Lattice) -> float:
    """What preparing ``lattice`` allocates (memory_budget's estimates: its grids and two goals' module fields)."""
    nx, ny = lattice.grid_shape
    k = field_scale(lattice)
    n = lattice.robot.modules
    return prep_bytes(nx, ny, n) + 2 * field_bytes(math.ceil((nx - 1) / k) + 1,
                                                              math.ceil((ny - 1) / k) + 1, n)


def first_windows_bytes(robot: Any, world: Map, start: Pose, goals: tuple[Pose, ...], angle_step: float) -> float:
    """The largest first window's :func:`lattice_bytes` over a mission's legs (the whole map's on a small map)."""
    full = Lattice(robot, world, start, angle_step)
    if not is_big(full):
        return lattice_bytes(full)
    keys = [full.key_of(p, field="start") for p in (start, *goals)]
    worst = 0.0
    for a, b in zip(keys, keys[1:], strict=False):
        cells = window_cells(full, a, b, first_margin(full, a, b))
        worst = max(worst, lattice_bytes(full if cells is None else _Shape(full, cells)))
    return worst


@dataclass
class _Shape:
    """A window's size for the estimates (without making its map)."""

    full: Lattice
    cells: tuple[int, int, int, int]

    @property
    def grid_shape(self) -> tuple[int, int]:
        return self.cells[2] - self.cells[0] + 1, self.cells[3] - self.cells[1] + 1

    @property
    def robot(self) -> Any:
        return self.full.robot


class WindowCache:
    """The last window made (per full lattice): a leg whose window fits in it is planned in it."""

    def __init__(self) -> None:
        self._last: WindowLattice | None = None

    def get(self, lattice: Lattice, cells: tuple[int, int, int, int] | None) -> Lattice:
        """The lattice to plan in: ``lattice`` itself for the whole map (None), else a window holding ``cells``."""
        if cells is None:
            return lattice
        last = self._last
        if last is not None and last.full is lattice and _inside(cells, last.cells):
            return last
        self._last = WindowLattice(lattice, cells)
        return self._last


def search(engine: FastEngine, lattice: Lattice, start: tuple[int, ...], goal: tuple[int, ...], budget: Budget,
           segment: int, windows: WindowCache) -> SegmentResult:
    """One leg, in growing windows of a big map (the module doc); on a small map, on ``lattice`` at once.

    The tries' expansions count in the leg's result, whose stats say which
    windows were tried (``windows``: cells, metres, status, seconds).
    """
    if not is_big(lattice):
        from drina.search.fast_pair import both_ways

        return both_ways(engine, lattice, start, goal, budget, segment)
    margin = first_margin(lattice, start, goal)
    tries: list[dict[str, Any]] = []
    spent = [0, 0]
    while True:
        cells = window_cells(lattice, start, goal, margin)
        win = windows.get(lattice, cells)
        nx, ny = win.grid_shape
        need = lattice_bytes(win)
        t0 = time.perf_counter()
        if need > engine.max_memory:
            res = SegmentResult(LIMIT_REACHED, np.zeros((0, lattice.dims), dtype=np.int64), 0, 0,
                                f"memory limit ({engine.max_memory / 1e9:g} GB) reached: a window of {nx} x {ny} "
                                f"positions would need about {human(need)} to prepare")
        else:
            from drina.search.fast_pair import both_ways  # (compiled code: not imported with this module)

            res = both_ways(engine, win, start, goal, budget, segment)
        res.expansions += spent[0]
        res.generated += spent[1]
        res_m = (round(nx * lattice.resolution / 100.0, 2), round(ny * lattice.resolution / 100.0, 2))
        tries.append({"cells": [nx, ny], "size_m": list(res_m), "whole_map": win is lattice, "status": res.status,
                      "time_s": round(time.perf_counter() - t0, 6)})
        if res.status != NO_PATH or win is lattice:
            res.stats["windows"] = tries
            return res
        spent = [res.expansions, res.generated]
        margin *= 2.0
