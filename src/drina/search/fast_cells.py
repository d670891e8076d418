"""Grid cells of points, and the components about a goal centre (the single-module reachability test)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from drina.search.lattice import Lattice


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
