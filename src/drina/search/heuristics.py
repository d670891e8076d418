"""Heuristics: the paper's inner single-module A* (equation (8)) and its free space.

The inner search runs on the lattice's position grid.  A cell is free for a
single module when a module centred there fits in *some* orientation, which
needs the centre to keep the module's inscribed radius ``L / 2`` beyond the
inflation from every obstacle and wall.  Module 1's centre moves only by the
linear moves (hinge moves turn the robot about it), so the inner path length is
a lower bound on the linear part of any plan's cost.
"""

from __future__ import annotations

import heapq
import math

import numpy as np
from numpy.typing import NDArray

from drina.search.lattice import Lattice
from drina.world.collision import EPS


def single_module_free(lattice: Lattice) -> NDArray[np.bool_]:
    """Free-space mask of shape ``lattice.grid_shape`` for one module of the robot."""
    gx, gy = lattice.grid_xy()
    pts = np.stack(np.meshgrid(gx, gy, indexing="ij"), axis=-1)
    return lattice.world.point_clearance(pts) >= lattice.robot.side / 2.0 - EPS


class InnerAStar:
    """Shortest 4-connected path length, in map units, from a cell to a fixed goal cell.

    A plain A* with the Manhattan heuristic, as the paper describes; results
    are remembered per start cell, since the outer search asks for the same
    cells many times.
    """

    def __init__(self, free: NDArray[np.bool_], goal: tuple[int, int], resolution: float) -> None:
        self.free = free
        self.goal = goal
        self.resolution = resolution
        self._memo: dict[tuple[int, int], float] = {}
        self.calls = 0

    def __call__(self, cell: tuple[int, int]) -> float:
        hit = self._memo.get(cell)
        if hit is None:
            hit = self._memo[cell] = self._search(cell)
        return hit

    def _search(self, start: tuple[int, int]) -> float:
        self.calls += 1
        free, (gx, gy) = self.free, self.goal
        nx, ny = free.shape
        if not (0 <= start[0] < nx and 0 <= start[1] < ny) or not free[start] or not free[gx, gy]:
            return math.inf
        g = {start: 0}
        heap = [(abs(start[0] - gx) + abs(start[1] - gy), 0, start)]
        while heap:
            _, gc, (cx, cy) = heapq.heappop(heap)
            if (cx, cy) == (gx, gy):
                return gc * self.resolution
            if gc > g[(cx, cy)]:
                continue
            for nxt in ((cx + 1, cy), (cx - 1, cy), (cx, cy + 1), (cx, cy - 1)):
                if 0 <= nxt[0] < nx and 0 <= nxt[1] < ny and free[nxt]:
                    ng = gc + 1
                    if ng < g.get(nxt, 1 << 60):
                        g[nxt] = ng
                        heapq.heappush(heap, (ng + abs(nxt[0] - gx) + abs(nxt[1] - gy), ng, nxt))
        return math.inf
