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
import shapely
from numpy.typing import ArrayLike, NDArray

from drina.kinematics import module_centres
from drina.problem import Problem
from drina.robot import Robot
from drina.search.lattice import Lattice
from drina.world.collision import EPS
from drina.world.map import Map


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


# -- geodesic distances of module centres -----------------------------------------
def centre_clearance(robot: Robot, world: Map) -> float:
    """How far a module's centre must stay from every obstacle and wall: inflation + L/2.

    A module's square contains the disc of radius ``L / 2`` about its centre,
    so in every valid state (and all along every valid motion) each module
    centre keeps at least this distance from the raw obstacles and the wall.
    """
    return float(world.inflation) + robot.side / 2.0


class CentreGeodesic:
    """Exact Euclidean shortest-path lengths in the free region of one module's centre.

    The region is the map shrunk by :func:`centre_clearance` minus the
    obstacles grown by it.  The grown obstacles' round corners are polygons
    whose vertices lie on the true arcs (their chords run inside), and the
    clearance is reduced by ``slack``: the polygonal region contains the true
    one, so every length reported here is at most the true geodesic distance.
    Lengths come from a visibility graph over the region's reflex vertices.
    """

    def __init__(self, robot: Robot, world: Map, *, quad_segs: int = 4, slack: float = 1e-6) -> None:
        c = centre_clearance(robot, world) - slack
        self.region = _centre_region(world, c, quad_segs)
        # visibility is tested against a slightly larger region, so that a segment
        # running along the boundary counts as visible despite rounding
        self._test = self.region.buffer(10 * slack, quad_segs=1) if not self.region.is_empty else self.region
        shapely.prepare(self._test)
        verts = _reflex_vertices(self.region)
        self.vertices = verts
        m = len(verts)
        self._vdist = np.zeros((0, 0))
        if m:
            ia, ib = np.triu_indices(m, k=1)
            seg = np.stack((verts[ia], verts[ib]), axis=1)
            vis = shapely.covers(self._test, shapely.linestrings(seg)) if len(seg) else np.zeros(0, dtype=bool)
            w = np.linalg.norm(verts[ia] - verts[ib], axis=1)
            graph = np.full((m, m), np.inf)
            graph[ia[vis], ib[vis]] = w[vis]
            graph[ib[vis], ia[vis]] = w[vis]
            np.fill_diagonal(graph, 0.0)
            from scipy.sparse.csgraph import shortest_path

            dense = np.where(np.isfinite(graph), graph, 0.0)
            self._vdist = shortest_path(dense, method="D", directed=False)
            self._vdist[~np.isfinite(self._vdist)] = np.inf

    def _visible(self, p: NDArray[np.float64]) -> NDArray[np.bool_]:
        if not len(self.vertices):
            return np.zeros(0, dtype=bool)
        seg = np.stack((np.broadcast_to(p, self.vertices.shape), self.vertices), axis=1)
        return shapely.covers(self._test, shapely.linestrings(seg))

    def distance(self, a: ArrayLike, b: ArrayLike) -> float:
        """Shortest path length from point ``a`` to point ``b`` (inf if not connected)."""
        a = np.asarray(a, dtype=float)
        b = np.asarray(b, dtype=float)
        if self.region.is_empty:
            return math.inf
        if shapely.covers(self._test, shapely.linestrings(np.stack((a, b)))):
            return float(np.linalg.norm(a - b))
        va, vb = self._visible(a), self._visible(b)
        if not va.any() or not vb.any():
            return math.inf
        da = np.linalg.norm(self.vertices[va] - a, axis=1)
        db = np.linalg.norm(self.vertices[vb] - b, axis=1)
        sub = self._vdist[np.ix_(np.flatnonzero(va), np.flatnonzero(vb))]
        return float((da[:, None] + sub + db[None, :]).min())


def _centre_region(world: Map, c: float, quad_segs: int) -> shapely.Geometry:
    outer = shapely.box(c, c, world.width - c, world.height - c) if min(world.width, world.height) > 2 * c else None
    if outer is None:
        return shapely.Polygon()
    if not world.obstacles:
        return outer
    grown = shapely.union_all([o.buffer(c, quad_segs=quad_segs) for o in world.obstacles])
    return outer.difference(grown)


def _reflex_vertices(region: shapely.Geometry) -> NDArray[np.float64]:
    """Vertices where the region's boundary turns away from its interior (the only bends of shortest paths)."""
    from shapely.geometry.polygon import orient

    out = []
    polys = getattr(region, "geoms", [region])
    for poly in polys:
        if poly.is_empty or poly.geom_type != "Polygon":
            continue
        poly = orient(poly, 1.0)
        for ring in (poly.exterior, *poly.interiors):
            pts = np.asarray(ring.coords)[:-1]
            if len(pts) < 3:
                continue
            prev = np.roll(pts, 1, axis=0)
            nxt = np.roll(pts, -1, axis=0)
            e1, e2 = pts - prev, nxt - pts
            cross = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
            out.append(pts[cross < 0])
    return np.concatenate(out) if out else np.zeros((0, 2))


def module_travel_lower_bound(problem: Problem) -> float:
    """A lower bound on any plan's ``module_travel``: sum over segments and modules of geodesic centre distances.

    For each leg of the mission (start to goal 0, goal 0 to goal 1, ...) and
    each module, the exact Euclidean shortest-path length (see
    :class:`CentreGeodesic`) from the module's centre at the leg's start to
    its centre at the leg's goal, summed.  ``inf`` when some centre cannot
    reach its goal.  (``module_travel`` measures each step's straight chord,
    so a plan could undercut this by the amount its chords cut corners: well
    below 0.1 % on the shipped maps.)
    """
    geo = CentreGeodesic(problem.robot, problem.world)
    poses = [problem.start, *problem.goals]
    total = 0.0
    for a, b in zip(poses, poses[1:], strict=False):
        ca = module_centres(problem.robot, a.x, a.y, np.asarray(a.q))
        cb = module_centres(problem.robot, b.x, b.y, np.asarray(b.q))
        for p, q in zip(ca, cb, strict=True):
            total += geo.distance(p, q)
    return total
