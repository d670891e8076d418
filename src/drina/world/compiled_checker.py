"""The fast engine's compiled state and step tests on arbitrary states ``(x, y, q1..qn)``, for peers and tools.

:class:`CompiledChecker` answers the questions of
:class:`drina.world.collision.CollisionChecker` (the reference) with the
compiled tests of :mod:`drina.world.fast_geometry`, :func:`state_clear` and
:func:`step_clear`, unchanged.  Those tests read each module's cumulative
angle from a cosine and sine table indexed by lattice angle numbers; here the
table has two columns that are filled with the angles at hand before each
test, so the angles need not lie on any lattice:

* a state: column 0 holds its angles; :func:`state_clear` tests it;
* a step a -> b follows the reference's execution model, the linear move,
  then each changed hinge in chain order.  The linear move is one
  :func:`step_clear` call that turns no hinge; each hinge ``j`` that turns by
  ``d`` degrees is one call whose move turns hinge ``j`` by one "angle step"
  from column 0 (the angles before the turn) to column 1 (after it), with the
  geometry's angle step set to ``|d|`` (its arc bounds and apex points).
  That is the phase :func:`step_clear` runs for a lattice step, with the
  reference's turn.

The same guarantee as the fast engine's: the answers are the reference's
(with ``inflation == 0`` a subset of them, see :mod:`drina.world.fast_geometry`).
:meth:`CompiledChecker.motion_valid` checks one straight-line motion cut into
sub-steps of at most one lattice step in every coordinate, in one compiled
call.  Its verdict is that of testing every sub-step end (the state test)
and every sub-step (the phases), but it makes far fewer tests, and it makes
them coarse to fine so that an invalid motion fails early: the end state,
then up to about eight other ends in bisection order (the middle, the
quarters, ...; as OMPL's ``DiscreteMotionValidator``), then the sub-steps
from the start on, a span at a time.  From each place, bounds on how far
every point of every module can travel (:func:`_span_free`: the linear move
plus each hinge's arcs, with the arcs' radii allowed to grow as the hinges
further down the chain unfold) against its clearance, and on how far each
pair of modules can move relative to each other against their gap, show as
many sub-steps free at once as they can, with one set of forward kinematics;
their ends then need no state test either.  Only a sub-step the bounds
cannot show free runs the phases (which compute only the angles a hinge
changes), and its end the state test.  The bounds only ever hold sub-steps
the phases pass, so they change the time, not the answer.
:attr:`CompiledChecker.motion_tests` counts the states and sub-steps tested
inside motions.

A call from Python to a compiled function costs more than a short test when
its arguments are many arrays in tuples (numba works out their types and
unpacks each on every call: about 10 microseconds for the ``Geo`` and
``Work`` tuples).  So the checker keeps its tables, scratch arrays and two
input buffers in one compiled record (a numba ``StructRef``) and calls the
compiled entry points of :func:`_ctx_state` and :func:`_ctx_motion` with
that record alone (:meth:`CompiledChecker.check_state`,
:meth:`CompiledChecker.check_motion`: write the state or the motion's ends
into :attr:`CompiledChecker.state_in` / :attr:`CompiledChecker.motion_in`
first), well under a microsecond of call overhead.  One checker is not safe
to use from several threads at once (it keeps its scratch arrays and
tables); the compiled calls hold the GIL.
"""

from __future__ import annotations

import math
from collections import namedtuple
from typing import Any

import numpy as np
from numba import typeof
from numba.core import types
from numba.experimental import structref
from numpy.typing import ArrayLike, NDArray

from drina.compiled import borrowed, kernel
from drina.robot import JOINT_SLACK, Robot
from drina.world.fast_geometry import F_OBS_THR, F_RCIRC, F_STEP, F_WALL_THR, I_N, Geo, build_geo, fk, make_work
from drina.world.fast_primitives import sat_penetration
from drina.world.fast_validity import centres_of, parent_bounds, state_clear, step_clear
from drina.world.map import Map

#: Largest angle sub-step of a motion, degrees (the reference's apex points need a turn below 180 degrees).
MAX_ANGLE_STEP = 90.0

#: How many sub-step ends (about) a motion check tests before its first sub-step: the coarse part of its
#: coarse-to-fine order, where most invalid motions fail (chosen on recorded OMPL motions: docs/ompl-race.md).
FIRST_ENDS = 8

