"""The compiled checks of the fast engine against the reference CollisionChecker and shapely."""

from __future__ import annotations

import numpy as np
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon, box

from drina.kinematics import module_corners
from drina.problem import Pose
from drina.robot import ADJACENT, DIAGONAL, Robot
from drina.search.lattice import Lattice, paper_moves
from drina.world.collision import CollisionChecker
from drina.world.fast_geometry import _bucket_edges
from drina.world.fast_primitives import convex_hull, sat_penetration, seg_seg_dist
from drina.world.fast_validity import centres_blocked
from drina.world.map import Map
from tests.world.kernels import FastChecker, clip_area

SETTINGS = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def worlds(draw: st.DrawFn) -> tuple[Robot, Map, Lattice]:
    n = draw(st.integers(2, 5))
    hinges = tuple(draw(st.sampled_from((ADJACENT, DIAGONAL))) for _ in range(n - 1))
    side = draw(st.sampled_from((4.0, 6.0)))
    robot = Robot(n, side, hinges)
    obstacles = []
    for _ in range(draw(st.integers(1, 4))):
        x0 = draw(st.integers(0, 50))
        y0 = draw(st.integers(0, 30))
        w = draw(st.integers(1, 15))
        h = draw(st.integers(1, 15))
        if draw(st.booleans()):
            obstacles.append(box(x0, y0, x0 + w, y0 + h))
        else:
            obstacles.append(Polygon([(x0, y0), (x0 + w, y0 + 0.5 * h), (x0 + 0.3 * w, y0 + h)]))
    inflation = draw(st.sampled_from((0.5, 1.0, 2.0)))
    res = draw(st.sampled_from((1.0, 2.0)))
    world = Map(60.0, 40.0, tuple(obstacles), resolution=res, inflation=inflation)
    step = draw(st.sampled_from((5.0, 15.0, 45.0)))
    q0 = tuple(draw(st.floats(lo, hi)) for lo, hi in [(-180.0, 180.0), *robot.joint_limits])
    origin = Pose(float(draw(st.integers(5, 55))) + draw(st.sampled_from((0.0, 0.25))), 20.0, robot.normalise(q0))
    return robot, world, Lattice(robot, world, origin, step)


def _random_keys(lat: Lattice, rng: np.random.Generator, count: int) -> np.ndarray:
    keys = np.zeros((count, lat.dims), dtype=np.int64)
    keys[:, 0] = rng.integers(lat.ix_min, lat.ix_max + 1, count)
    keys[:, 1] = rng.integers(lat.iy_min, lat.iy_max + 1, count)
    keys[:, 2] = rng.integers(0, lat.heading_steps, count)
    keys[:, 3:] = rng.integers(lat.k_min, lat.k_max + 1, (count, lat.robot.modules - 1))
    return keys


@SETTINGS
@given(worlds(), st.integers(0, 2**31))
def test_corners_match_the_reference_kinematics(w: tuple, seed: int) -> None:
    robot, _, lat = w
    keys = _random_keys(lat, np.random.default_rng(seed), 50)
    x, y, q = lat.states(keys)
    assert np.allclose(FastChecker(lat).corners(keys), module_corners(robot, x, y, q), atol=1e-9)


@SETTINGS
@given(worlds(), st.integers(0, 2**31))
def test_states_agree_with_the_reference(w: tuple, seed: int) -> None:
    robot, world, lat = w
    keys = _random_keys(lat, np.random.default_rng(seed), 400)
    x, y, q = lat.states(keys)
    ref = CollisionChecker(robot, world).states_valid(x, y, q) & lat.in_bounds(keys)
    fast = FastChecker(lat).states_valid(keys)
    assert not np.any(fast & ~ref), "the fast check accepts a state the reference rejects"
    assert np.array_equal(fast, ref)


@SETTINGS
@given(worlds(), st.integers(0, 2**31))
def test_centres_reject_only_states_the_reference_rejects(w: tuple, seed: int) -> None:
    # centres_blocked lets the search drop a new state unqueued: it must never refuse a free state
    robot, world, lat = w
    keys = _random_keys(lat, np.random.default_rng(seed), 400)
    keys = keys[lat.in_bounds(keys)]
    x, y, q = lat.states(keys)
    ref = CollisionChecker(robot, world).states_valid(x, y, q)
    checker = FastChecker(lat)
    cen = module_corners(robot, x, y, q).mean(axis=2)
    blocked = np.array([centres_blocked(checker.geo.field, checker.geo.fp, c) for c in cen], dtype=bool)
    assert not np.any(blocked & ref), "a free state is rejected by its centres"
    assert not np.any(blocked & checker.states_valid(keys))


