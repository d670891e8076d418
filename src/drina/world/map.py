"""A planar map: a walled rectangle with polygon obstacles, grown by an inflation.

The raw obstacles are kept as given; the planner keeps ``inflation`` of
clearance from them and from the outer wall, which is the same as staying out
of the obstacles grown by a disc of that radius (the exact Minkowski sum, not
a polygonal approximation of it).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray
from shapely.geometry import Polygon, box

from drina.errors import InputError


@dataclass(frozen=True)
class Map:
    """``width`` x ``height`` rectangle (origin at the lower-left corner), its boundary a wall."""

    width: float
    height: float
    obstacles: tuple[Polygon, ...] = ()
    resolution: float = 1.0
    inflation: float = 2.0
    #: the field a raster came from (``map.image``, ``map.ros_map``), "" for a map of polygons only
    raster: str = ""
    #: the fraction of that raster's pixels that are obstacles
    raster_occupied: float = 0.0
    _tree: shapely.STRtree = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for name in ("width", "height", "resolution"):
            v = getattr(self, name)
            if not np.isfinite(v) or v <= 0:
                raise InputError(f"must be a positive number, got {v!r}", field=f"map.{name}")
        if not np.isfinite(self.inflation) or self.inflation < 0:
            raise InputError(f"must be a number >= 0, got {self.inflation!r}", field="map.inflation")
        obs = tuple(o if isinstance(o, shapely.Geometry) else Map.polygon(o, field=f"map.obstacles[{i}]")
                    for i, o in enumerate(self.obstacles))
        obs = tuple(o for o in obs if not o.is_empty)
        object.__setattr__(self, "obstacles", obs)
        object.__setattr__(self, "_tree", shapely.STRtree(list(obs)))

    @classmethod
    def from_polygons(cls, width: float, height: float, polygons: Sequence[Any] = (), *, resolution: float = 1.0,
                      inflation: float = 2.0) -> Map:
        """A ``width`` x ``height`` map (cm) with obstacles given as plain lists ``[[x, y], ...]`` (or shapely polygons).

        ``Map.from_polygons(200, 120, [[[80, 0], [120, 0], [120, 45], [80, 45]]])`` is the map of a
        scenario's ``map: {size: [200, 120], obstacles: [...]}``; a bad polygon raises InputError naming it.
        """
        if isinstance(polygons, (str, bytes)) or not isinstance(polygons, Sequence):
            raise InputError("must be a list of polygons", field="map.obstacles")
        return cls(float(width), float(height), tuple(polygons), float(resolution), float(inflation))

    @classmethod
    def from_array(cls, occupancy: ArrayLike, resolution: float, origin: Sequence[float] = (0.0, 0.0), *,
                   inflation: float = 2.0, size: Sequence[float] | None = None, grid: float | None = None) -> Map:
        """A map from an occupancy array: ``occupancy[j, i]`` is the cell whose lower-left corner is
        ``origin + (i, j) * resolution`` (row 0 is the bottom, as in a ROS OccupancyGrid; flip an image's
        rows with ``np.flipud``).

        Any nonzero value (True, 100, -1 for unknown) is an obstacle.  ``resolution`` is a cell's side
        (cm); ``size`` the map's (default: up to the array's far corner); ``grid`` the planning grid's
        step (default ``resolution``).
        """
        from drina.world.raster import mask_to_polygons

        occ = np.asarray(occupancy)
        if occ.ndim != 2 or occ.size == 0:
            raise InputError(f"must be a 2-D array of cells, got shape {occ.shape}", field="occupancy")
        if not np.isfinite(resolution) or resolution <= 0:
            raise InputError(f"must be a positive number, got {resolution!r}", field="resolution")
        ox, oy = (float(v) for v in origin)
        rows, cols = occ.shape
        w, h = (float(v) for v in size) if size is not None else (ox + cols * resolution, oy + rows * resolution)
        polys = mask_to_polygons(np.flipud(occ != 0), float(resolution), (ox, oy), field="occupancy")
        return cls(w, h, tuple(polys), float(grid if grid is not None else resolution), float(inflation),
                   raster="occupancy", raster_occupied=float(np.count_nonzero(occ)) / occ.size)

    @staticmethod
    def polygon(vertices: Sequence[Sequence[float]], *, field: str = "map.obstacles") -> Polygon:
        """Build a valid obstacle polygon from ``[[x, y], ...]`` or raise InputError."""
        try:
            pts = np.asarray(vertices, dtype=float)
        except (TypeError, ValueError):
            raise InputError("must be a list of [x, y] vertices with numeric coordinates", field=field) from None
        if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] < 3:
            raise InputError("must be a list of at least 3 [x, y] vertices", field=field)
        if not np.all(np.isfinite(pts)):
            raise InputError("has a non-finite coordinate", field=field)
        poly = Polygon(pts)
        if np.linalg.matrix_rank(pts - pts[0], tol=1e-9) < 2:
            raise InputError("is not a polygon: its vertices enclose no area", field=field)
        if not poly.is_valid:
            raise InputError(f"is not a simple polygon ({shapely.is_valid_reason(poly)})", field=field)
        return poly

    def inverted_hint(self, *, collides: bool = False) -> str:
        """A hint for an error on a raster map whose image may be inverted ("" when none applies).

        Given when most of the raster is obstacle, or (``collides``) when a pose
        collides on a raster map.
        """
        if not self.raster or not (collides or self.raster_occupied > 0.5):
            return ""
        fix = {"map.ros_map": "negate in the ROS map YAML", "occupancy": "which value the array gives free cells"}.get(
            self.raster, "map.image.negate or map.image.threshold")
        return (f" (is the image inverted? {100 * self.raster_occupied:.0f} % of {self.raster}'s pixels are obstacles: "
                f"see {fix})")

    @property
    def bounds(self) -> Polygon:
        return box(0.0, 0.0, self.width, self.height)

    @property
    def tree(self) -> shapely.STRtree:
        """Spatial index over the raw obstacles."""
        return self._tree

    def inflated_obstacles(self, quad_segs: int = 8) -> shapely.Geometry:
        """The obstacles grown by ``inflation`` (for drawing; collision uses exact distances)."""
        if not self.obstacles:
            return shapely.GeometryCollection()
        return shapely.union_all([o.buffer(self.inflation, quad_segs=quad_segs) for o in self.obstacles])

    def grid_shape(self) -> tuple[int, int]:
        """Number of grid cells along x and y."""
        return int(np.floor(self.width / self.resolution + 1e-9)) + 1, int(
            np.floor(self.height / self.resolution + 1e-9)
        ) + 1

    def point_clearance(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """Distance of each point to the nearest raw obstacle or wall, minus the inflation."""
        pts = np.asarray(points, dtype=float)
        flat = pts.reshape(-1, 2)
        wall = np.minimum.reduce([flat[:, 0], self.width - flat[:, 0], flat[:, 1], self.height - flat[:, 1]])
        d = wall
        if self.obstacles:
            geoms = shapely.points(flat)
            idx = self._tree.nearest(geoms)
            od = shapely.distance(geoms, np.asarray(self.obstacles, dtype=object)[idx])
            d = np.minimum(d, od)
        return (d - self.inflation).reshape(pts.shape[:-1])
