"""Maps carved around a witness motion: the free space is what the motion sweeps, grown by a clearance.

The swept region is the union, over every phase of every step, of the
convex hulls that hold each module's sweep (the same hulls the exact checker
tests, :func:`drina.world.collision.motion_pieces`), plus the squares of every
state.  Grown by the inflation and a clearance, it is the free space; the
rest of a rectangle about it is obstacle, written as hole-free polygons.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely
import shapely.affinity
from shapely.geometry import Polygon, box
from shapely.geometry.base import BaseGeometry

from drina.generator.motion import Motion
from drina.kinematics import module_corners
from drina.world.collision import motion_pieces

#: Rounding of written vertices (map units): far below any clearance.
VERTEX_DECIMALS = 2
#: Simplification of the grown free space's outline (map units; it can only move the outline by this much).
SIMPLIFY = 0.1
#: Tiles that obstacle pieces are cut into, so that none has a hole (map units).
TILE = 60.0


def swept_region(motion: Motion) -> BaseGeometry:
    """The union of every state's squares and every step's swept hulls."""
    xs, ys, qs = motion.arrays()
    polys = list(shapely.polygons(module_corners(motion.robot, xs, ys, qs).reshape(-1, 4, 2)))
    if len(xs) > 1:
        for piece in motion_pieces(motion.robot, xs[:-1], ys[:-1], qs[:-1], xs[1:], ys[1:], qs[1:]):
            pts = piece.points[:, piece.moving]
            polys.extend(shapely.convex_hull(shapely.multipoints(pts.reshape(-1, pts.shape[-2], 2))))
    return shapely.union_all(polys)


def grown(region: BaseGeometry, by: float) -> BaseGeometry:
    """``region`` grown by ``by`` and a little more, its outline simplified by less than that little."""
    return region.buffer(by + SIMPLIFY, quad_segs=4).simplify(SIMPLIFY * 0.5)


def hole_free(geom: BaseGeometry, depth: int = 0) -> list[Polygon]:
    """``geom``'s polygons, each split until it has no hole (a scenario obstacle is an outline)."""
    out: list[Polygon] = []
    for poly in getattr(geom, "geoms", [geom]):
        if not isinstance(poly, Polygon) or poly.is_empty or poly.area < 1e-6:
            if hasattr(poly, "geoms"):
                out.extend(hole_free(poly, depth))
            continue
        if not poly.interiors or depth > 12:
            out.append(Polygon(poly.exterior))
            continue
        hx, hy = Polygon(poly.interiors[0]).representative_point().coords[0]
        x0, y0, x1, y1 = poly.bounds
        halves = (box(x0, y0, hx, y1), box(hx, y0, x1, y1)) if x1 - x0 >= y1 - y0 else \
            (box(x0, y0, x1, hy), box(x0, hy, x1, y1))
        for half in halves:
            out.extend(hole_free(poly.intersection(half), depth + 1))
    return out


def tiles(geom: BaseGeometry, width: float, height: float) -> list[Polygon]:
    """``geom`` cut into TILE x TILE pieces, each hole-free, rounded and still valid."""
    out = []
    for i in range(int(math.ceil(width / TILE))):
        for j in range(int(math.ceil(height / TILE))):
            part = geom.intersection(box(i * TILE, j * TILE, (i + 1) * TILE, (j + 1) * TILE))
            for poly in hole_free(part):
                p = shapely.set_precision(poly, 10.0 ** -VERTEX_DECIMALS)
                for q in hole_free(p):
                    if q.is_valid and q.area > 1e-4:
                        out.append(q)
    return out


@dataclass
class Carved:
    """A map carved around a motion: its size, its obstacles, and the shift from the motion's coordinates."""

    width: float
    height: float
    obstacles: list[Polygon]
    shift: tuple[float, float]
    free: BaseGeometry = field(repr=False)


def carve(motion: Motion, keep_out: float, margin: float, extra_free: BaseGeometry | None = None,
          walls: list[Polygon] = (), furniture: list[Polygon] = ()) -> Carved:
    """The map whose free space is the motion's sweep grown by ``keep_out`` (inflation plus clearance).

    ``extra_free`` (in the motion's coordinates) is added to the free space
    (rooms, say); ``walls`` are then laid in it, cut where they would come
    within ``keep_out`` of the sweep (doorways), and ``furniture``, each
    piece left out if it would.  The rectangle leaves
    ``margin`` about the free space and is shifted by whole grid cells so
    that its lower-left corner is (0, 0).
    """
    sweep = swept_region(motion)
    free = grown(sweep, keep_out)
    if extra_free is not None:
        free = free.union(extra_free)
    res = motion.resolution
    x0, y0, x1, y1 = free.bounds
    sx = math.floor((x0 - margin) / res) * res
    sy = math.floor((y0 - margin) / res) * res
    width = math.ceil((x1 + margin - sx) / res) * res
    height = math.ceil((y1 + margin - sy) / res) * res
    free = shapely.affinity.translate(free, -sx, -sy)
    solid = box(0.0, 0.0, width, height).difference(free)
    guard = shapely.affinity.translate(grown(sweep, keep_out), -sx, -sy)
    for wall in walls:
        solid = solid.union(shapely.affinity.translate(wall, -sx, -sy).difference(guard))
    for piece in furniture:
        moved = shapely.affinity.translate(piece, -sx, -sy)
        if not moved.intersects(guard):
            solid = solid.union(moved)
    return Carved(float(width), float(height), tiles(solid, width, height), (-sx, -sy),
                  box(0.0, 0.0, width, height).difference(solid))


def shifted(motion: Motion, shift: tuple[float, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The motion's states in the carved map's coordinates."""
    xs, ys, qs = motion.arrays()
    return xs + shift[0], ys + shift[1], qs