#: The span bounds' scratch (see :func:`_span_setup`, :func:`_span_free`): one sub-step's turns and move
#: (``turn``, n + 1), and per module pair ``rb``, ``cgap``, ``sgap`` and the terms of ``rho`` (``term``).
Span = namedtuple("Span", ["turn", "rb", "cgap", "sgap", "term"])


class CompiledChecker:
    """State, step and motion validity of one robot in one map with the fast engine's compiled tests.

    ``resolution`` (map units; default the map's) and ``angle_step``
    (degrees, at most :data:`MAX_ANGLE_STEP`) are the lattice step: the size of
    the clearance field's grid depends on the resolution, and
    :meth:`motion_valid` cuts a motion into sub-steps no larger than one cell
    in x and y and one angle step in every angle.
    """

    def __init__(self, robot: Robot, world: Map, resolution: float | None = None, angle_step: float = 5.0) -> None:
        res = float(world.resolution if resolution is None else resolution)
        if not (res > 0 and 0 < angle_step <= MAX_ANGLE_STEP):
            raise ValueError(f"resolution must be positive and angle_step in (0, {MAX_ANGLE_STEP:g}] degrees")
        n = robot.modules
        self.robot, self.map = robot, world
        # a two-column angle table (angle step 180 degrees): columns are filled per test
        self.geo: Geo = build_geo(robot, world, np.zeros(n), 180.0, (0.0, 0.0), res)
        self.work = make_work(n)
        self.lo = np.array([lim[0] for lim in robot.joint_limits], dtype=float) - JOINT_SLACK
        self.hi = np.array([lim[1] for lim in robot.joint_limits], dtype=float) + JOINT_SLACK
        self.max_step = np.array([res, res] + [float(angle_step)] * n)
        self._scratch = s = _Scratch(n)
        #: Input of :meth:`check_state`: one state ``(x, y, q1..qn)``.
        self.state_in = np.zeros(2 + n)
        #: Input of :meth:`check_motion`: row 0 the motion's start, row 1 its end.
        self.motion_in = np.zeros((2, 2 + n))
        #: Tests made inside motion checks so far: ``[0]`` sub-step end states, ``[1]`` sub-steps (swept tests),
        #: ``[2]`` of those sub-steps, the ones the span bounds held (the rest ran the phases).
        self.motion_tests = np.zeros(3, dtype=np.int64)
        self._ctx = _new_ctx(self.geo, self.work, s.span, self.lo, self.hi, self.max_step, s.m0, s.dk, s.corners, s.hinges,
                             s.cen, s.qcur, s.qa, s.qb, self.state_in, self.motion_in, self.motion_tests)
        _chain_reach(self.geo, self.work, s.span, s.m0, s.corners, s.hinges, s.cen, s.qa)
        self._state_entry = _entry(_ctx_state, self._ctx)
        self._motion_entry = _entry(_ctx_motion, self._ctx)

    def states_valid(self, x: ArrayLike, y: ArrayLike, q: ArrayLike) -> NDArray[np.bool_]:
        """Whether each state is in its joint ranges and free of collisions (shape of ``x``)."""
        x, y, q, shape = _states(x, y, q)
        s = self._scratch
        out = _states_ok(self.geo, self.lo, self.hi, x, y, q, s.m0, s.corners, s.hinges, s.cen)
        return out.reshape(shape)

    def state_valid(self, v: ArrayLike) -> bool:
        """One state given as a vector ``(x, y, q1..qn)``."""
        self.state_in[:] = v
        return self._state_entry(self._ctx)

    def check_state(self) -> bool:
        """Whether the state in :attr:`state_in` is valid (the shortest path for a single test)."""
        return self._state_entry(self._ctx)

    def steps_valid(self, xa: ArrayLike, ya: ArrayLike, qa: ArrayLike,
                    xb: ArrayLike, yb: ArrayLike, qb: ArrayLike) -> NDArray[np.bool_]:
        """Whether each step a -> b is free along its motion, as :meth:`CollisionChecker.steps_valid`.

        Both ends in their joint ranges, their validity assumed; q1 turns the
        short way round, every hinge by less than 180 degrees.
        """
        xa, ya, qa, shape = _states(xa, ya, qa)
        xb, yb, qb, _ = _states(xb, yb, qb)
        s = self._scratch
        out = _steps_ok(self.geo, self.work, self.lo, self.hi, xa, ya, qa, xb, yb, qb, s.m0, s.dk, s.corners,
                        s.hinges, s.cen, s.qcur)
        return out.reshape(shape)

    def motion_valid(self, a: ArrayLike, b: ArrayLike) -> bool:
        """Whether the straight line from state ``a`` to ``b`` (rows ``x, y, q1..qn``) is valid.

        The line is cut into equal sub-steps no larger than ``max_step`` in
        any coordinate; every sub-step's end state (not ``a``) and every
        sub-step are tested, in one compiled call.
        """
        self.motion_in[0] = a
        self.motion_in[1] = b
        return self._motion_entry(self._ctx)

    def check_motion(self) -> bool:
        """:meth:`motion_valid` of the motion in :attr:`motion_in` (row 0 to row 1)."""
        return self._motion_entry(self._ctx)

    def substeps(self, a: ArrayLike, b: ArrayLike) -> int:
        """How many sub-steps :meth:`motion_valid` cuts the motion a -> b into."""
        d = np.abs(np.asarray(b, dtype=float) - np.asarray(a, dtype=float))
        return max(1, int(math.ceil(float(np.max(d / self.max_step)) - 1e-9)))


