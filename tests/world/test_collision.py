"""Exact collision checks against shapely, on random poses."""

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon, box

from drina.kinematics import module_corners
from drina.robot import Robot
from drina.world.collision import CollisionChecker, convex_quad_separation, explain_state
from drina.world.map import Map

from ..strategies import angles, robots

WORLD = Map(
    120.0,
    80.0,
    (
        Polygon([(40, 0), (55, 0), (55, 30), (40, 30)]),
        Polygon([(70, 50), (95, 45), (90, 80), (72, 78)]),
        box(20, 55, 30, 62),
    ),
    resolution=1.0,
    inflation=2.0,
)


def shapely_state_ok(robot, world, corners):
    polys = [Polygon(c) for c in corners]
    inner = box(world.inflation, world.inflation, world.width - world.inflation, world.height - world.inflation)
    obstacles = shapely.union_all(list(world.obstacles))
    for p in polys:
        if not inner.buffer(1e-6).contains(p):
            return False
        if p.distance(obstacles) < world.inflation - 1e-6:
            return False
    # overlap as "the squares shrunk by 1e-6 intersect", with GEOS's robust predicate: the overlay
    # (intersection().area) of two squares that share an edge up to rounding can return a whole square
    shrunk = [p.buffer(-1e-6, join_style="mitre") for p in polys]
    for i in range(len(polys)):
        for k in range(i + 1, len(polys)):
            if shrunk[i].intersects(shrunk[k]):
                return False
    return True


@given(robots(max_modules=5), st.data(), st.floats(5, 115), st.floats(5, 75))
def test_clearance_matches_shapely_distance(robot, data, x, y):
    q = data.draw(angles(robot))
    checker = CollisionChecker(robot, WORLD)
    corners = module_corners(robot, x, y, q)
    mine = checker.module_clearance(corners, horizon=1e9)
    obstacles = shapely.union_all(list(WORLD.obstacles))
    for c, m in zip(corners, mine, strict=True):
        p = Polygon(c)
        wall = min(c[:, 0].min(), WORLD.width - c[:, 0].max(), c[:, 1].min(), WORLD.height - c[:, 1].max())
        ref = min(p.distance(obstacles), wall) - WORLD.inflation
        if wall < 0 or p.intersects(obstacles):  # inside an obstacle: any negative value will do
            assert m < 1e-9
        else:
            assert abs(m - ref) < 1e-6


@given(robots(max_modules=5), st.data(), st.floats(5, 115), st.floats(5, 75))
def test_states_valid_matches_shapely(robot, data, x, y):
    q = data.draw(angles(robot))
    checker = CollisionChecker(robot, WORLD)
    corners = module_corners(robot, x, y, q)
    ref = shapely_state_ok(robot, WORLD, corners)
    mine = bool(checker.states_valid(x, y, q))
    if mine != ref:  # allow disagreement only within the tolerance band
        clear = checker.module_clearance(corners, horizon=1.0).min()
        sep = checker.self_separation(corners).min(initial=1.0)
        assert min(abs(clear), abs(sep)) < 1e-5
    assert (explain_state(checker, x, y, q) is None) == mine


@given(st.floats(-20, 20), st.floats(-20, 20), st.floats(-180, 180), st.floats(-180, 180))
def test_quad_separation_sign_matches_shapely(x, y, a, b):
    sq = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], dtype=float)

    def place(cx, cy, ang):
        t = np.radians(ang)
        r = np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])
        return (sq - 5) @ r.T + (cx, cy)

    pa, pb = place(0, 0, a), place(x, y, b)
    s = float(convex_quad_separation(pa, pb))
    A, B = Polygon(pa), Polygon(pb)
    if A.intersection(B).area > 1e-6:
        assert s < 0
    else:
        assert s >= -1e-6
        assert abs(s - A.distance(B)) < 1e-6


def test_touching_is_allowed():
    robot = Robot(4, 10.0)
    o = robot.shape("O")
    checker = CollisionChecker(robot, WORLD)
    # The O's modules 1 and 4 share an edge and 1 and 3 a corner: valid.
    assert checker.states_valid(80.0, 20.0, o)
    # Exactly at the inflation from the wall (module 1 centre 7 from the left wall).
    c = module_corners(robot, 80.0, 20.0, o)
    dx = c[..., 0].min() - 2.0
    assert checker.states_valid(80.0 - dx, 20.0, o)
    assert not checker.states_valid(80.0 - dx - 1e-3, 20.0, o)


