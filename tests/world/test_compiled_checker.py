"""CompiledChecker (the fast engine's compiled tests on any state) against the reference CollisionChecker."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numba import njit
from shapely.geometry import Polygon, box

from drina.robot import ADJACENT, DIAGONAL, Robot
from drina.world.collision import CollisionChecker
from drina.world.compiled_checker import CompiledChecker, _step_free_by_bounds, _step_ok
from drina.world.map import Map

SETTINGS = settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def cases(draw: st.DrawFn) -> tuple[Robot, Map, float, float]:
    n = draw(st.integers(2, 5))
    hinges = tuple(draw(st.sampled_from((ADJACENT, DIAGONAL))) for _ in range(n - 1))
    robot = Robot(n, draw(st.sampled_from((4.0, 6.0))), hinges)
    obstacles = []
    for _ in range(draw(st.integers(1, 5))):
        x0, y0 = draw(st.integers(0, 50)), draw(st.integers(0, 30))
        w, h = draw(st.integers(1, 15)), draw(st.integers(1, 15))
        if draw(st.booleans()):
            obstacles.append(box(x0, y0, x0 + w, y0 + h))
        else:
            obstacles.append(Polygon([(x0, y0), (x0 + w, y0 + 0.5 * h), (x0 + 0.3 * w, y0 + h)]))
    res = draw(st.sampled_from((1.0, 2.0)))
    world = Map(60.0, 40.0, tuple(obstacles), resolution=res, inflation=draw(st.sampled_from((0.5, 1.0, 2.0))))
    return robot, world, res, draw(st.sampled_from((5.0, 15.0, 45.0, 90.0)))


def _random_states(robot: Robot, world: Map, rng: np.random.Generator, count: int) -> np.ndarray:
    """Rows (x, y, q1..qn): anywhere in the map, q1 over two turns, the hinges over (a little beyond) their ranges."""
    cols = [rng.uniform(0, world.width, count), rng.uniform(0, world.height, count), rng.uniform(-360, 360, count)]
    cols += [rng.uniform(lo - 5.0, hi + 5.0, count) for lo, hi in robot.joint_limits]
    return np.stack(cols, axis=1)


def _split(v: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return v[:, 0], v[:, 1], v[:, 2:]


@SETTINGS
@given(cases(), st.integers(0, 2**31))
def test_states_agree_with_the_reference(case: tuple, seed: int) -> None:
    robot, world, res, step = case
    s = _random_states(robot, world, np.random.default_rng(seed), 400)
    ref = CollisionChecker(robot, world).states_valid(*_split(s))
    checker = CompiledChecker(robot, world, res, step)
    got = checker.states_valid(*_split(s))
    assert not np.any(got & ~ref), "the compiled check accepts a state the reference rejects"
    assert np.array_equal(got, ref)
    assert [checker.state_valid(v) for v in s[:40]] == list(ref[:40])


def _steps(robot: Robot, world: Map, checker: CompiledChecker, rng: np.random.Generator, size: float, turn: float,
           count: int) -> tuple[np.ndarray, np.ndarray]:
    """Steps between valid states: a random move of up to ``size`` in x, y and ``turn`` per angle, some coordinates still."""
    a = _random_states(robot, world, rng, 4 * count)
    a = a[checker.states_valid(*_split(a))][:count]
    d = np.concatenate([rng.uniform(-size, size, (len(a), 2)), rng.uniform(-turn, turn, (len(a), robot.modules))],
                       axis=1)
    d[rng.random(d.shape) < 0.3] = 0.0
    b = a + d
    keep = checker.states_valid(*_split(b))
    return a[keep], b[keep]


@SETTINGS
@given(cases(), st.integers(0, 2**31))
def test_steps_agree_with_the_reference(case: tuple, seed: int) -> None:
    robot, world, res, step = case
    rng = np.random.default_rng(seed)
    checker = CompiledChecker(robot, world, res, step)
    a, b = _steps(robot, world, checker, rng, res, step, 300)
    if not len(a):
        return
    ref = CollisionChecker(robot, world).steps_valid(*_split(a), *_split(b))
    got = checker.steps_valid(*_split(a), *_split(b))
    assert not np.any(got & ~ref), "the compiled check accepts a step the reference rejects"
    assert np.array_equal(got, ref)


def test_steps_in_a_tight_corridor_agree_and_some_fail() -> None:
    """Borderline steps: a four-module robot in a passage it only just fits, turning and moving."""
    robot = Robot(4, 10.0)
    world = Map(120.0, 40.0, (box(40, 0, 80, 12), box(40, 28, 80, 40)), resolution=1.0, inflation=2.0)
    checker = CompiledChecker(robot, world, 1.0, 5.0)
    rng = np.random.default_rng(7)
    n = 6000
    a = np.stack([rng.uniform(20, 80, n), rng.uniform(17, 23, n), rng.uniform(170, 190, n),
                  *(rng.uniform(-10, 10, n) for _ in range(3))], axis=1)
    ok = checker.states_valid(*_split(a))
    ref_checker = CollisionChecker(robot, world)
    assert np.array_equal(ok, ref_checker.states_valid(*_split(a)))
    a = a[ok][:600]
    b = a + np.concatenate([rng.uniform(-1, 1, (len(a), 2)), rng.uniform(-6, 6, (len(a), 4))], axis=1)
    keep = checker.states_valid(*_split(b))
    a, b = a[keep], b[keep]
    ref = ref_checker.steps_valid(*_split(a), *_split(b))
    assert np.array_equal(checker.steps_valid(*_split(a), *_split(b)), ref)
    assert ref.sum() > 20 and not ref.all()


@SETTINGS
@given(cases(), st.integers(0, 2**31))
def test_a_motion_is_its_substeps(case: tuple, seed: int) -> None:
    """motion_valid is the reference's verdict on every sub-step (at most one lattice step) and its end state."""
    robot, world, res, step = case
    rng = np.random.default_rng(seed)
    checker = CompiledChecker(robot, world, res, step)
    ref = CollisionChecker(robot, world)
    a, b = _steps(robot, world, checker, rng, 6 * res, 3 * step, 30)
    for u, v in zip(a, b, strict=True):
        k = checker.substeps(u, v)
        pts = u + np.linspace(0.0, 1.0, k + 1)[:, None] * (v - u)
        assert np.all(np.abs(np.diff(pts, axis=0)) <= checker.max_step + 1e-9)
        want = bool(ref.states_valid(*_split(pts[1:])).all() and ref.steps_valid(*_split(pts[:-1]), *_split(pts[1:])).all())
        assert checker.motion_valid(u, v) == want