class _Scratch:
    """Arrays the compiled calls work in (allocated once per checker)."""

    def __init__(self, n: int) -> None:
        self.m0 = np.zeros(n, dtype=np.int64)
        self.dk = np.zeros(n, dtype=np.int64)
        self.corners = np.zeros((n, 4, 2))
        self.hinges = np.zeros((n, 2))
        self.cen = np.zeros((n, 2))
        self.qcur = np.zeros(n)
        self.qa = np.zeros(n)
        self.qb = np.zeros(n)
        self.span = Span(np.zeros(n + 1), np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n)))


@structref.register
class _CtxType(types.StructRef):
    """The numba type of :class:`_Ctx`."""

    def preprocess_fields(self, fields: Any) -> tuple:
        return tuple((name, types.unliteral(t)) for name, t in fields)


class _Ctx(structref.StructRefProxy):
    """One checker's tables, scratch arrays and input buffers as one compiled record (one cheap argument)."""


_CTX_FIELDS = ["geo", "work", "span", "lo", "hi", "max_step", "m0", "dk", "corners", "hinges", "cen", "qcur", "qa", "qb",
               "state_in", "motion_in", "motion_tests"]
structref.define_proxy(_Ctx, _CtxType, _CTX_FIELDS)


@kernel
def _new_ctx(geo, work, span, lo, hi, max_step, m0, dk, corners, hinges, cen, qcur, qa, qb, state_in, motion_in,  # noqa: ANN001, ANN202
             motion_tests):
    """A :class:`_Ctx` built by compiled code numba caches on disk (``_Ctx(...)`` from Python compiles in every process)."""
    return _Ctx(geo, work, span, lo, hi, max_step, m0, dk, corners, hinges, cen, qcur, qa, qb, state_in, motion_in,
                motion_tests)


def _entry(dispatcher: Any, ctx: _Ctx) -> Any:
    """The compiled entry point of ``dispatcher`` for the record ``ctx``: no type dispatch on each call.

    A dispatcher works out its arguments' types on every call; the
    compiled overload's own entry point only unpacks them.  It is called
    with this one record, whose type it was compiled for, and nothing
    else.  Falls back to the dispatcher where numba keeps no entry point.
    """
    dispatcher(ctx)  # compile (or load from numba's cache) the overload for this record type
    for cres in dispatcher.overloads.values():
        if cres.signature.args == (typeof(ctx),):
            return getattr(cres, "entry_point", dispatcher)
    return dispatcher


def _states(x: ArrayLike, y: ArrayLike, q: ArrayLike) -> tuple[NDArray, NDArray, NDArray, tuple[int, ...]]:
    xa = np.asarray(x, dtype=np.float64)
    shape = xa.shape
    xs = np.ascontiguousarray(xa.reshape(-1))
    ys = np.ascontiguousarray(np.broadcast_to(np.asarray(y, dtype=np.float64), shape).reshape(-1))
    qa = np.asarray(q, dtype=np.float64)
    qs = np.ascontiguousarray(np.broadcast_to(qa, shape + qa.shape[-1:]).reshape(len(xs), qa.shape[-1]))
    return xs, ys, qs, shape


