"""A short replanning in a window of the known map: the way from the robot's state back onto its plan.

A replanning that only has to get round what it has just learnt (a sensed
box, a moving obstacle's predicted sweep) and back onto its plan a little
further on is planned on the rectangle about the two robots (the robot's
state and the state to rejoin), grown by a margin, as a map of its own
(:func:`drina.search.window.window_world`: the known obstacles near it,
clipped, its edge a wall).  Its preparation (collision tables, clearance
grid, the heuristic's distance fields) and its search are in proportion to
that window, not to the map: on the generated 2-4 m rooms worlds, a window
is a tenth of the map or less.  A state valid in the window keeps the
inflation from its edge, so every obstacle it could touch is in the window's
map: a way found there is a way of the whole map.  A window that holds no
way proves nothing (the way round may lie outside it): the caller then plans
the leg on the whole map.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from drina.kinematics import module_corners
from drina.plan import Plan
from drina.problem import Pose, Problem
from drina.search.window import window_world
from drina.world.map import Map

#: A window's margin about the two robots (cm) is this many robot lengths (modules x side) ...
MARGIN_ROBOTS = 0.5


def window_rect(problem: Problem, world: Map, poses: list[Pose], margin: float) -> tuple[float, float, float, float]:
    """The rectangle about ``poses``' robots (their module squares) grown by ``margin``, inside the map."""
    pts = np.concatenate([module_corners(problem.robot, p.x, p.y, np.asarray(p.q, dtype=float)).reshape(-1, 2)
                          for p in poses])
    lo, hi = pts.min(axis=0) - margin, pts.max(axis=0) + margin
    return max(0.0, float(lo[0])), max(0.0, float(lo[1])), min(world.width, float(hi[0])), min(world.height, float(hi[1]))


def window_margin(problem: Problem) -> float:
    """A window's margin about its robots (cm)."""
    return MARGIN_ROBOTS * problem.robot.modules * problem.robot.side


def in_window(world: Map, rect: tuple[float, float, float, float]) -> tuple[Map, tuple[float, float]]:
    """The window ``rect`` of ``world`` as a map of its own, and its corner (what a window's plan is shifted by)."""
    return window_world(world, rect), (rect[0], rect[1])


def shifted(pose: Pose, corner: tuple[float, float], sign: float = -1.0) -> Pose:
    """``pose`` in the window's coordinates (``sign`` -1) or back in the map's (+1)."""
    return Pose(pose.x + sign * corner[0], pose.y + sign * corner[1], pose.q)


def back_in_map(plan: Plan, corner: tuple[float, float]) -> Plan:
    """A plan made in a window, its states in the map's coordinates."""
    return replace(plan, xs=np.asarray(plan.xs, dtype=float) + corner[0], ys=np.asarray(plan.ys, dtype=float) + corner[1])
