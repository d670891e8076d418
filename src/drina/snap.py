"""Snapping a start or goal to the nearest valid lattice state (``planner.snap: true``).

A goal must lie on the lattice the start spans (the start's position plus
whole grid cells, its angles plus whole angle steps) and be collision-free;
so must the start itself.  With ``planner.snap: true`` a pose that is not is
moved to the nearest one that is: its angles rounded to the lattice (hinges
kept within their ranges), then the collision-free lattice position nearest
to the given one, within :data:`SNAP_RADIUS` module sides.  Without it, the
error names that nearest valid state (:func:`nearest_note`).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from drina.problem import Pose, Problem
from drina.robot import wrap180
from drina.search.lattice import Lattice
from drina.world.collision import CollisionChecker

#: How far (in module sides) a pose may be moved to a collision-free position.
SNAP_RADIUS = 2.0
#: The most candidate positions tried for one pose.
MAX_CANDIDATES = 40_000


def lattice_pose(lattice: Lattice, pose: Pose) -> Pose:
    """The lattice state nearest to ``pose``: position rounded to the grid, angles to the angle steps."""
    res, step = lattice.resolution, lattice.angle_step
    x = lattice.origin.x + round((pose.x - lattice.origin.x) / res) * res
    y = lattice.origin.y + round((pose.y - lattice.origin.y) / res) * res
    q = []
    for i, (v, v0) in enumerate(zip(pose.q, lattice.q0, strict=True)):
        k = round((wrap180(v - v0) if i == 0 else v - v0) / step)
        if i > 0:
            k = min(max(k, int(lattice.k_min[i - 1])), int(lattice.k_max[i - 1]))
        q.append(float(wrap180(v0 + k * step)) if i == 0 else float(v0 + k * step))
    return Pose(float(x), float(y), tuple(q))


def nearest_valid(checker: CollisionChecker, lattice: Lattice, pose: Pose) -> Pose | None:
    """The collision-free lattice state nearest to ``pose`` (angles rounded first), or None within the radius."""
    base = lattice_pose(lattice, pose)
    res = lattice.resolution
    reach = max(1, min(int(math.ceil(SNAP_RADIUS * checker.robot.side / res)), int(math.sqrt(MAX_CANDIDATES) / 2)))
    d = np.arange(-reach, reach + 1)
    dx, dy = (a.ravel() for a in np.meshgrid(d, d, indexing="ij"))
    xs, ys = base.x + dx * res, base.y + dy * res
    dist = np.hypot(xs - pose.x, ys - pose.y)
    keep = dist <= reach * res + 1e-9
    order = np.argsort(dist[keep], kind="stable")
    xs, ys = xs[keep][order], ys[keep][order]
    inside = (xs >= 0) & (xs <= checker.map.width) & (ys >= 0) & (ys <= checker.map.height)
    xs, ys = xs[inside], ys[inside]
    if len(xs) == 0:
        return None
    q = np.repeat(np.asarray(base.q, dtype=float)[None, :], len(xs), axis=0)
    ok = np.flatnonzero(checker.states_valid(xs, ys, q))
    if len(ok) == 0:
        return None
    return Pose(float(xs[ok[0]]), float(ys[ok[0]]), base.q)


def describe(pose: Pose) -> str:
    """A pose as a scenario would write it."""
    return f"x: {pose.x:g}, y: {pose.y:g}, q: [{', '.join(f'{a:g}' for a in pose.q)}]"


def nearest_note(checker: CollisionChecker, lattice: Lattice, pose: Pose) -> str:
    """The part of an error that names the nearest valid state (and the option that takes it)."""
    near = nearest_valid(checker, lattice, pose)
    if near is None:
        return f"; no valid lattice state lies within {SNAP_RADIUS:g} module sides"
    return f"; the nearest valid lattice state is {{{describe(near)}}} (planner.snap: true moves it there)"


def snapped(problem: Problem) -> tuple[Problem, list[str]]:
    """The problem with its start and goals snapped, and a note for each pose moved.

    Poses that are already valid lattice states are kept as given.  A pose
    with no valid state within reach is kept too: the planner's checks then
    refuse it, naming why.
    """
    checker = CollisionChecker(problem.robot, problem.world)
    notes: list[str] = []
    start = _snap_one(checker, Lattice(problem.robot, problem.world, problem.start, problem.angle_step),
                      problem.start, "start", notes)
    lattice = Lattice(problem.robot, problem.world, start, problem.angle_step)
    goals = tuple(_snap_one(checker, lattice, g, f"goals[{i}]", notes) for i, g in enumerate(problem.goals))
    return replace(problem, start=start, goals=goals), notes


def _snap_one(checker: CollisionChecker, lattice: Lattice, pose: Pose, field: str, notes: list[str]) -> Pose:
    base = lattice_pose(lattice, pose)
    on = _same(base, pose) and bool(checker.states_valid(np.array([pose.x]), np.array([pose.y]),
                                                          np.asarray([pose.q], dtype=float))[0])
    if on:
        return pose
    near = nearest_valid(checker, lattice, pose)
    if near is None:
        return pose
    notes.append(f"{field} snapped to {{{describe(near)}}}")
    return near


def _same(a: Pose, b: Pose) -> bool:
    return (abs(a.x - b.x) < 1e-6 and abs(a.y - b.y) < 1e-6
            and all(abs(wrap180(u - v)) < 1e-6 for u, v in zip(a.q, b.q, strict=True)))
