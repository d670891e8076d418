"""CompiledChecker (the fast engine's compiled tests on any state) against the reference CollisionChecker."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from numba import njit
from shapely.geometry import Polygon, box

from drina.kinematics import module_corners
from drina.robot import ADJACENT, DIAGONAL, Robot
from drina.world.collision import CollisionChecker
from drina.world.compiled_checker import (
    CompiledChecker,
    _largest_free_span,
    _point,
    _span_rho,
    _span_setup,
    _state_ok,
    _step_ok,
    _substep_moves,
)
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


@njit
def _plain_motion(ctx, a, b, steps):  # noqa: ANN001, ANN202
    """The definition: every sub-step end (not a) passes the state test and every sub-step the phase by phase one."""
    for t in range(1, steps + 1):
        xa, ya = _point(a, b, t - 1, steps, ctx.qa)
        xb, yb = _point(a, b, t, steps, ctx.qb)
        if not _state_ok(ctx.geo, ctx.lo, ctx.hi, xb, yb, ctx.qb, ctx.m0, ctx.corners, ctx.hinges, ctx.cen):
            return False
        if not _step_ok(ctx.geo, ctx.work, ctx.lo, ctx.hi, xa, ya, ctx.qa, xb, yb, ctx.qb, ctx.m0, ctx.dk,
                        ctx.corners, ctx.hinges, ctx.cen, ctx.qcur, False):
            return False
    return True


@SETTINGS
@given(cases(), st.integers(0, 2**31))
def test_a_motion_is_every_state_and_step_test_of_its_substeps(case: tuple, seed: int) -> None:
    """motion_valid (coarse ends, then spans and phases, ends inside spans untested) against its definition, on
    motions of up to a dozen lattice steps, from valid and from invalid starts."""
    robot, world, res, step = case
    rng = np.random.default_rng(seed)
    checker = CompiledChecker(robot, world, res, step)
    a = _random_states(robot, world, rng, 300)
    d = np.concatenate([rng.uniform(-12 * res, 12 * res, (len(a), 2)),
                        rng.uniform(-12 * step, 12 * step, (len(a), robot.modules))], axis=1)
    d[rng.random(d.shape) < 0.3] = 0.0
    valid = _steps(robot, world, checker, rng, 1.0, 1.0, len(a) // 2)[0]
    a[: len(valid)] = valid
    b = a + d
    got = np.array([checker.motion_valid(u, v) for u, v in zip(a, b, strict=True)])
    want = np.array([_plain_motion(checker._ctx, u, v, checker.substeps(u, v)) for u, v in zip(a, b, strict=True)])
    assert np.array_equal(got, want), np.flatnonzero(got != want)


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
def _span_and_phases(ctx, a, b, steps):  # noqa: ANN001, ANN202
    """Per motion a[t] -> b[t] of steps[t] sub-steps: the largest span the bounds show free from a, and how many
    sub-steps from a the phase-by-phase test passes before its first failure."""
    out = np.zeros((len(a), 2), dtype=np.int64)
    n = len(ctx.qa)
    geo, w, sp = ctx.geo, ctx.work, ctx.span
    for t in range(len(a)):
        for i in range(n):
            ctx.qa[i] = a[t, 2 + i]
        _substep_moves(sp, a[t], b[t], steps[t], n)
        _span_setup(geo, w, sp, a[t, 0], a[t, 1], ctx.qa, ctx.m0, ctx.corners, ctx.hinges, ctx.cen)
        k = _largest_free_span(geo, w, sp, ctx.corners, steps[t])
        out[t, 0] = k
        for u in range(steps[t]):
            xa, ya = _point(a[t], b[t], u, steps[t], ctx.qa)
            xb, yb = _point(a[t], b[t], u + 1, steps[t], ctx.qb)
            if not _step_ok(geo, w, ctx.lo, ctx.hi, xa, ya, ctx.qa, xb, yb, ctx.qb, ctx.m0, ctx.dk, ctx.corners,
                            ctx.hinges, ctx.cen, ctx.qcur, False):
                break
            out[t, 1] += 1
    return out


def _spans_hold_only_free_steps(checker: CompiledChecker, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    steps = np.array([checker.substeps(u, v) for u, v in zip(a, b, strict=True)], dtype=np.int64)
    got = _span_and_phases(checker._ctx, a, b, steps)
    bad = got[:, 0] > got[:, 1]
    assert not bad.any(), f"a span holds a sub-step the phase-by-phase test fails: {a[bad][0]} -> {b[bad][0]}"
    return np.column_stack([got, steps])


@njit
def _span_terms(ctx, a, b, steps):  # noqa: ANN001, ANN202
    """``rho`` of :func:`_span_free` for the whole motion a -> b, and its terms per rotation centre."""
    n = len(ctx.qa)
    for i in range(n):
        ctx.qa[i] = a[2 + i]
    _substep_moves(ctx.span, a, b, steps, n)
    _span_setup(ctx.geo, ctx.work, ctx.span, a[0], a[1], ctx.qa, ctx.m0, ctx.corners, ctx.hinges, ctx.cen)
    _span_rho(ctx.work, ctx.span, steps, n)
    return ctx.work.rho.copy(), ctx.span.term.copy()


def _phase_samples(a: np.ndarray, b: np.ndarray, steps: int, fine: int = 6) -> np.ndarray:
    """States along the reference's execution of the motion: per sub-step the linear move, then each angle in
    chain order, each cut ``fine`` times."""
    out = [a]
    for u in range(steps):
        s0, s1 = a + (b - a) * u / steps, a + (b - a) * (u + 1) / steps
        cur = s0.copy()
        for f in range(1, fine + 1):
            out.append(np.concatenate([s0[:2] + (s1[:2] - s0[:2]) * f / fine, cur[2:]]))
        cur[:2] = s1[:2]
        for j in range(2, len(a)):
            for f in range(1, fine + 1):
                v = cur.copy()
                v[j] = s0[j] + (s1[j] - s0[j]) * f / fine
                out.append(v)
            cur[j] = s1[j]
    return np.array(out)


def _in_frame(corners: np.ndarray, p: int) -> np.ndarray:
    """Every module's corners (samples, n, 4, 2) in module p's frame (origin its first corner, x along its first
    edge)."""
    e = corners[:, p, 1] - corners[:, p, 0]
    u = e / np.linalg.norm(e, axis=1, keepdims=True)
    c, s = u[:, 0, None, None], u[:, 1, None, None]
    rel = corners - corners[:, p, 0][:, None, None, :]
    return np.stack([c * rel[..., 0] + s * rel[..., 1], -s * rel[..., 0] + c * rel[..., 1]], axis=-1)


@SETTINGS
@given(st.integers(2, 6), st.sampled_from((ADJACENT, DIAGONAL)), st.integers(0, 2**31))
def test_the_span_bounds_bound_every_points_travel(n: int, kind: str, seed: int) -> None:
    """Against the kinematics (:func:`drina.kinematics.module_corners`) along the reference's phases, sampled: no
    corner of module i travels further than rho_i, and in module p's frame no corner of a module q >= p + 2
    further than the terms of the hinges between them (the sampled path, a chord at a time, is a lower bound)."""
    robot = Robot(n, 4.0, tuple(kind if i % 2 else ADJACENT for i in range(n - 1)))
    world = Map(400.0, 400.0, (), resolution=1.0, inflation=0.5)
    checker = CompiledChecker(robot, world, 1.0, 5.0)
    rng = np.random.default_rng(seed)
    for _ in range(12):
        lo, hi = np.array(robot.joint_limits).T
        a = np.concatenate([[200.0, 200.0, rng.uniform(-180, 180)], rng.uniform(lo, hi)])
        keep = [rng.random(2 + n) < 0.7, np.arange(2 + n) < 2, np.arange(2 + n) == rng.integers(2, 2 + n),
                (np.arange(2 + n) < 2) | (np.arange(2 + n) == rng.integers(2, 2 + n))][rng.integers(4)]
        d = np.concatenate([rng.uniform(-10, 10, 2), rng.uniform(-40, 40, n)]) * keep  # all, moves, one angle, both
        b = a.copy()
        b[:3] += d[:3]
        b[3:] = np.clip(a[3:] + d[3:], lo, hi)
        steps = checker.substeps(a, b)
        rho, term = _span_terms(checker._ctx, a, b, steps)
        pts = _phase_samples(a, b, steps)
        corners = module_corners(robot, pts[:, 0], pts[:, 1], pts[:, 2:])
        travel = np.linalg.norm(np.diff(corners, axis=0), axis=-1).sum(axis=0).max(axis=1)
        assert np.all(travel <= rho + 1e-9), (travel, rho)
        for p in range(n):
            framed = _in_frame(corners, p)
            drift = np.linalg.norm(np.diff(framed, axis=0), axis=-1).sum(axis=0).max(axis=1)
            for q in range(p + 2, n):
                assert drift[q] <= term[q, p + 1:q + 1].sum() + 1e-9, (p, q, drift[q], term[q])


@SETTINGS
@given(cases(), st.integers(0, 2**31), st.sampled_from((1, 4, 12)))
def test_the_span_bounds_hold_only_free_sub_steps(case: tuple, seed: int, reach: int) -> None:
    """Motions of one to a dozen lattice steps in every coordinate from valid states, bent chains included: every
    sub-step of the span the bounds show free passes the phase-by-phase test."""
    robot, world, res, step = case
    checker = CompiledChecker(robot, world, res, step)
    a, b = _steps(robot, world, checker, np.random.default_rng(seed), reach * res, reach * step, 200)
    if len(a):
        _spans_hold_only_free_steps(checker, a, b)


def test_the_span_bounds_decide_long_spans_and_leave_the_tight_ones() -> None:
    """Near a corridor and a post the bounds show whole motions free, parts of others, and leave the tight
    sub-steps (close modules, obstacles near) to the phases: some of those pass, some fail."""
    robot = Robot(4, 6.0)
    world = Map(120.0, 60.0, (box(40, 0, 80, 20), box(40, 40, 80, 60), box(95, 25, 100, 35)), resolution=1.0,
                inflation=1.0)
    checker = CompiledChecker(robot, world, 1.0, 5.0)
    rng = np.random.default_rng(3)
    a = _random_states(robot, world, rng, 20000)
    a = a[checker.states_valid(*_split(a))][:2000]
    b = a + np.concatenate([rng.uniform(-6, 6, (len(a), 2)), rng.uniform(-15, 15, (len(a), 4))], axis=1)
    keep = checker.states_valid(*_split(b))
    got = _spans_hold_only_free_steps(checker, a[keep], b[keep])
    span, free, steps = got.T
    whole, part = (span == steps).sum(), ((span > 0) & (span < steps)).sum()
    left_free, left_blocked = ((span == 0) & (free > 0)).sum(), ((span == 0) & (free == 0)).sum()
    assert min(whole, part, left_free) > 20 and left_blocked > 5, (whole, part, left_free, left_blocked)


def test_a_motion_counts_the_tests_it_makes() -> None:
    """A valid motion of k sub-steps tests k sub-steps and the states the spans do not hold; one whose end is
    blocked stops after one state."""
    robot = Robot(3, 5.0)
    world = Map(100.0, 40.0, (box(48, 0, 52, 40),), resolution=1.0, inflation=1.0)
    checker = CompiledChecker(robot, world, 1.0, 5.0)
    start = np.array([20.0, 20.0, 0.0, 0.0, 0.0])
    before = checker.motion_tests.copy()
    assert checker.motion_valid(start, start + [10, -5, 60, -45, -30])
    # the end, the ends at even sub-steps (the coarse stride is 2 for 12 sub-steps), then a; the spans hold the rest
    done = checker.motion_tests - before
    assert list(done[:2]) == [7, 12] and 6 <= done[2] <= 12  # the spans hold most sub-steps here, open space
    before = checker.motion_tests.copy()
    assert not checker.motion_valid(start, start + [30, 0, 0, 0, 0])  # module 1 ends inside the wall
    assert list(checker.motion_tests - before) == [1, 0, 0]
