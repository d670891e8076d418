"""A planar map: a walled rectangle with polygon obstacles, grown by an inflation.

The raw obstacles are kept as given; the planner keeps ``inflation`` of
clearance from them and from the outer wall, which is the same as staying out
of the obstacles grown by a disc of that radius (the exact Minkowski sum, not
a polygonal approximation of it).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import shapely
from numpy.typing import NDArray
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
        obs = tuple(o for o in self.obstacles if not o.is_empty)
        object.__setattr__(self, "obstacles", obs)
        object.__setattr__(self, "_tree", shapely.STRtree(list(obs)))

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
        fix = "negate in the ROS map YAML" if self.raster == "map.ros_map" else "map.image.negate or map.image.threshold"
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