@kernel
def _load(geo, q, col):  # noqa: ANN001, ANN202
    """Fill column ``col`` of the angle tables with the cumulative angles of ``q`` (degrees)."""
    acc = 0.0
    for i in range(geo.ip[I_N]):
        acc += q[i]
        t = math.radians(acc)
        geo.cos_t[i, col] = math.cos(t)
        geo.sin_t[i, col] = math.sin(t)


@kernel
def _joints_ok(lo, hi, q):  # noqa: ANN001, ANN202
    for i in range(1, len(q)):
        if q[i] < lo[i - 1] or q[i] > hi[i - 1]:
            return False
    return True


@kernel
def _state_ok(geo, lo, hi, x, y, q, m0, corners, hinges, cen):  # noqa: ANN001, ANN202
    if not _joints_ok(lo, hi, q):
        return False
    _load(geo, q, 0)
    fk(geo, x, y, m0, corners, hinges)
    centres_of(corners, cen)
    return state_clear(geo, corners, cen)


@kernel
def _ctx_state(c):  # noqa: ANN001, ANN202
    """The state in ``c.state_in``."""
    geo = borrowed(c.geo)
    v = c.state_in
    q = c.qa
    for i in range(geo.ip[I_N]):
        q[i] = v[2 + i]
    return _state_ok(geo, c.lo, c.hi, v[0], v[1], q, c.m0, c.corners, c.hinges, c.cen)


@kernel
def _ctx_motion(c):  # noqa: ANN001, ANN202
    """The motion from ``c.motion_in[0]`` to ``c.motion_in[1]``."""
    return _motion_ok(borrowed(c.geo), borrowed(c.work), borrowed(c.span), c.lo, c.hi, c.motion_in[0], c.motion_in[1], c.max_step,
                      c.m0, c.dk, c.corners, c.hinges, c.cen, c.qcur, c.qa, c.qb, c.motion_tests)


@kernel
def _step_ok(geo, w, lo, hi, xa, ya, qa, xb, yb, qb, m0, dk, corners, hinges, cen, qcur, ready):  # noqa: ANN001, ANN202
    """One step: the linear move at a's angles, then each changed hinge in chain order (the reference's model).

    ``ready``: column 0 of the angle tables already holds a's angles and
    ``corners``, ``hinges``, ``cen`` and the parent bounds in ``w`` are a's
    (as :func:`_step_free_by_bounds` leaves them).  Each hinge phase starts
    from the previous phase's column 1 (the same angles, so the same
    numbers as loading them again) and recomputes only the angles of the
    modules the hinge carries.
    """
    n = geo.ip[I_N]
    if not (_joints_ok(lo, hi, qa) and _joints_ok(lo, hi, qb)):
        return False
    for i in range(n):
        dk[i] = 0
        qcur[i] = qa[i]
    if not ready:
        _load(geo, qa, 0)
    if xa != xb or ya != yb:
        if not ready:
            fk(geo, xa, ya, m0, corners, hinges)
            centres_of(corners, cen)
            parent_bounds(geo, w, corners, cen, hinges)
        if not step_clear(geo, w, xa, ya, m0, corners, cen, xb, yb, dk):
            return False
    for j in range(n):
        d = qb[j] - qa[j]
        if j == 0:
            d = (d + 180.0) % 360.0 - 180.0
        if d == 0.0:
            continue
        # column 0 holds qcur's angles; column 1 gets them after the turn (modules j.. change)
        qcur[j] += d
        _load_tail(geo, qcur, j)
        turn = math.radians(abs(d))
        geo.fp[F_STEP] = turn
        geo.apex_scale[1] = 1.0 / math.cos(turn / 2.0) ** 2
        fk(geo, xb, yb, m0, corners, hinges)
        centres_of(corners, cen)
        parent_bounds(geo, w, corners, cen, hinges)
        dk[j] = 1
        ok = step_clear(geo, w, xb, yb, m0, corners, cen, xb, yb, dk)
        dk[j] = 0
        if not ok:
            return False
        for i in range(j, n):  # the next phase starts from this one's end
            geo.cos_t[i, 0] = geo.cos_t[i, 1]
            geo.sin_t[i, 0] = geo.sin_t[i, 1]
    return True


@kernel
def _load_tail(geo, q, j):  # noqa: ANN001, ANN202
    """Column 1 of the angle tables: column 0's for the modules before ``j``, ``q``'s cumulative angles from ``j``
    on (summed as :func:`_load` sums them, so the same numbers)."""
    acc = 0.0
    for i in range(geo.ip[I_N]):
        acc += q[i]
        if i < j:
            geo.cos_t[i, 1] = geo.cos_t[i, 0]
            geo.sin_t[i, 1] = geo.sin_t[i, 0]
        else:
            t = math.radians(acc)
            geo.cos_t[i, 1] = math.cos(t)
            geo.sin_t[i, 1] = math.sin(t)


