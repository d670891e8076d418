"""What a simulated run hides from the planner: unknown obstacles, moving obstacles and the sensor that finds them.

A scenario's ``map.unknown_obstacles`` are polygons that exist but that the
planner does not know until the robot senses them; ``map.moving_obstacles``
are polygons that move, each with a constant ``velocity`` or a ``path`` of
``[x, y, t]`` points; ``sensor.range`` is how far the robot sees (see
docs/simulate.md).  This module holds the geometry of their motion; the
scenario reader checks the fields (:mod:`drina.simulate.fields`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray
from shapely import affinity
from shapely.geometry import Polygon

#: The sensor's range when a scenario gives none (cm).
DEFAULT_RANGE = 50.0
#: How far ahead (s) the motion of a known moving obstacle is predicted when a scenario gives no horizon.
DEFAULT_HORIZON = 10.0


@dataclass(frozen=True)
class MovingObstacle:
    """A polygon that moves: by ``velocity`` (map units per second, from its place as written at ``t = 0``),
    or with its centroid along ``path`` (rows ``[x, y, t]``, ``t`` increasing; it waits at the first point
    before the first time and at the last point after the last time)."""

    shape: Polygon
    velocity: tuple[float, float] | None = None
    path: tuple[tuple[float, float, float], ...] = ()
    _centroid: tuple[float, float] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        c = self.shape.centroid
        object.__setattr__(self, "_centroid", (float(c.x), float(c.y)))

    def offsets(self, t: ArrayLike) -> NDArray[np.float64]:
        """How far the polygon as written is moved at the times ``t`` (s): shape ``t.shape + (2,)``."""
        t = np.asarray(t, dtype=float)
        if self.velocity is not None:
            return t[..., None] * np.asarray(self.velocity, dtype=float)
        p = np.asarray(self.path, dtype=float)
        return np.stack((np.interp(t, p[:, 2], p[:, 0]) - self._centroid[0],
                         np.interp(t, p[:, 2], p[:, 1]) - self._centroid[1]), axis=-1)

    def moves_after(self, t: float) -> bool:
        """Whether the obstacle still moves after time ``t``."""
        if self.velocity is not None:
            return self.velocity != (0.0, 0.0)
        return len(self.path) > 1 and self.path[-1][2] > t

    def at(self, t: float) -> Polygon:
        """The polygon at time ``t``."""
        dx, dy = self.offsets(t)
        return affinity.translate(self.shape, float(dx), float(dy))

    def places(self, t: ArrayLike) -> NDArray:
        """The polygon at each of the times ``t`` (an array of polygons)."""
        ring = np.asarray(self.shape.exterior.coords, dtype=float)
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return shapely.polygons(ring[None] + self.offsets(t)[:, None, :])

    def sweeps(self, t0: ArrayLike, t1: ArrayLike) -> NDArray:
        """For each interval ``[t0[i], t1[i]]`` a polygon holding every place the obstacle takes in it.

        Between two times at which its motion changes direction (a path's
        points) the obstacle translates along a line, so the convex hull of
        its polygon at both ends holds what it sweeps; the convex hull of its
        places at the interval's ends and at those times holds them all
        (conservative for a non-convex polygon or a bent path).
        """
        t0 = np.atleast_1d(np.asarray(t0, dtype=float))
        t1 = np.maximum(np.atleast_1d(np.asarray(t1, dtype=float)), t0)
        ring = np.asarray(self.shape.exterior.coords, dtype=float)
        pts = [ring[None] + self.offsets(t0)[:, None, :], ring[None] + self.offsets(t1)[:, None, :]]
        if self.velocity is None:
            # every path time inside an interval; an interval without one repeats its start (no new point)
            lo, hi = float(t0.min()), float(t1.max())
            for tb in (p[2] for p in self.path if lo < p[2] < hi):
                inner = np.where((t0 < tb) & (tb < t1), tb, t0)
                if np.any(inner != t0):
                    pts.append(ring[None] + self.offsets(inner)[:, None, :])
        return shapely.convex_hull(shapely.multipoints(np.concatenate(pts, axis=1)))

    def sweep(self, t0: float, t1: float) -> Polygon:
        """A polygon holding every place the obstacle takes in ``[t0, t1]`` (see :meth:`sweeps`)."""
        return self.sweeps(t0, t1)[0]


@dataclass(frozen=True)
class Sensor:
    """An obstacle becomes known once any part of it is within ``range`` of any module centre.

    ``horizon`` (s) is how far ahead the motion of a known moving obstacle is predicted.
    """

    range: float = DEFAULT_RANGE
    horizon: float = DEFAULT_HORIZON


@dataclass(frozen=True)
class Surroundings:
    """A scenario's hidden parts: ``unknown`` polygons, ``moving`` obstacles, and the ``sensor``."""

    unknown: tuple[Polygon, ...] = ()
    moving: tuple[MovingObstacle, ...] = ()
    sensor: Sensor = field(default_factory=Sensor)

    def moving_at(self, t: float) -> list[Polygon]:
        """Every moving obstacle's polygon at time ``t``."""
        return [m.at(t) for m in self.moving]
