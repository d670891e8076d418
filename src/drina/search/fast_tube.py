"""Tubes about a lattice path (for the anytime mode's refinement) and grid cells of points."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from drina.search.lattice import Lattice


def path_tube(lattice: Lattice, keys: NDArray[np.int64], radius: int, halfwidth: int
              ) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """A tube about a lattice path (rows ``ix, iy, k1..kn``) for :func:`drina.search.fast_kernels.in_tube`.

    Its cells are those within ``radius`` cells (along each axis) of a path
    state's; in each, every angle may lie between the smallest and the
    largest value of the path states that cover the cell, widened by
    ``halfwidth`` steps (k1, the heading, unwrapped along the path).
    """
    nx, ny = lattice.grid_shape
    d = keys.shape[1] - 2
    T = lattice.heading_steps
    ang = keys[:, 2:].astype(np.int64).copy()
    steps = np.diff(ang[:, 0])
    ang[1:, 0] = ang[0, 0] + np.cumsum((steps + T // 2) % T - T // 2)  # the heading, unwrapped
    big = np.iinfo(np.int64).max // 4
    lo = np.full((nx, ny, d), big, dtype=np.int64)
    hi = np.full((nx, ny, d), -big, dtype=np.int64)
    for row, a in zip(keys, ang, strict=True):
        i, j = int(row[0]) - lattice.ix_min, int(row[1]) - lattice.iy_min
        win = (slice(max(i - radius, 0), min(i + radius + 1, nx)), slice(max(j - radius, 0), min(j + radius + 1, ny)))
        lo[win] = np.minimum(lo[win], a)
        hi[win] = np.maximum(hi[win], a)
    inside = hi[:, :, 0] >= lo[:, :, 0]
    centre = np.where(inside[:, :, None], (lo + hi) // 2, 0)
    half = np.where(inside[:, :, None], (hi - lo + 1) // 2 + halfwidth, -1)
    centre[:, :, 0] %= T
    return np.ascontiguousarray(centre), np.ascontiguousarray(half)


def _grid_position(lattice: Lattice, point: NDArray[np.float64]) -> tuple[float, float]:
    """A point's fractional position in the grid's array indices."""
    res = lattice.resolution
    return (point[0] - lattice.origin.x) / res - lattice.ix_min, (point[1] - lattice.origin.y) / res - lattice.iy_min


def lattice_cell(lattice: Lattice, point: NDArray[np.float64]) -> tuple[int, int]:
    """The grid cell (array indices) nearest to a point, clamped to the grid."""
    nx, ny = lattice.grid_shape
    fi, fj = _grid_position(lattice, point)
    return min(max(int(round(fi)), 0), nx - 1), min(max(int(round(fj)), 0), ny - 1)


def _goal_labels(lattice: Lattice, labels: NDArray[np.int32], point: NDArray[np.float64]) -> set[int]:
    """The components of the seed cells of a goal centre's field (the 4 x 4 cells about it)."""
    nx, ny = lattice.grid_shape
    fi, fj = _grid_position(lattice, point)
    out = set()
    for a in range(int(math.floor(fi)) - 1, int(math.floor(fi)) + 3):
        for b in range(int(math.floor(fj)) - 1, int(math.floor(fj)) + 3):
            if 0 <= a < nx and 0 <= b < ny and labels[a, b] > 0:
                out.add(int(labels[a, b]))
    return out