@kernel
def _states_ok(geo, lo, hi, xs, ys, qs, m0, corners, hinges, cen):  # noqa: ANN001, ANN202
    out = np.zeros(len(xs), dtype=np.bool_)
    for t in range(len(xs)):
        out[t] = _state_ok(geo, lo, hi, xs[t], ys[t], qs[t], m0, corners, hinges, cen)
    return out


@kernel
def _steps_ok(geo, w, lo, hi, xa, ya, qa, xb, yb, qb, m0, dk, corners, hinges, cen, qcur):  # noqa: ANN001, ANN202
    out = np.zeros(len(xa), dtype=np.bool_)
    for t in range(len(xa)):
        out[t] = _step_ok(geo, w, lo, hi, xa[t], ya[t], qa[t], xb[t], yb[t], qb[t], m0, dk, corners, hinges, cen,
                          qcur, False)
    return out


@kernel
def _substep_count(a, b, max_step):  # noqa: ANN001, ANN202
    k = 1.0
    for i in range(len(a)):
        k = max(k, math.ceil(abs(b[i] - a[i]) / max_step[i] - 1e-9))
    return int(k)


@kernel
def _stride(steps, ends):  # noqa: ANN001, ANN202
    """The smallest power of two ``s`` with ``ends * s >= steps``: with ``ends = 2`` the largest power of two below
    ``steps`` (1 when ``steps <= 2``), the first stride of the bisection order; with ``ends = FIRST_ENDS`` the
    stride of the ends tested before any sub-step (at most about that many of them, all when ``steps <= ends``)."""
    s = 1
    while ends * s < steps:
        s *= 2
    return s


@kernel
def _point(a, b, t, steps, q):  # noqa: ANN001, ANN202
    """Sub-step end ``t`` of ``steps`` on the line a -> b: its x and y; its angles into ``q`` (t = steps is b exactly)."""
    if t == steps:
        for i in range(len(q)):
            q[i] = b[2 + i]
        return b[0], b[1]
    f = t / steps
    for i in range(len(q)):
        q[i] = a[2 + i] + f * (b[2 + i] - a[2 + i])
    return a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])


@kernel
def _motion_ok(geo, w, sp, lo, hi, a, b, max_step, m0, dk, corners, hinges, cen, qcur, qa, qb, tests):  # noqa: ANN001, ANN202
    """Every sub-step of the line a -> b and every sub-step end is valid (a itself is not required to be).

    Coarse to fine, so that most invalid motions fail early: the end state,
    then the sub-step ends at multiples of a coarse stride (about
    :data:`FIRST_ENDS` of them, see :func:`_stride`) in bisection order.  Then the sub-steps from a on, a
    span at a time: from each place the bounds of :func:`_span_free` show as
    many sub-steps free at once as they can (:func:`_largest_free_span`);
    where they show none, the next sub-step runs the phase by phase test.
    The ends inside a span need no state test when the span starts at a
    valid state: the bounds keep every module clear of obstacles and walls,
    and every pair that moves relative to each other apart, and the pairs
    that do not move keep the start's relative pose (the joint ranges hold
    on the line between two ends that keep them).  So a is tested first (it
    is a tree state for OMPL, almost always valid); if it is not, every end
    is tested.  The verdict is the conjunction of the same tests as testing
    every end and every sub-step.  Counts the tests it makes in ``tests``
    (states; sub-steps, a span of k counting k and its ends none; sub-steps the spans held).
    """
    n = geo.ip[I_N]
    steps = _substep_count(a, b, max_step)
    x, y = _point(a, b, steps, steps, qb)
    tests[0] += 1
    if not _state_ok(geo, lo, hi, x, y, qb, m0, corners, hinges, cen):
        return False
    coarse = _stride(steps, FIRST_ENDS)
    s = _stride(steps, 2)
    while s >= coarse:
        for t in range(s, steps, 2 * s):
            x, y = _point(a, b, t, steps, qb)
            tests[0] += 1
            if not _state_ok(geo, lo, hi, x, y, qb, m0, corners, hinges, cen):
                return False
        s //= 2
    _point(a, b, 0, steps, qa)  # a's angles
    if not _joints_ok(lo, hi, qa):  # the sub-steps ask it of both their ends; a is the one not tested above
        return False
    _substep_moves(sp, a, b, steps, n)
    t = 0
    known = False  # whether the state at t is known valid
    certify = True  # whether a span's ends are valid: its start is
    while t < steps:
        x, y = _point(a, b, t, steps, qa)
        _span_setup(geo, w, sp, x, y, qa, m0, corners, hinges, cen)
        if not known and (t == 0 or t % coarse != 0):
            tests[0] += 1
            if not state_clear(geo, corners, cen):
                if t > 0:
                    return False
                certify = False
        k = _largest_free_span(geo, w, sp, corners, steps - t)
        if k > 0:
            tests[1] += k
            tests[2] += k
            if not certify and not _ends_ok(geo, lo, hi, a, b, t, t + k, steps, m0, corners, hinges, cen, qb,
                                            tests):
                return False
            t += k
            known = certify
            continue
        xb, yb = _point(a, b, t + 1, steps, qb)
        tests[1] += 1
        if not _step_ok(geo, w, lo, hi, x, y, qa, xb, yb, qb, m0, dk, corners, hinges, cen, qcur, True):
            return False
        t += 1
        known = False
    return True