def test_a_motion_through_a_wall_fails_and_one_beside_it_passes() -> None:
    robot = Robot(3, 5.0)
    world = Map(100.0, 40.0, (box(48, 0, 52, 40),), resolution=1.0, inflation=1.0)
    checker = CompiledChecker(robot, world, 1.0, 5.0)
    start = np.array([20.0, 20.0, 0.0, 0.0, 0.0])
    assert checker.state_valid(start) and checker.state_valid(start + [50, 0, 0, 0, 0])
    assert not checker.motion_valid(start, start + [50, 0, 0, 0, 0])
    assert checker.motion_valid(start, start + [10, -5, 60, -45, -30])
    assert checker.substeps(start, start + [10, -5, 60, -45, -30]) == 12


def test_bad_lattice_steps_are_refused() -> None:
    world = Map(10.0, 10.0, (), resolution=1.0, inflation=0.5)
    with pytest.raises(ValueError, match="angle_step"):
        CompiledChecker(Robot(2, 1.0), world, 1.0, 120.0)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cases(), st.integers(0, 2**31))
def test_a_long_motion_is_its_substeps(case: tuple, seed: int) -> None:
    """Motions of up to 20 sub-steps (several bisection levels) against the reference's verdict on every sub-step."""
    robot, world, res, step = case
    rng = np.random.default_rng(seed)
    checker = CompiledChecker(robot, world, res, step)
    ref = CollisionChecker(robot, world)
    a, b = _steps(robot, world, checker, rng, 20 * res, min(8 * step, 179.0), 8)
    for u, v in zip(a, b, strict=True):
        k = checker.substeps(u, v)
        pts = u + np.linspace(0.0, 1.0, k + 1)[:, None] * (v - u)
        want = bool(ref.states_valid(*_split(pts[1:])).all() and ref.steps_valid(*_split(pts[:-1]), *_split(pts[1:])).all())
        assert checker.motion_valid(u, v) == want


def test_the_coarse_to_fine_order_tests_every_substep() -> None:
    """A turn of k sub-steps whose only failing test is the sweep of sub-step j fails, for every k <= 8 and j <= k.

    A straight three-module chain turns on the spot past a post that only the
    corner of its last module sweeps: every sub-step end is clear, one
    sub-step is not.  The expected verdict is the batched tests (compared with
    the reference above) on every sub-step end and every sub-step, so a
    sub-step left out of the bisection order would let a motion through.
    """
    robot = Robot(3, 4.0)
    world = Map(120.0, 40.0, (box(69.9, 19.9, 70.1, 20.1),), resolution=1.0, inflation=0.1)
    checker = CompiledChecker(robot, world, 1.0, 45.0)
    failing: dict[int, set[int]] = {}
    for k in range(1, 9):
        for h0 in np.arange(-180.0, 180.0, 3.0):
            u = np.array([60.0, 20.0, h0, 0.0, 0.0])
            v = u + np.array([0.0, 0.0, 45.0 * k, 0.0, 0.0])
            pts = u + np.linspace(0.0, 1.0, k + 1)[:, None] * (v - u)
            states = checker.states_valid(*_split(pts))
            steps = checker.steps_valid(*_split(pts[:-1]), *_split(pts[1:]))
            assert checker.substeps(u, v) == k
            assert checker.motion_valid(u, v) == bool(states[1:].all() and steps.all()), (k, h0)
            if states.all() and (~steps).sum() == 1:
                failing.setdefault(k, set()).add(int(np.flatnonzero(~steps)[0]) + 1)
    assert all(failing.get(k) == set(range(1, k + 1)) for k in range(1, 9)), failing


