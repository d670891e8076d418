"""Exact collision checking of the robot against the map and against itself.

A module collides with the world when its square comes closer than the
inflation to a raw obstacle or to the outer wall (touching, at exactly the
inflation, is allowed).  Two modules collide when their squares' interiors
overlap: sharing an edge or a corner is allowed.  Both tests are exact up to a
floating-point tolerance of :data:`EPS` (shapely distances for obstacles, the
separating-axis theorem for module pairs).

Motions are checked too, under a documented execution model of a step: the
robot first makes the step's linear move (a pure translation), then turns the
hinges whose angles change, one after another in chain order (q1, q2, .., qn),
each a pure rotation of the modules it carries.  The region a module sweeps
during a translation is exactly the convex hull of its square at both ends.
During a rotation by ``a`` about a point ``c`` each corner runs along an arc,
which lies in the triangle of the arc's ends and the meeting point of their
tangents; so the swept square lies in the convex hull of its corners at both
ends and those meeting points.  That hull is tested against the obstacles
(the same exact distance test as for states) and, for modules that move
relative to each other, against the other modules (no interior overlap).  The
test is sound and conservative by at most ``r a^2 / 8`` for a corner at radius
``r`` (about 0.3 mm for a 28 cm arm and 5 degrees).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray

from drina.kinematics import hinge_points, module_corners
from drina.robot import JOINT_SLACK, Robot
from drina.world.map import Map

#: Geometric tolerance (map units): touching within EPS is not a collision.
EPS = 1e-7


class CollisionChecker:
    """State and motion validity for one robot in one map."""

    def __init__(self, robot: Robot, world: Map) -> None:
        self.robot = robot
        self.map = world
        n = robot.modules
        self.pairs = np.array([(i, k) for i in range(n) for k in range(i + 2, n)], dtype=np.intp).reshape(-1, 2)
        self._obstacles = np.asarray(world.obstacles, dtype=object)
        lo = np.array([lim[0] for lim in robot.joint_limits])
        hi = np.array([lim[1] for lim in robot.joint_limits])
        self._joint_lo, self._joint_hi = lo, hi

    # -- single states -------------------------------------------------------
    def wall_clearance(self, corners: NDArray[np.float64]) -> NDArray[np.float64]:
        """Per module: distance to the outer wall minus the inflation, shape ``S + (n,)``."""
        x = corners[..., 0]
        y = corners[..., 1]
        m = self.map
        d = np.minimum(np.minimum(x, m.width - x), np.minimum(y, m.height - y))
        return d.min(axis=-1) - m.inflation

    def module_clearance(self, corners: NDArray[np.float64], horizon: float = 0.0) -> NDArray[np.float64]:
        """Per module: clearance to walls and obstacles beyond the inflation, capped at ``horizon``.

        Negative values are collisions.  Values at or above ``horizon`` mean
        "at least ``horizon``" (distances farther than that are not computed).
        """
        shape = corners.shape[:-2]
        clear = np.minimum(self.wall_clearance(corners), horizon).reshape(-1)
        if len(self._obstacles):
            polys = shapely.polygons(corners.reshape(-1, 4, 2))
            hit_poly, hit_obs = self.map.tree.query(
                polys, predicate="dwithin", distance=self.map.inflation + max(horizon, 0.0) + EPS
            )
            if hit_poly.size:
                d = self._obstacle_distance(polys[hit_poly], hit_obs) - self.map.inflation
                np.minimum.at(clear, hit_poly, d)
        return clear.reshape(shape)

    def _obstacle_distance(self, geoms: NDArray, obstacle_index: NDArray[np.intp]) -> NDArray[np.float64]:
        """Distance of each geometry to its paired raw obstacle; negative when their interiors overlap.

        (A plain distance is 0 both for touching and for overlapping, which
        matters when the inflation is 0.)
        """
        obs = self._obstacles[obstacle_index]
        d = shapely.distance(geoms, obs)
        zero = np.flatnonzero(d <= EPS)
        if zero.size:
            d[zero[_overlap(geoms[zero], obs[zero])]] = -1.0
        return d

    def self_separation(self, corners: NDArray[np.float64]) -> NDArray[np.float64]:
        """For each non-adjacent module pair: their distance, or minus their overlap depth.

        Shape ``S + (P,)`` with the pairs of :attr:`pairs`.
        """
        if not len(self.pairs):
            return np.zeros(corners.shape[:-3] + (0,))
        a = corners[..., self.pairs[:, 0], :, :]
        b = corners[..., self.pairs[:, 1], :, :]
        return convex_quad_separation(a, b)

    def joints_in_range(self, q: ArrayLike) -> NDArray[np.bool_]:
        """Whether every hinge angle lies in its joint range (q of shape ``S + (n,)``, canonical)."""
        q = np.asarray(q, dtype=float)
        inner = q[..., 1:]
        return np.all((inner >= self._joint_lo - JOINT_SLACK) & (inner <= self._joint_hi + JOINT_SLACK), axis=-1)

    def states_valid(self, x: ArrayLike, y: ArrayLike, q: ArrayLike) -> NDArray[np.bool_]:
        """Whether each state is in its joint ranges, inside the map and free of all collisions."""
        q = np.asarray(q, dtype=float)
        corners = module_corners(self.robot, x, y, q)
        ok = self.joints_in_range(q)
        ok &= np.all(self.module_clearance(corners) >= -EPS, axis=-1)
        ok &= np.all(self.self_separation(corners) >= -EPS, axis=-1)
        return ok

    # -- motions -------------------------------------------------------------
    def steps_valid(
        self,
        xa: ArrayLike, ya: ArrayLike, qa: ArrayLike,
        xb: ArrayLike, yb: ArrayLike, qb: ArrayLike,
    ) -> NDArray[np.bool_]:
        """Whether each step from state a to state b is collision-free along its motion.

        Both end states must already be valid.  q1 turns the short way round;
        the other angles turn inside their joint ranges.
        """
        ok = self.joints_in_range(np.atleast_2d(np.asarray(qa, dtype=float))) & \
            self.joints_in_range(np.atleast_2d(np.asarray(qb, dtype=float)))
        # each phase only for the steps that passed the phases before it
        for piece in motion_pieces(self.robot, xa, ya, qa, xb, yb, qb):
            keep = ok[piece.index]
            if not keep.any():
                continue
            pts = piece.points[keep]
            clear = self._hulls_clear(pts, piece.moving)
            if piece.joint > 0:  # modules turning about a hinge against those before it
                clear &= self._moving_clear_of_fixed(pts, piece.start[keep], piece.moving, clear)
            ok[piece.index[keep]] &= clear
        return ok

    def _moving_clear_of_fixed(self, pts: NDArray[np.float64], c0: NDArray[np.float64], mov: NDArray[np.bool_],
                               clear: NDArray[np.bool_]) -> NDArray[np.bool_]:
        """Whether the swept hulls of the turning modules keep out of the modules that stay put (not neighbours)."""
        n = self.robot.modules
        out = np.ones(len(pts), dtype=bool)
        fixed_mods = [a for a in range(n) if not mov[a]]
        cross = [(a, b) for a in fixed_mods for b in range(n) if mov[b] and b > a + 1]
        if cross and clear.any():
            sub = np.flatnonzero(clear)
            ca = np.array([a for a, _ in cross])
            cb = np.array([b for _, b in cross])
            sq = c0[sub][:, ca]  # (s, pairs, 4, 2): the modules that stay put
            hp = pts[sub][:, cb]  # (s, pairs, 12, 2): the swept hull points of the others
            # Only pairs whose bounding boxes overlap can overlap.
            close = np.all((sq.min(axis=2) < hp.max(axis=2) - EPS) & (hp.min(axis=2) < sq.max(axis=2) - EPS), axis=-1)
            if close.any():
                si, pi = np.nonzero(close)
                squares = shapely.polygons(sq[si, pi])
                hulls = shapely.convex_hull(shapely.multipoints(hp[si, pi]))
                overlapping = np.unique(si[_overlap(squares, hulls)])
                out[sub[overlapping]] = False
        return out

    def _hulls_clear(self, pts: NDArray[np.float64], moving: NDArray[np.bool_]) -> NDArray[np.bool_]:
        """Whether the convex hulls of ``pts[:, i]`` keep the inflation clearance, for moving modules i."""
        p = pts[:, moving]
        m = self.map
        x, y = p[..., 0], p[..., 1]
        wall = np.minimum(np.minimum(x, m.width - x), np.minimum(y, m.height - y)).min(axis=(1, 2))
        ok = wall >= m.inflation - EPS
        if len(self._obstacles) and ok.any():
            flat = p.reshape(-1, p.shape[-2], 2)
            lo, hi = flat.min(axis=1), flat.max(axis=1)
            # Bounding boxes first: only hulls whose box comes near an obstacle are built.
            hit, obs = self.map.tree.query(shapely.box(lo[:, 0], lo[:, 1], hi[:, 0], hi[:, 1]),
                                           predicate="dwithin", distance=m.inflation)
            if hit.size:
                near, inverse = np.unique(hit, return_inverse=True)
                hulls = shapely.convex_hull(shapely.multipoints(flat[near]))
                d = self._obstacle_distance(hulls[inverse], obs)
                bad = np.unique(hit[d < m.inflation - EPS]) // p.shape[1]
                ok[bad] = False
        return ok


@dataclass(frozen=True)
class MotionPiece:
    """One phase of a batch of steps: the steps it moves, and the points whose hull holds each module's sweep.

    ``joint`` is -1 for the linear move, else the hinge (0 for q1) that
    turns; ``points`` has shape ``(m, n, K, 2)`` (K = 8 for a translation,
    12 for a rotation), ``start`` the modules' corners before the phase, and
    ``moving`` marks the modules that move in it.
    """

    joint: int
    index: NDArray[np.intp]
    points: NDArray[np.float64]
    start: NDArray[np.float64]
    moving: NDArray[np.bool_]


def motion_pieces(robot: Robot, xa: ArrayLike, ya: ArrayLike, qa: ArrayLike,
                  xb: ArrayLike, yb: ArrayLike, qb: ArrayLike) -> list[MotionPiece]:
    """The phases of steps a -> b under the execution model (the linear move, then each hinge from q1 to qn).

    Each module's swept area in a phase lies in the convex hull of its
    piece's points (see the module doc); q1 turns the short way round.
    """
    xa, ya, xb, yb = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (xa, ya, xb, yb))
    qa = np.atleast_2d(np.asarray(qa, dtype=float))
    qb = np.atleast_2d(np.asarray(qb, dtype=float))
    dq = qb - qa
    dq[:, 0] = (dq[:, 0] + 180.0) % 360.0 - 180.0
    n = robot.modules
    pieces = []
    i = np.flatnonzero((xa != xb) | (ya != yb))
    if len(i):
        c0 = module_corners(robot, xa[i], ya[i], qa[i])
        c1 = module_corners(robot, xb[i], yb[i], qa[i])
        pieces.append(MotionPiece(-1, i, np.concatenate((c0, c1), axis=-2), c0, np.ones(n, dtype=bool)))
    for j in range(n):
        i = np.flatnonzero(dq[:, j] != 0.0)
        if not len(i):
            continue
        q0 = np.concatenate((qa[i, :j] + dq[i, :j], qa[i, j:]), axis=1)
        q1 = q0.copy()
        q1[:, j] += dq[i, j]
        c0 = module_corners(robot, xb[i], yb[i], q0)
        c1 = module_corners(robot, xb[i], yb[i], q1)
        if j == 0:
            centre = np.stack((xb[i], yb[i]), axis=-1)
        else:
            centre = hinge_points(robot, xb[i], yb[i], q0)[:, j, :]
        half = np.radians(np.abs(dq[i, j])) / 2.0
        scale = 1.0 / np.cos(half) ** 2
        cc = centre[:, None, None, :]
        apex = cc + ((c0 + c1) / 2.0 - cc) * scale[:, None, None, None]
        pieces.append(MotionPiece(j, i, np.concatenate((c0, c1, apex), axis=-2), c0, np.arange(n) >= j))
    return pieces


def _overlap(a: NDArray, b: NDArray) -> NDArray[np.bool_]:
    """Whether the interiors of geometries ``a`` and ``b`` overlap by more than EPS.

    ``a`` is shrunk by EPS and tested with GEOS's robust ``intersects``
    predicate: overlay operations (``intersection().area``) are not robust for
    polygons that share an edge up to rounding and can return a whole square.
    """
    return shapely.intersects(shapely.buffer(a, -EPS, join_style="mitre"), b)


def convex_quad_separation(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """Signed separation of convex quadrilaterals ``a`` and ``b`` (shape ``S + (4, 2)`` each).

    The distance between them when their interiors are disjoint (0 when they
    touch), otherwise minus the smallest overlap of their projections on the
    separating-axis candidates (the penetration depth).
    """
    ea = np.roll(a, -1, axis=-2) - a
    eb = np.roll(b, -1, axis=-2) - b
    axes = np.concatenate((ea, eb), axis=-2)
    axes = np.stack((-axes[..., 1], axes[..., 0]), axis=-1)
    axes /= np.linalg.norm(axes, axis=-1, keepdims=True)
    pa = np.einsum("...kd,...vd->...kv", axes, a)
    pb = np.einsum("...kd,...vd->...kv", axes, b)
    overlap = np.minimum(pa.max(-1), pb.max(-1)) - np.maximum(pa.min(-1), pb.min(-1))
    pen = overlap.min(axis=-1)
    dist = np.minimum(_vertex_edge_distance(a, b), _vertex_edge_distance(b, a))
    return np.where(pen > EPS, -pen, dist)


def _vertex_edge_distance(p: NDArray[np.float64], poly: NDArray[np.float64]) -> NDArray[np.float64]:
    """Smallest distance from any vertex of ``p`` to any edge of ``poly``."""
    s = poly[..., None, :, :]  # edge starts, broadcast over p's vertices
    e = np.roll(poly, -1, axis=-2)[..., None, :, :] - s
    v = p[..., :, None, :] - s
    t = np.clip(np.einsum("...d,...d->...", v, e) / np.einsum("...d,...d->...", e, e), 0.0, 1.0)
    d = v - t[..., None] * e
    return np.sqrt(np.einsum("...d,...d->...", d, d)).min(axis=(-1, -2))


def explain_state(checker: CollisionChecker, x: float, y: float, q: ArrayLike) -> str | None:
    """Why a single state is invalid (one short phrase), or None when it is valid."""
    q = np.asarray(q, dtype=float)
    corners = module_corners(checker.robot, x, y, q)
    m = checker.map
    if not (0.0 <= x <= m.width and 0.0 <= y <= m.height):
        return f"is outside the map (0..{m.width:g} x 0..{m.height:g})"
    if not bool(checker.joints_in_range(q)):
        return "has a hinge angle outside its joint range"
    wall = checker.wall_clearance(corners)
    for i, c in enumerate(checker.module_clearance(corners)):
        if c < -EPS:
            where = "the map boundary (with its inflation)" if wall[i] < -EPS else "an obstacle (with its inflation)"
            return f"collides: module {i + 1} hits {where}"
    for (i, k), s in zip(checker.pairs, checker.self_separation(corners), strict=True):
        if s < -EPS:
            return f"self-collides: modules {i + 1} and {k + 1} overlap"
    return None