def test_centres_reject_a_module_inside_an_obstacle_a_wall_or_its_neighbour() -> None:
    robot = Robot(3, 10.0)
    world = Map(100.0, 60.0, (box(40.0, 0.0, 60.0, 30.0),), resolution=1.0, inflation=1.0)
    geo = FastChecker(Lattice(robot, world, Pose(20.0, 45.0, (0.0, 0.0, 0.0)), 5.0)).geo

    def blocked(*centres: tuple[float, float]) -> bool:
        return bool(centres_blocked(geo.field, geo.fp, np.array(centres, dtype=float)))

    assert not blocked((20.0, 45.0), (30.0, 45.0), (40.0, 45.0))
    assert blocked((20.0, 45.0), (30.0, 45.0), (50.0, 15.0))  # inside the box
    assert blocked((3.0, 45.0), (13.0, 45.0), (23.0, 45.0))  # past the wall
    assert blocked((20.0, 45.0), (30.0, 45.0), (21.0, 46.0))  # the first and third overlap


@SETTINGS
@given(worlds(), st.integers(0, 2**31))
def test_steps_agree_with_the_reference(w: tuple, seed: int) -> None:
    robot, world, lat = w
    rng = np.random.default_rng(seed)
    ref_checker = CollisionChecker(robot, world)
    fast = FastChecker(lat)
    keys = _random_keys(lat, rng, 3000)
    keys = keys[fast.states_valid(keys)][:200]
    moves = paper_moves(robot.modules)
    a = np.repeat(keys, 4, axis=0)
    b = lat.wrap(a + moves[rng.integers(0, len(moves), len(a))])
    ok = fast.states_valid(b)
    a, b = a[ok], b[ok]
    if not len(a):
        return
    xa, ya, qa = lat.states(a)
    xb, yb, qb = lat.states(b)
    ref = ref_checker.steps_valid(xa, ya, qa, xb, yb, qb)
    got = fast.steps_valid(a, b)
    assert not np.any(got & ~ref), "the fast check accepts a step the reference rejects"
    assert np.array_equal(got, ref)


def test_steps_near_walls_agree_in_a_tight_corridor() -> None:
    """Many borderline steps: a four-module robot in a passage it only just fits."""
    robot = Robot(4, 10.0)
    world = Map(120.0, 40.0, (box(40, 0, 80, 12), box(40, 28, 80, 40)), resolution=1.0, inflation=2.0)
    lat = Lattice(robot, world, Pose(60.0, 20.0, robot.shape("I", 180.0)), 5.0)
    fast = FastChecker(lat)
    rng = np.random.default_rng(7)
    keys = _random_keys(lat, rng, 20000)
    keys[:, 0] = rng.integers(-40, 20, len(keys))
    keys[:, 1] = rng.integers(-3, 4, len(keys))
    keys[:, 2:] = rng.integers(-3, 4, (len(keys), 4))
    keys[:, 2] %= lat.heading_steps
    keys = keys[lat.in_bounds(keys)]
    x, y, q = lat.states(keys)
    ref_checker = CollisionChecker(robot, world)
    ref = ref_checker.states_valid(x, y, q)
    assert np.array_equal(fast.states_valid(keys), ref)
    assert ref.sum() > 50 and not ref.all()
    a = np.repeat(keys[ref][:500], 6, axis=0)
    moves = paper_moves(4)
    b = lat.wrap(a + moves[rng.integers(0, len(moves), len(a))])
    ok = fast.states_valid(b)
    a, b = a[ok], b[ok]
    xa, ya, qa = lat.states(a)
    xb, yb, qb = lat.states(b)
    ref_steps = ref_checker.steps_valid(xa, ya, qa, xb, yb, qb)
    assert np.array_equal(fast.steps_valid(a, b), ref_steps)
    assert ref_steps.sum() > 50 and not ref_steps.all()


def test_zero_inflation_is_a_subset_of_the_reference() -> None:
    robot = Robot(3, 5.0)
    world = Map(40.0, 30.0, (box(18, 0, 22, 14),), resolution=1.0, inflation=0.0)
    lat = Lattice(robot, world, Pose(10.0, 15.0, (0.0, 0.0, 0.0)), 15.0)
    keys = _random_keys(lat, np.random.default_rng(3), 3000)
    x, y, q = lat.states(keys)
    ref = CollisionChecker(robot, world).states_valid(x, y, q) & lat.in_bounds(keys)
    fast = FastChecker(lat).states_valid(keys)
    assert not np.any(fast & ~ref)
    assert fast.sum() > 0.9 * ref.sum()