def test_the_buffered_entry_points_read_their_buffers() -> None:
    """check_state and check_motion test what was written into state_in and motion_in, nothing cached."""
    robot = Robot(3, 5.0)
    world = Map(100.0, 40.0, (box(48, 0, 52, 40),), resolution=1.0, inflation=1.0)
    checker = CompiledChecker(robot, world, 1.0, 5.0)
    free, inside = np.array([20.0, 20.0, 0.0, 0.0, 0.0]), np.array([50.0, 20.0, 0.0, 0.0, 0.0])
    for v, want in ((free, True), (inside, False), (free, True)):
        checker.state_in[:] = v
        assert checker.check_state() is want
    for a, b, want in ((free, free + [10, 0, 0, 0, 0], True), (free, free + [50, 0, 0, 0, 0], False),
                       (free, free + [0, 0, 90, 0, 0], True)):
        checker.motion_in[0], checker.motion_in[1] = a, b
        assert checker.check_motion() is want
        assert checker.motion_valid(a, b) is want


@njit
def _bound_and_phases(ctx, a, b):  # noqa: ANN001, ANN202
    """Per step a[t] -> b[t]: whether the one bound for all phases passes it, and whether the phase-by-phase test does."""
    out = np.zeros((len(a), 2), dtype=np.bool_)
    n = len(ctx.qa)
    for t in range(len(a)):
        for i in range(n):
            ctx.qa[i] = a[t, 2 + i]
            ctx.qb[i] = b[t, 2 + i]
        out[t, 0] = _step_free_by_bounds(ctx.geo, ctx.work, a[t, 0], a[t, 1], ctx.qa, b[t, 0], b[t, 1], ctx.qb, ctx.m0,
                                         ctx.corners, ctx.hinges, ctx.cen)
        out[t, 1] = _step_ok(ctx.geo, ctx.work, ctx.lo, ctx.hi, a[t, 0], a[t, 1], ctx.qa, b[t, 0], b[t, 1], ctx.qb,
                             ctx.m0, ctx.dk, ctx.corners, ctx.hinges, ctx.cen, ctx.qcur, False)
    return out


def _bound_never_passes_a_failing_step(checker: CompiledChecker, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    got = _bound_and_phases(checker._ctx, a, b)
    assert not np.any(got[:, 0] & ~got[:, 1]), "the one bound passes a step the phase-by-phase test fails"
    return got


@SETTINGS
@given(cases(), st.integers(0, 2**31))
def test_the_one_bound_for_all_phases_passes_only_free_steps(case: tuple, seed: int) -> None:
    """Sub-steps of up to one lattice step in every coordinate, between valid states, bent chains included."""
    robot, world, res, step = case
    checker = CompiledChecker(robot, world, res, step)
    a, b = _steps(robot, world, checker, np.random.default_rng(seed), res, step, 300)
    if len(a):
        _bound_never_passes_a_failing_step(checker, a, b)


def test_the_one_bound_decides_some_steps_and_leaves_the_tight_ones() -> None:
    """Near a corridor and a post the bound passes some free steps, leaves others (close modules, obstacles near)
    to the phases, and some steps fail."""
    robot = Robot(4, 6.0)
    world = Map(120.0, 60.0, (box(40, 0, 80, 20), box(40, 40, 80, 60), box(95, 25, 100, 35)), resolution=1.0,
                inflation=1.0)
    checker = CompiledChecker(robot, world, 1.0, 5.0)
    rng = np.random.default_rng(3)
    a = _random_states(robot, world, rng, 20000)
    a = a[checker.states_valid(*_split(a))][:2000]
    b = a + np.concatenate([rng.uniform(-1, 1, (len(a), 2)), rng.uniform(-5, 5, (len(a), 4))], axis=1)
    keep = checker.states_valid(*_split(b))
    got = _bound_never_passes_a_failing_step(checker, a[keep], b[keep])
    assert got[:, 0].sum() > 20 and (got[:, 1] & ~got[:, 0]).sum() > 20 and (~got[:, 1]).sum() > 5, got.sum(axis=0)


def test_a_motion_counts_the_tests_it_makes() -> None:
    """A valid motion of k sub-steps tests k states and k sub-steps; one whose end is blocked stops after one state."""
    robot = Robot(3, 5.0)
    world = Map(100.0, 40.0, (box(48, 0, 52, 40),), resolution=1.0, inflation=1.0)
    checker = CompiledChecker(robot, world, 1.0, 5.0)
    start = np.array([20.0, 20.0, 0.0, 0.0, 0.0])
    before = checker.motion_tests.copy()
    assert checker.motion_valid(start, start + [10, -5, 60, -45, -30])
    assert list(checker.motion_tests - before) == [12, 12]
    before = checker.motion_tests.copy()
    assert not checker.motion_valid(start, start + [30, 0, 0, 0, 0])  # module 1 ends inside the wall
    assert list(checker.motion_tests - before) == [1, 0]
