"""OMPL's sampling planners on drina's problems, with drina's own collision checker.

The optional ``ompl`` package (OMPL 2.0's Python bindings, ``pip install
'drina[ompl]'``) is imported only inside the functions here, so drina works
without it.  How a drina problem becomes an OMPL problem:

State space
    ``RealVectorStateSpace`` of dimension ``2 + n``, in drina's own units:
    ``(x, y)`` of module 1's centre in map units, bounded by the map's extents;
    ``q1 .. qn`` in degrees.  ``q2 .. qn`` are bounded by the robot's joint
    ranges.  ``q1`` (the heading) is *unwrapped* over two turns, ``[-360,
    360]``: a motion is the straight line between two states, so a heading
    change is a real rotation that may cross +-180 degrees without a jump.
    Each segment's start heading is taken in ``[-180, 180)`` and its goal
    heading is the representative nearest to it (``start + wrap180(goal -
    start)``), so every motion that turns by the shorter way, or by up to half
    a turn more either way, can be represented.  The metric is OMPL's
    Euclidean one in these units (1 map unit ~ 1 degree); the optimising
    planners minimise that path length.

Validity
    The fast engine's own compiled tests, through
    :class:`~drina.world.compiled_checker.CompiledChecker` (joint ranges,
    walls and obstacles with the inflation, self-collision; the reference
    checker's verdicts).  A motion (the straight line between two states) is
    cut into equal sub-steps no larger than one lattice step in any
    coordinate (one ``resolution`` cell in x and y, one ``angle_step`` -- at
    most 90 degrees -- in every angle); every sub-step's end state and every
    sub-step (drina's swept-motion test) are tested in one compiled call, so
    an OMPL motion is checked exactly as strictly as one of drina's lattice
    steps.  Building the checker (its clearance field; loading the compiled
    code) is set-up, reported as ``prepare_s`` and outside the budget.  The
    final path is re-checked with the reference
    :class:`~drina.world.collision.CollisionChecker`.  (OMPL 2.0.1's Python
    motion validator cannot report a motion's last valid state: KPIECE1 and
    its kin keep only wholly valid motions.)

Goal
    Sampling planners cannot hit an exact lattice state, so the goal is an
    OMPL ``GoalState`` (the exact goal, which the planners sample) with the
    threshold ``min(resolution, angle_step)`` in the metric above: an accepted
    end state lies within one grid cell in x and y and within one angle step
    in every angle of the goal.  (A goal written in Python would be called
    from PRM*'s solution thread, which needs the GIL held by the solving
    thread; the C++ ``GoalState`` avoids that dead-lock.)

Stopping
    ``run=first`` (the default) stops every planner at its first exact
    solution (the objective's cost threshold is set to infinity, so RRT*,
    BIT* and PRM* accept the first path), so ``time`` is the time to solve,
    as for drina's engines.  ``run=budget`` lets the optimising planners use
    the whole budget, as OMPL's own benchmark does.  With ``simplify=1`` the
    found path is shortcut by OMPL's ``PathSimplifier`` in the time left.

Costs
    ``module_travel`` is computed with :mod:`drina.costs` on the final path
    interpolated at the sub-step resolution above (the same granularity as a
    drina plan's steps); ``module_travel_raw`` is that of the path before
    simplification.
"""

from __future__ import annotations

import math
import time
from functools import cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from drina.costs import module_travel, paper_g
from drina.problem import Problem
from drina.robot import wrap180
from drina.world.collision import CollisionChecker
from drina.world.compiled_checker import MAX_ANGLE_STEP, CompiledChecker