points = st.floats(-20, 20, allow_nan=False, allow_infinity=False).map(lambda v: round(v, 3))


@settings(max_examples=200, deadline=None)
@given(points, points, points, points, points, points, points, points)
def test_segment_distance_matches_shapely(ax, ay, bx, by, cx, cy, dx, dy) -> None:  # noqa: ANN001
    ref = shapely.distance(shapely.linestrings([(ax, ay), (bx, by)]), shapely.linestrings([(cx, cy), (dx, dy)]))
    assert abs(seg_seg_dist(ax, ay, bx, by, cx, cy, dx, dy) - ref) < 1e-7


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(points, points), min_size=3, max_size=12), points, points, st.floats(0, 3.1))
def test_hull_and_clipped_area_match_shapely(pts, qx, qy, turn) -> None:  # noqa: ANN001
    arr = np.array(pts, dtype=float)
    ref_hull = shapely.convex_hull(shapely.multipoints(arr))
    out = np.zeros((13, 2))
    k = convex_hull(arr.copy(), len(arr), out)
    if ref_hull.geom_type != "Polygon" or ref_hull.area < 1e-6:
        return
    assert abs(Polygon(out[:k]).area - ref_hull.area) < 1e-6 * max(1.0, ref_hull.area)
    c, s = np.cos(turn), np.sin(turn)
    sq = np.array([[0, 0], [6, 0], [6, 6], [0, 6]], dtype=float) @ np.array([[c, s], [-s, c]]) + (qx, qy)
    a = clip_area(out, k, sq, np.zeros((32, 2)), np.zeros((32, 2)))
    assert abs(a - ref_hull.intersection(Polygon(sq)).area) < 1e-6 * max(1.0, ref_hull.area)


def test_separating_axis_depth_matches_the_reference() -> None:
    from drina.world.collision import convex_quad_separation

    rng = np.random.default_rng(1)
    for _ in range(300):
        a = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float) * 5
        t = rng.uniform(0, 6.3)
        rot = np.array([[np.cos(t), np.sin(t)], [-np.sin(t), np.cos(t)]])
        b = a @ rot + rng.uniform(-6, 6, 2)
        pen = sat_penetration(a, b)
        ref = convex_quad_separation(a, b)
        if pen > 1e-7:
            assert abs(-pen - ref) < 1e-9
        else:
            assert ref >= -1e-7


def test_clearance_grid_matches_point_clearance_on_concave_polygons_with_holes() -> None:
    from drina.world.fast_geometry import grid_clearance

    outer = [(10, 10), (50, 10), (50, 40), (30, 20), (10, 40)]
    hole = [(15, 12), (20, 12), (20, 16), (15, 16)]
    world = Map(60, 50, (Polygon(outer, [hole]), box(40, 40, 45, 48)), resolution=1, inflation=1)  # ints on purpose
    gx = np.arange(0, 60.25, 0.25)
    gy = np.arange(0, 50.25, 0.25)
    got = grid_clearance(world, 0, 0, 0.25, len(gx), len(gy))
    pts = np.stack(np.meshgrid(gx, gy, indexing="ij"), axis=-1)
    assert np.abs(got - world.point_clearance(pts)).max() < 1e-9


@SETTINGS
@given(st.lists(st.tuples(*[st.floats(-20.0, 120.0)] * 4), max_size=30), st.integers(1, 12), st.integers(1, 12))
def test_bucketed_edges_list_every_edge_whose_box_meets_the_bucket_in_edge_order(edges, bnx, bny) -> None:  # noqa: ANN001
    edges = np.array(edges, dtype=np.float64).reshape(-1, 4)
    bsize = 9.0
    bstart, items = _bucket_edges(edges, bsize, bnx, bny)
    assert len(bstart) == bnx * bny + 1 and bstart[-1] == len(items)
    for b in range(bnx * bny):
        i, j = divmod(b, bny)
        want = [e for e, (x0, y0, x1, y1) in enumerate(edges)
                if min(max(int(np.floor(min(x0, x1) / bsize)), 0), bnx - 1) <= i
                <= min(max(int(np.floor(max(x0, x1) / bsize)), 0), bnx - 1)
                and min(max(int(np.floor(min(y0, y1) / bsize)), 0), bny - 1) <= j
                <= min(max(int(np.floor(max(y0, y1) / bsize)), 0), bny - 1)]
        assert items[bstart[b]:bstart[b + 1]].tolist() == want
