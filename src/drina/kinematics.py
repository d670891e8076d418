"""Forward kinematics of the chain of squares (the paper's equations (1)-(4)).

Everything is vectorised over any number of leading state dimensions: pass
``x``, ``y`` of shape ``S`` and ``q`` of shape ``S + (n,)`` (degrees) and get
corners of shape ``S + (n, 4, 2)``.

The state's ``(x, y)`` is the centre of module 1; a change of ``q1`` turns the
whole robot about that centre, a change of ``q_i`` (i >= 2) turns modules
``i..n`` about hinge ``P_i``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from drina.robot import DIAGONAL, Robot

_SQRT2 = np.sqrt(2.0)


def _u(a: NDArray) -> NDArray:
    return np.stack((np.cos(a), np.sin(a)), axis=-1)


def hinge_points(robot: Robot, x: ArrayLike, y: ArrayLike, q: ArrayLike) -> NDArray[np.float64]:
    """The hinge chain ``P_1 .. P_n`` (P_1 is module 1's reference corner): shape ``S + (n, 2)``."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    q = np.asarray(q, dtype=float)
    theta = np.radians(np.cumsum(q, axis=-1))
    centre = np.stack((x, y), axis=-1)
    if robot.module_kinds()[0] == DIAGONAL:  # module 1's centre is the middle of its diagonal link
        p1 = centre - (robot.side / _SQRT2) * _u(theta[..., 0])
    else:
        p1 = centre - (robot.side / 2.0) * (_u(theta[..., 0]) + _u(theta[..., 0] + np.pi / 2))
    pts = [p1]
    for i, length in enumerate(robot.link_lengths()):
        pts.append(pts[-1] + length * _u(theta[..., i]))
    return np.stack(pts, axis=-2)


def module_corners(robot: Robot, x: ArrayLike, y: ArrayLike, q: ArrayLike) -> NDArray[np.float64]:
    """Each module's square as four counter-clockwise corners: shape ``S + (n, 4, 2)``."""
    q = np.asarray(q, dtype=float)
    theta = np.radians(np.cumsum(q, axis=-1))
    p = hinge_points(robot, x, y, q)
    side = robot.side
    quarter = np.pi / 4
    squares = []
    for i, kind in enumerate(robot.module_kinds()):
        pi = p[..., i, :]
        t = theta[..., i]
        if kind == DIAGONAL:
            c1 = pi + side * _u(t - quarter)
            c2 = pi + side * _SQRT2 * _u(t)
            c3 = pi + side * _u(t + quarter)
        else:
            c1 = pi + side * _u(t)
            c3 = pi + side * _u(t + np.pi / 2)
            c2 = c1 + c3 - pi
        squares.append(np.stack((pi, c1, c2, c3), axis=-2))
    return np.stack(squares, axis=-3)


def module_centres(robot: Robot, x: ArrayLike, y: ArrayLike, q: ArrayLike) -> NDArray[np.float64]:
    """Each module's centre: shape ``S + (n, 2)``."""
    return module_corners(robot, x, y, q).mean(axis=-2)


def occupied_cells(robot: Robot, q: ArrayLike) -> set[tuple[int, int]] | None:
    """The unit cells a grid-aligned shape covers (module 1's cell at the origin).

    Returns ``None`` when some module is not axis-aligned on the unit grid.
    Useful to recognise polyominoes: an 'O' covers a 2x2 block.
    """
    c = module_centres(robot, 0.0, 0.0, q) / robot.side
    cells = set()
    for cx, cy in c:
        ix, iy = round(cx), round(cy)
        if abs(cx - ix) > 1e-6 or abs(cy - iy) > 1e-6:
            return None
        cells.add((ix, iy))
    return cells