#: OMPL's PlannerStatus values, in the order OMPL numbers them (the ``status`` enum of its benchmark logs).
OMPL_STATUS = (
    "Unknown status",
    "Invalid start",
    "Invalid goal",
    "Unrecognized goal type",
    "Timeout",
    "Approximate solution",
    "Exact solution",
    "Crash",
    "Abort",
    "Infeasible",
)
STATUS_UNKNOWN, STATUS_INVALID_START, STATUS_INVALID_GOAL = 0, 1, 2
STATUS_TIMEOUT, STATUS_APPROXIMATE, STATUS_EXACT, STATUS_CRASH, STATUS_ABORT, STATUS_INFEASIBLE = 4, 5, 6, 7, 8, 9

#: Bounds of the unwrapped heading q1, degrees.
HEADING_BOUNDS = (-360.0, 360.0)


def ompl_version() -> str:
    """The installed ``ompl`` distribution's version, or ``""``."""
    from importlib import metadata

    try:
        return metadata.version("ompl")
    except metadata.PackageNotFoundError:
        return ""


class DrinaValidity:
    """drina's checks, counted, on states given as arrays ``(x, y, q1..qn)``.

    The planners' state and motion tests run the fast engine's compiled
    tests (:class:`~drina.world.compiled_checker.CompiledChecker`); the final
    path is re-checked with the reference :class:`CollisionChecker`.
    """

    def __init__(self, problem: Problem) -> None:
        self.problem = problem
        res, step = float(problem.world.resolution), min(float(problem.angle_step), MAX_ANGLE_STEP)
        self.compiled = CompiledChecker(problem.robot, problem.world, res, step)
        self.checker = CollisionChecker(problem.robot, problem.world)
        self.n = problem.robot.modules
        self.dim = 2 + self.n
        self.max_step = self.compiled.max_step
        start = np.array([problem.start.x, problem.start.y, *problem.start.q], dtype=float)
        self.compiled.motion_valid(start, start)  # load the compiled code now (numba's disk cache)
        self.compiled.state_valid(start)
        self.state_checks = 0
        self.motion_checks = 0
        #: The compiled checker's count of tests inside motions when the planners start (the warm-up's made some).
        self.tests_at_start = self.compiled.motion_tests.copy()
        self.errors: list[str] = []
        # the per-call path of OMPL's callbacks: the checker's input buffers and bound entry points
        self._coords = range(self.dim)
        self._state_in, self._motion_in = self.compiled.state_in, self.compiled.motion_in
        self._check_state, self._check_motion = self.compiled.check_state, self.compiled.check_motion

    def state_valid(self, v: NDArray[np.float64]) -> bool:
        self.state_checks += 1
        return self.compiled.state_valid(v)

    def indexed_state_valid(self, state: Any) -> bool:
        """:meth:`state_valid` of a state read by index (an OMPL state): copied into the checker's buffer, no allocation."""
        self.state_checks += 1
        row = self._state_in
        for i in self._coords:
            row[i] = state[i]
        return self._check_state()

    def indexed_motion_valid(self, s1: Any, s2: Any) -> bool:
        """:meth:`motion_valid` of two states read by index (OMPL states), as :meth:`indexed_state_valid`."""
        self.motion_checks += 1
        a, b = self._motion_in
        for i in self._coords:
            a[i] = s1[i]
            b[i] = s2[i]
        return self._check_motion()

    def substeps(self, a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
        """States from a to b (both included) on the straight line, no sub-step above one lattice step."""
        k = self.compiled.substeps(a, b)
        t = np.linspace(0.0, 1.0, k + 1)[:, None]
        return a[None, :] + t * (b - a)[None, :]

    def path_valid(self, pts: NDArray[np.float64], *, skip_first: bool = True) -> bool:
        """Whether the reference checker accepts the states ``pts`` (rows) and the steps between consecutive rows."""
        chk = self.checker
        tail = pts[1:] if skip_first else pts
        if not np.all(chk.states_valid(tail[:, 0], tail[:, 1], tail[:, 2:])):
            return False
        a, b = pts[:-1], pts[1:]
        if len(a) == 0:
            return True
        return bool(np.all(chk.steps_valid(a[:, 0], a[:, 1], a[:, 2:], b[:, 0], b[:, 1], b[:, 2:])))

    def motion_valid(self, a: NDArray[np.float64], b: NDArray[np.float64]) -> bool:
        """The motion a -> b cut into sub-steps of at most one lattice step, in one compiled call."""
        self.motion_checks += 1
        return self.compiled.motion_valid(a, b)

    def interpolate(self, states: NDArray[np.float64]) -> NDArray[np.float64]:
        """A path's waypoints (rows) densified to sub-steps; shape ``(T, 2+n)``."""
        if len(states) < 2:
            return states.copy()
        parts = [states[:1]]
        for a, b in zip(states[:-1], states[1:], strict=True):
            parts.append(self.substeps(a, b)[1:])
        return np.concatenate(parts, axis=0)


@cache
def _motion_validator_class() -> type:
    from ompl import base as ob

    class DrinaMotionValidator(ob.MotionValidator):
        """OMPL motion validator calling :meth:`DrinaValidity.motion_valid`."""

        def __init__(self, si: Any, validity: DrinaValidity) -> None:
            super().__init__(si)
            self.validity = validity
            self.check = validity.indexed_motion_valid

        def checkMotion(self, s1: Any, s2: Any, last_valid: Any = None) -> bool:  # noqa: N802 - OMPL's name
            try:
                return self.check(s1, s2)
            except Exception as exc:  # an exception must not cross into OMPL's C++
                self.validity.errors.append(f"motion check failed: {exc!r}")
                return False

    return DrinaMotionValidator


def _planner(og: Any, name: str, si: Any) -> Any:
    try:
        return getattr(og, name)(si)
    except AttributeError:
        raise ValueError(f"this OMPL build has no planner {name!r}") from None


def solve_with_ompl(
    problem: Problem,
    planner: str,
    *,
    time_limit: float,
    seed: int = 1,
    run: str = "first",
    simplify: bool = True,
    extension_range: float | None = None,
) -> dict[str, Any]:
    """Plan ``problem`` (every goal in order) with the OMPL planner ``planner``, on ``time_limit`` seconds in all.

    Returns a dict: ``status`` (``solved``, ``limit_reached``, ``approximate``
    or ``error``), ``ompl_status`` (index into :data:`OMPL_STATUS`),
    ``solve_s``, ``simplify_s``, ``time_s`` (their sum), the path's costs
    (``module_travel``, ``module_travel_raw``, ``paper_g``,
    ``solution_length``, ``path_states``), ``graph_states``, ``state_checks``,
    ``motion_checks``, ``checks_per_s`` (both counts over ``solve_s``),
    ``motion_state_tests`` and ``motion_step_tests`` (the sub-step end states
    and sub-steps tested inside the motion checks), ``tests_per_s``
    (``state_checks`` and both over ``solve_s``), ``prepare_s``, ``verified``
    and ``message``.  ``states`` holds the
    interpolated path (rows ``x, y, q1..qn``) when solved.
    """
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    ou.RNG.setSeed(int(seed))
    t_prep = time.perf_counter()
    validity = DrinaValidity(problem)  # the compiled geometry and loaded kernels: set-up, outside the budget
    prepare_s = time.perf_counter() - t_prep
    t_start = time.perf_counter()
    dim = validity.dim
    si, space, motion_validator, is_valid = _space_information(ob, problem, validity)
    threshold = min(float(problem.world.resolution), float(problem.angle_step))

    out: dict[str, Any] = {
        "status": "solved", "ompl_status": STATUS_EXACT, "solve_s": 0.0, "simplify_s": 0.0, "graph_states": 0,
        "prepare_s": round(prepare_s, 6),
        "message": "",
    }
    raw_paths: list[NDArray[np.float64]] = []
    final_paths: list[NDArray[np.float64]] = []
    start = np.array([problem.start.x, problem.start.y, *problem.start.q], dtype=float)
    keep_alive: list[Any] = [si, space, motion_validator, is_valid]
    for i, goal_pose in enumerate(problem.goals):
        left = time_limit - (time.perf_counter() - t_start)
        if left <= 0:
            out.update(status="limit_reached", ompl_status=STATUS_TIMEOUT, message=f"goal {i + 1}: time limit reached")
            break
        s0 = start.copy()
        s0[2] = wrap180(s0[2])
        g = np.array([goal_pose.x, goal_pose.y, *goal_pose.q], dtype=float)
        g[2] = s0[2] + wrap180(g[2] - s0[2])
        st, gs = si.allocState(), si.allocState()
        for k in range(dim):
            st[k] = float(s0[k])
            gs[k] = float(g[k])
        pdef = ob.ProblemDefinition(si)
        pdef.setStartAndGoalStates(st, gs, threshold)
        objective = ob.PathLengthOptimizationObjective(si)
        if run == "first":
            objective.setCostThreshold(ob.Cost(math.inf))
        pdef.setOptimizationObjective(objective)
        planner_obj = _planner(og, planner, si)
        if extension_range is not None and hasattr(planner_obj, "setRange"):
            planner_obj.setRange(float(extension_range))
        planner_obj.setProblemDefinition(pdef)
        planner_obj.setup()
        keep_alive += [pdef, objective, planner_obj, st, gs]
        t0 = time.perf_counter()
        status = planner_obj.solve(float(left))
        out["solve_s"] += time.perf_counter() - t0
        pd = ob.PlannerData(si)
        planner_obj.getPlannerData(pd)
        out["graph_states"] += int(pd.numVertices())
        code = _status_code(ob, status)
        if code != STATUS_EXACT or not pdef.hasExactSolution():
            out["ompl_status"] = code if code != STATUS_EXACT else STATUS_APPROXIMATE
            out["status"] = {STATUS_TIMEOUT: "limit_reached", STATUS_APPROXIMATE: "approximate"}.get(out["ompl_status"], "error")
            what = OMPL_STATUS[out["ompl_status"]]
            out["message"] = f"goal {i + 1}: {what}" if len(problem.goals) > 1 else what
            break
        path = pdef.getSolutionPath()
        raw = _path_array(path, dim)
        raw_paths.append(raw)
        if simplify:
            left = time_limit - (time.perf_counter() - t_start)
            if left > 0:
                t1 = time.perf_counter()
                og.PathSimplifier(si).simplify(path, float(left))
                out["simplify_s"] += time.perf_counter() - t1
        final = _path_array(path, dim)
        # continue the unwrapped heading across segments
        offset = start[2] - final[0, 2]
        final[:, 2] += offset
        raw[:, 2] += offset
        final_paths.append(final)
        start = final[-1].copy()
    out["time_s"] = out["solve_s"] + out["simplify_s"]
    out["state_checks"] = validity.state_checks
    out["motion_checks"] = validity.motion_checks
    checks = validity.state_checks + validity.motion_checks
    out["checks_per_s"] = round(checks / out["solve_s"], 1) if out["solve_s"] > 0 else None
    done = validity.compiled.motion_tests - validity.tests_at_start
    sub_states, sub_steps = int(done[0]), int(done[1])
    out["motion_state_tests"], out["motion_step_tests"] = sub_states, sub_steps
    tests = validity.state_checks + sub_states + sub_steps
    out["tests_per_s"] = round(tests / out["solve_s"], 1) if out["solve_s"] > 0 else None
    if validity.errors:
        out["message"] = (out["message"] + "; " if out["message"] else "") + validity.errors[0]
    del keep_alive
    if out["status"] != "solved":
        return out
    out.update(_path_figures(validity, problem, final_paths, raw_paths, threshold))
    return out


def _space_information(ob: Any, problem: Problem, validity: DrinaValidity) -> tuple[Any, Any, Any, Any]:
    """OMPL's state space (x, y, q1..qn within the map and the joint ranges) with drina's compiled checks as its
    validity checker and motion validator: (space information, space, motion validator, state callback)."""
    robot = problem.robot
    dim = validity.dim
    space = ob.RealVectorStateSpace(dim)
    bounds = ob.RealVectorBounds(dim)
    lows = [0.0, 0.0, HEADING_BOUNDS[0]] + [lo for lo, _ in robot.joint_limits]
    highs = [problem.world.width, problem.world.height, HEADING_BOUNDS[1]] + [hi for _, hi in robot.joint_limits]
    for i, (lo, hi) in enumerate(zip(lows, highs, strict=True)):
        bounds.setLow(i, float(lo))
        bounds.setHigh(i, float(hi))
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    check_state = validity.indexed_state_valid

    def is_valid(state: Any) -> bool:
        try:
            return check_state(state)
        except Exception as exc:  # never let an exception cross into OMPL's C++
            validity.errors.append(f"state check failed: {exc!r}")
            return False

    si.setStateValidityChecker(is_valid)
    motion_validator = _motion_validator_class()(si, validity)
    si.setMotionValidator(motion_validator)
    si.setup()
    return si, space, motion_validator, is_valid


def _path_figures(validity: DrinaValidity, problem: Problem, final_paths: list[NDArray[np.float64]],
                  raw_paths: list[NDArray[np.float64]], threshold: float) -> dict[str, Any]:
    """A solved mission's costs, sizes and verdict, from its paths after and before simplification."""
    robot = problem.robot
    dense = _join([validity.interpolate(p) for p in final_paths])
    dense_raw = _join([validity.interpolate(p) for p in raw_paths])
    xs, ys, qs = dense[:, 0], dense[:, 1], dense[:, 2:]
    waypoints = _join(final_paths)
    return {
        "module_travel": module_travel(robot, xs, ys, qs),
        "module_travel_raw": module_travel(robot, dense_raw[:, 0], dense_raw[:, 1], dense_raw[:, 2:]),
        "paper_g": paper_g(robot, xs, ys, qs),
        "solution_length": float(np.linalg.norm(np.diff(waypoints, axis=0), axis=1).sum()) if len(waypoints) > 1
        else 0.0,
        "path_states": int(len(dense)),
        "verified": _verify(validity, dense, problem, threshold),
        "states": dense,
    }


def _status_code(ob: Any, status: Any) -> int:
    names = ("UNKNOWN", "INVALID_START", "INVALID_GOAL", "UNRECOGNIZED_GOAL_TYPE", "TIMEOUT", "APPROXIMATE_SOLUTION",
             "EXACT_SOLUTION", "CRASH", "ABORT", "INFEASIBLE")
    for code, name in enumerate(names):
        if status == getattr(ob.PlannerStatus, name):
            return code
    return STATUS_UNKNOWN


def _path_array(path: Any, dim: int) -> NDArray[np.float64]:
    return np.array([[s[i] for i in range(dim)] for s in path.getStates()], dtype=float)


def _join(paths: list[NDArray[np.float64]]) -> NDArray[np.float64]:
    if not paths:
        return np.zeros((0, 0))
    return np.concatenate([paths[0]] + [p[1:] for p in paths[1:]], axis=0)


def _verify(validity: DrinaValidity, dense: NDArray[np.float64], problem: Problem, threshold: float) -> bool:
    """Re-check the final path with drina's reference checks, and its ends against the start and goal."""
    s = problem.start
    start = np.array([s.x, s.y, *s.q])
    d0 = dense[0] - start
    d0[2] = wrap180(d0[2])
    g = problem.goals[-1]
    d1 = dense[-1] - np.array([g.x, g.y, *g.q])
    d1[2] = wrap180(d1[2])
    ends_ok = bool(np.linalg.norm(d0) < 1e-6 and np.linalg.norm(d1) <= threshold + 1e-9)
    return ends_ok and validity.path_valid(dense, skip_first=False)