def dense_step_ok(robot, world, a, b, samples=200):
    """An independent look at a step: sample the documented execution model densely."""
    (xa, ya, qa), (xb, yb, qb) = a, b
    qa, qb = np.asarray(qa, float), np.asarray(qb, float)
    dq = qb - qa
    dq[0] = (dq[0] + 180) % 360 - 180
    states = [(xa + (xb - xa) * t, ya + (yb - ya) * t, qa) for t in np.linspace(0, 1, samples)]
    q = qa.copy()
    for j in range(robot.modules):
        if dq[j]:
            for t in np.linspace(0, 1, samples):
                qq = q.copy()
                qq[j] += dq[j] * t
                states.append((xb, yb, qq))
            q[j] += dq[j]
    return all(shapely_state_ok(robot, world, module_corners(robot, x, y, qq)) for x, y, qq in states)


@settings(suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(st.data())
def test_accepted_steps_are_free_all_along(data):
    """Soundness: a step the checker accepts never collides when sampled densely."""
    robot = Robot(4, 10.0)
    checker = CollisionChecker(robot, WORLD)
    name = data.draw(st.sampled_from(sorted(robot.shapes)))
    q = np.array(robot.shape(name, data.draw(st.sampled_from([0, 90, 180, -90]))))
    x = data.draw(st.floats(20, 100))
    y = data.draw(st.floats(15, 65))
    assume(checker.states_valid(x, y, q))
    dpos = data.draw(st.sampled_from([(0, 0), (1, 0), (0, -1)]))
    dq = np.array([data.draw(st.sampled_from([-5, 0, 5])) for _ in range(4)], dtype=float)
    qb = q + dq
    assume(checker.states_valid(x + dpos[0], y + dpos[1], qb))
    ok = bool(checker.steps_valid(x, y, q, x + dpos[0], y + dpos[1], qb)[0])
    if ok:
        assert dense_step_ok(robot, WORLD, (x, y, q), (x + dpos[0], y + dpos[1], qb), samples=40)


def test_a_step_through_an_obstacle_is_rejected_even_if_its_ends_are_free():
    """A thin wall between two valid states: the swept test must catch it."""
    robot = Robot(2, 10.0)
    thin = Map(100.0, 60.0, (box(49.9, 0, 50.0, 60),), resolution=20.0, inflation=0.0)
    checker = CollisionChecker(robot, thin)
    q = robot.shape("I")
    # A 2-module I spans x in [c-5, c+15]; jump it over the wall in one 'step'.
    assert checker.states_valid(30.0, 30.0, q) and checker.states_valid(55.0, 30.0, q)
    assert not checker.steps_valid(30.0, 30.0, q, 55.0, 30.0, q)[0]
    # Turning through the wall: pointing up, then down; both ends are clear of it.
    assert checker.states_valid(40.0, 30.0, [90.0, 0.0]) and checker.states_valid(40.0, 30.0, [-90.0, 0.0])
    assert not checker.steps_valid(40.0, 30.0, [90.0, 0.0], 40.0, 30.0, [-90.0 + 1e-6, 0.0])[0]


@pytest.mark.parametrize("q1", [0.0, 45.0, 90.0])
def test_turning_into_a_wall_is_rejected(q1):
    """A 10 x 20 robot turning 40 degrees next to a wall: ends free, middle not."""
    robot = Robot(2, 10.0)
    checker = CollisionChecker(robot, Map(100.0, 100.0, (), resolution=1.0, inflation=0.0))
    # Module 1 centred at (50, 6.0): lying along x, module 2 reaches x up to 65.
    # Rotating by 180 about module 1's centre sweeps a disc of radius ~15.8 around it.
    a = (50.0, 6.0, [0.0, 0.0])
    assert checker.states_valid(*a)
    assert checker.states_valid(50.0, 6.0, [-180.0 + 1e-9, 0.0])
    assert not checker.steps_valid(50.0, 6.0, [0.0, 0.0], 50.0, 6.0, [-90.0, 0.0])[0]
    assert checker.steps_valid(50.0, 50.0, [q1, 0.0], 50.0, 50.0, [q1 + 5.0, 0.0])[0]