@kernel
def _ends_ok(geo, lo, hi, a, b, first, last, steps, m0, corners, hinges, cen, q, tests):  # noqa: ANN001, ANN202
    """The sub-step ends strictly between ``first`` and ``last`` pass the state test."""
    for t in range(first + 1, last):
        x, y = _point(a, b, t, steps, q)
        tests[0] += 1
        if not _state_ok(geo, lo, hi, x, y, q, m0, corners, hinges, cen):
            return False
    return True


@kernel
def _substep_moves(sp, a, b, steps, n):  # noqa: ANN001, ANN202
    """One sub-step's move of the line a -> b: ``sp.turn[j]`` the turn of angle j (radians), ``sp.turn[n]`` the
    length of the linear move (each a hair larger, against rounding: they bound what :func:`_point` makes)."""
    grow = 1.0 + 1e-9
    for j in range(n):
        sp.turn[j] = math.radians(abs(b[2 + j] - a[2 + j]) / steps) * grow
    dx = b[0] - a[0]
    dy = b[1] - a[1]
    sp.turn[n] = math.sqrt(dx * dx + dy * dy) / steps * grow


@kernel
def _span_setup(geo, w, sp, x, y, q, m0, corners, hinges, cen):  # noqa: ANN001, ANN202
    """The bounds' data at the state (x, y, q), for :func:`_span_free` and for :func:`_step_ok` (``ready``).

    Column 0 of the angle tables, the corners, hinges and centres, and
    :func:`parent_bounds` (clearances ``w.lb``, ``w.wall``; ``w.rad[i, j]``,
    the largest distance from rotation centre ``j`` to a corner of module
    ``i``); ``sp.cgap[p, q]``, the centres' distance less two circumradii;
    and ``sp.sgap`` emptied (NaN: the separating-axis gaps are computed when
    asked).  (``sp.rb`` is the robot's, set once: :func:`_chain_reach`.)
    """
    n = geo.ip[I_N]
    _load(geo, q, 0)
    fk(geo, x, y, m0, corners, hinges)
    centres_of(corners, cen)
    parent_bounds(geo, w, corners, cen, hinges)
    rc = geo.fp[F_RCIRC]
    for p in range(n):
        for r in range(p + 2, n):
            ex = cen[p, 0] - cen[r, 0]
            ey = cen[p, 1] - cen[r, 1]
            sp.cgap[p, r] = math.sqrt(ex * ex + ey * ey) - 2.0 * rc
            sp.sgap[p, r] = np.nan


@kernel
def _chain_reach(geo, w, sp, m0, corners, hinges, cen, q):  # noqa: ANN001, ANN202
    """``sp.rb[i, j]`` (j >= 1): a distance from hinge ``j`` to module ``i``'s corners that no configuration
    exceeds: the distances along the chain from hinge to hinge, each fixed in one module, then the largest from
    hinge ``i`` to a corner of module ``i`` (``rad[i, i]``), all read at the angles ``q`` (any will do)."""
    n = geo.ip[I_N]
    _span_setup(geo, w, sp, 0.0, 0.0, q, m0, corners, hinges, cen)
    for i in range(1, n):
        along = 0.0
        for j in range(i, 0, -1):
            if j < i:
                ex = hinges[j + 1, 0] - hinges[j, 0]
                ey = hinges[j + 1, 1] - hinges[j, 1]
                along += math.sqrt(ex * ex + ey * ey)
            sp.rb[i, j] = along + w.rad[i, i]


@kernel
def _largest_free_span(geo, w, sp, corners, most):  # noqa: ANN001, ANN202
    """The most sub-steps (at most ``most``) from the set-up state that :func:`_span_free` shows free: 0, 1, ..."""
    if not _span_free(geo, w, sp, corners, 1):
        return 0
    if most == 1 or _span_free(geo, w, sp, corners, most):
        return most
    good, bad = 1, most
    while bad - good > 1:
        mid = (good + bad) // 2
        if _span_free(geo, w, sp, corners, mid):
            good = mid
        else:
            bad = mid
    return good


@kernel
def _span_free(geo, w, sp, corners, k):  # noqa: ANN001, ANN202
    """Whether the bounds show the next ``k`` sub-steps free in every phase, from the state :func:`_span_setup` set.

    :func:`_step_ok` runs each sub-step as the reference's phases (the
    linear move, then each changed hinge in chain order).  In phase ``j``
    of a sub-step, every point of module ``i >= j`` (and every apex point
    of its sweep, within ``r tan(d/2) <= r d`` of its corner) moves at most
    ``turn_j * R``, where ``R`` is the largest distance from rotation centre
    ``j`` to a corner of module ``i`` at the sub-step's start (the phases
    before ``j`` move centre ``j`` and module ``i`` together); the linear
    move shifts every point by its length.  ``R`` is ``rad[i, j]`` at the
    span's start, and after ``m`` sub-steps at most ``rad[i, j] + m * sum
    turn_h * rb[i, h]`` over the hinges ``j < h <= i`` (each turns module
    ``i``'s corners about hinge ``h`` by ``m turn_h``; ``rb``, from
    :func:`_chain_reach`, bounds their distance).  Summed over the span's sub-steps, every point of module
    ``i`` stays within ``rho_i`` of where it is at the start, and:

    * a module whose clearance from obstacles and walls exceeds its
      ``rho_i`` meets neither in any phase;
    * a pair ``p < q`` (not neighbours) moves relative to each other only by
      the hinges ``p < h <= q``, and in module p's frame every point of ``q``
      stays within ``rel`` (those hinges' terms of ``rho_q``) of ``q``'s
      square at the start: the pair cannot meet when its centres start more
      than two circumradii and ``rel`` apart, or its squares a separating-axis
      gap wider than ``rel`` (a lower bound on their distance).

    (:func:`_span_rho` sums them.)  These are the tests the phases make (a moving module's sweep against
    obstacles, walls and the fixed modules), so the phases pass every
    sub-step this passes.  False sends the caller to a shorter span.
    """
    n = geo.ip[I_N]
    thr = geo.fp[F_OBS_THR]
    wthr = geo.fp[F_WALL_THR]
    _span_rho(w, sp, k, n)
    for i in range(n):
        if w.lb[i] - w.rho[i] < thr or w.wall[i] - w.rho[i] < wthr:
            return False
    for u in range(2, n):
        rel = 0.0
        for p in range(u - 1, -1, -1):
            rel += sp.term[u, p + 1]
            if p > u - 2 or rel == 0.0 or sp.cgap[p, u] >= rel:
                continue
            g = sp.sgap[p, u]
            if g != g:  # not computed yet at this state
                g = -sat_penetration(corners[p], corners[u])
                sp.sgap[p, u] = g
            if g <= rel:
                return False
    return True


@kernel
def _span_rho(w, sp, k, n):  # noqa: ANN001, ANN202
    """``w.rho[i]``, how far any point of module ``i`` can travel in the next ``k`` sub-steps, and its terms per
    rotation centre ``j`` in ``sp.term[i, j]`` (see :func:`_span_free`)."""
    kk = 0.5 * k * (k - 1)
    lift = sp.turn[n] * k
    for i in range(n):
        grow = 0.0
        r = lift
        for j in range(i, -1, -1):
            term = sp.turn[j] * (k * w.rad[i, j] + kk * grow)
            sp.term[i, j] = term
            r += term
            if j >= 1:
                grow += sp.turn[j] * sp.rb[i, j]
        w.rho[i] = r
