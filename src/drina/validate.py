"""An independent validity check of a plan file against its scenario.

It shares no geometry code with the planners: module squares are rebuilt from
``(x, y, q)`` with complex numbers, compared with the squares the plan file
lists, and tested with shapely against the *raw* map.  Steps are checked by
dense sampling of the documented step execution model (translate, then turn
the changed hinges one by one in chain order; see
:mod:`drina.world.collision`), at most ``sample_mm`` apart for any corner.

``validate_plan`` returns a list of problems; an empty list means valid.
"""

from __future__ import annotations

import cmath
import math
from typing import Any

import numpy as np
import shapely
from shapely.geometry import Polygon

from drina.plan import Plan
from drina.problem import Problem

TOL = 1e-5


def squares_of(modules: int, side: float, hinges: list[str], x: float, y: float, q: list[float]) -> list[list[complex]]:
    """Module squares (4 complex corners each, counter-clockwise) by an independent construction.

    Walk the chain: module 1 is the square of side ``side`` centred at
    ``(x, y)`` turned by q1; each next module hangs from the corner that the
    link type names, turned by its relative angle.
    """
    heading = math.radians(q[0])
    d = cmath.exp(1j * heading)
    centre = complex(x, y)
    if modules > 1 and hinges[0] == "diagonal":  # module 1's centre halves its diagonal link
        corner = centre - side / math.sqrt(2) * d
    else:
        corner = centre - side / 2 * (d + d * 1j)
    out = []
    for i in range(modules):
        kind = hinges[i] if i < modules - 1 else "adjacent"
        if kind == "diagonal":
            a = corner
            c = corner + side * math.sqrt(2) * d
            sq = [a, a + side * d * cmath.exp(-1j * math.pi / 4), c, a + side * d * cmath.exp(1j * math.pi / 4)]
            nxt = c
        else:
            sq = [corner, corner + side * d, corner + side * d + side * d * 1j, corner + side * d * 1j]
            nxt = corner + side * d
        out.append(sq)
        if i + 1 < modules:
            d = d * cmath.exp(1j * math.radians(q[i + 1]))
            corner = nxt
    return out


def _poly(sq: list[complex]) -> Polygon:
    return Polygon([(c.real, c.imag) for c in sq])


def _shrunk(sq: list[complex], by: float) -> Polygon:
    """The square moved inwards by ``by`` on every side (scaled about its centre).

    Overlap is tested as "the shrunk squares intersect", with GEOS's robust
    predicates: polygon overlay (``intersection().area``) is not robust for
    squares that share an edge up to rounding, and can return a whole square.
    """
    c = sum(sq) / 4
    side = abs(sq[1] - sq[0])
    f = max(0.0, 1.0 - 2.0 * by / side)
    return Polygon([((c + (v - c) * f).real, (c + (v - c) * f).imag) for v in sq])


def _angles_equal(a: float, b: float, tol: float = 1e-6) -> bool:
    return abs((a - b + 180.0) % 360.0 - 180.0) <= tol


def _ends_problems(data: dict[str, Any], problem: Problem, states: list[dict[str, Any]], solved: bool) -> list[str]:
    """What is wrong with the plan's start, goals and segments."""
    errors: list[str] = []
    st = problem.start
    s0 = states[0]
    if abs(s0["x"] - st.x) > 1e-6 or abs(s0["y"] - st.y) > 1e-6 or not all(
        _angles_equal(a, b) for a, b in zip(s0["q"], st.q)
    ):
        errors.append("the first state is not the scenario's start")
    segs = data.get("segments", [])
    if solved and len(segs) != len(problem.goals):
        errors.append(f"{len(segs)} segments for {len(problem.goals)} goals")
    if not solved and len(segs) >= len(problem.goals):
        errors.append(f"a plan that is not solved has {len(segs)} segments for {len(problem.goals)} goals")
    for i, (seg, goal) in enumerate(zip(segs, problem.goals)):
        last = seg["last_state"]
        if not (0 <= last < len(states)):
            errors.append(f"segment {i}: last_state {last} is out of range")
            continue
        g = states[last]
        if abs(g["x"] - goal.x) > 1e-6 or abs(g["y"] - goal.y) > 1e-6 or not all(
            _angles_equal(a, b) for a, b in zip(g["q"], goal.q)
        ):
            errors.append(f"segment {i}: state {last} is not goal {i}")
        if i > 0 and seg["first_state"] != segs[i - 1]["last_state"]:
            errors.append(f"segment {i}: first_state is not the previous segment's last_state")
    if segs and (segs[0]["first_state"] != 0 or segs[-1]["last_state"] != len(states) - 1):
        errors.append("the segments do not span the states from first to last")

    return errors


def _cost_problems(data: dict[str, Any], states: list[dict[str, Any]], side: float) -> list[str]:
    """What is wrong with the plan's reported costs, recomputed from the listed squares and the states."""
    errors: list[str] = []
    centres = np.array([[np.mean(np.asarray(m), axis=0) for m in s["modules"]] for s in states])
    travel = float(np.linalg.norm(np.diff(centres, axis=0), axis=-1).sum()) if len(states) > 1 else 0.0
    pg = 0.0
    for a, b in zip(states, states[1:]):
        dq = [(qb - qa + 180.0) % 360.0 - 180.0 if j == 0 else qb - qa for j, (qa, qb) in enumerate(zip(a["q"], b["q"]))]
        pg += abs(b["x"] - a["x"]) + abs(b["y"] - a["y"]) + side * sum(abs(math.radians(v)) for v in dq)
    cost = data.get("cost", {})
    if abs(cost.get("module_travel", math.nan) - travel) > 1e-4 * max(1.0, travel):
        errors.append(f"reported module_travel {cost.get('module_travel')} != recomputed {travel:.6f}")
    if abs(cost.get("paper_g", math.nan) - pg) > 1e-4 * max(1.0, pg):
        errors.append(f"reported paper_g {cost.get('paper_g')} != recomputed {pg:.6f}")
    return errors


def validate_plan(plan: Plan | dict[str, Any], problem: Problem, *, sample_mm: float = 0.5) -> list[str]:
    """Everything wrong with a plan, or ``[]``.

    A solved plan must go from the start through every goal.  A plan that is
    not solved (a mission stopped by a limit keeps the legs it solved) is held
    to the same rules for the states it has: from the start, through the
    goals its segments reach, each leg complete, fewer legs than goals; one
    without states has nothing wrong.

    A scenario that sets ``planner.snap: true`` is checked with its poses snapped (:func:`drina.snap.snapped`).
    """
    data = plan.to_dict() if isinstance(plan, Plan) else plan
    if problem.options.get("snap") is True:
        from drina.snap import snapped

        problem = snapped(problem)[0]
    errors: list[str] = []
    solved = data.get("status") == "solved"
    states = data["states"]
    if not states:
        return ["a solved plan has no states"] if solved else []
    rob = data["robot"]
    n, side = int(rob["modules"]), float(rob["side"])
    hinges = list(rob.get("hinges") or problem.robot.hinges)
    world = problem.world
    res, step = world.resolution, problem.angle_step
    infl = world.inflation
    obstacles = shapely.union_all(list(world.obstacles)) if world.obstacles else None
    # the sampled steps test against the raw obstacles through a tree of their own (same answer as the union's)
    tree = shapely.STRtree(list(world.obstacles)) if world.obstacles else None

    def state_problems(k: int, sqs: list[list[complex]]) -> list[str]:
        found = []
        polys = [_poly(s) for s in sqs]
        cores = [_shrunk(s, TOL) for s in sqs]
        for i, p in enumerate(polys):
            xs, ys = p.exterior.coords.xy
            if min(xs) < infl - TOL or min(ys) < infl - TOL or max(xs) > world.width - infl + TOL or \
                    max(ys) > world.height - infl + TOL:
                found.append(f"state {k}: module {i + 1} leaves the map's inflated boundary")
            if obstacles is not None and (p.distance(obstacles) < infl - TOL or cores[i].intersects(obstacles)):
                found.append(f"state {k}: module {i + 1} is {p.distance(obstacles):.4f} from an obstacle (< {infl})")
        for i in range(n):
            for j in range(i + 1, n):
                if cores[i].intersects(cores[j]):
                    found.append(f"state {k}: modules {i + 1} and {j + 1} overlap")
        return found

    prev = None
    for k, s in enumerate(states):
        sqs = squares_of(n, side, hinges, s["x"], s["y"], s["q"])
        listed = s.get("modules")
        if listed is None or len(listed) != n:
            errors.append(f"state {k}: 'modules' does not list {n} squares")
        else:
            for i, (mine, theirs) in enumerate(zip(sqs, listed, strict=True)):
                if len(theirs) != 4 or max(abs(c - complex(*t)) for c, t in zip(mine, theirs, strict=True)) > 1e-4:
                    errors.append(f"state {k}: module {i + 1}'s listed corners do not match its (x, y, q)")
                    break
            for i in range(n - 1):
                a = [complex(*t) for t in listed[i]]
                b = [complex(*t) for t in listed[i + 1]]
                if min(abs(u - v) for u in a for v in b) > 1e-4:
                    errors.append(f"state {k}: modules {i + 1} and {i + 2} share no hinge corner")
        for lo_hi, v, j in zip(problem.robot.joint_limits, s["q"][1:], range(2, n + 1), strict=True):
            if not (lo_hi[0] - 1e-6 <= v <= lo_hi[1] + 1e-6):
                errors.append(f"state {k}: q{j} = {v} is outside its joint range {list(lo_hi)}")
        errors.extend(state_problems(k, sqs))
        if prev is not None:
            dx, dy = s["x"] - prev["x"], s["y"] - prev["y"]
            dq = [(b - a + 180.0) % 360.0 - 180.0 if j == 0 else b - a for j, (a, b) in enumerate(zip(prev["q"], s["q"]))]
            if abs(dx) > res + 1e-6 or abs(dy) > res + 1e-6:
                errors.append(f"step {k - 1}->{k}: moves ({dx:g}, {dy:g}), more than one grid step")
            if any(abs(v) > step + 1e-6 for v in dq):
                errors.append(f"step {k - 1}->{k}: a hinge turns by more than the angle step {step:g}")
            if abs(dx) + abs(dy) < 1e-9 and all(abs(v) < 1e-9 for v in dq):
                errors.append(f"step {k - 1}->{k}: the robot does not move")
            errors.extend(_step_problems(k, prev, s, dq, n, side, hinges, world, tree, sample_mm / 10.0))
        prev = s
        if len(errors) > 20:
            errors.append("... (stopped after 20 problems)")
            return errors

    errors.extend(_ends_problems(data, problem, states, solved))
    errors.extend(_cost_problems(data, states, side))
    return errors


def squares_many(modules: int, side: float, hinges: list[str], x: np.ndarray, y: np.ndarray,
                 q: np.ndarray) -> np.ndarray:
    """:func:`squares_of` for many states at once: complex corners of shape ``(T, n, 4)``."""
    d = np.exp(1j * np.radians(q[:, 0]))
    centre = x + 1j * y
    if modules > 1 and hinges[0] == "diagonal":
        corner = centre - side / math.sqrt(2) * d
    else:
        corner = centre - side / 2 * (d + d * 1j)
    out = np.zeros((len(x), modules, 4), dtype=complex)
    for i in range(modules):
        kind = hinges[i] if i < modules - 1 else "adjacent"
        if kind == "diagonal":
            c = corner + side * math.sqrt(2) * d
            out[:, i] = np.stack([corner, corner + side * d * cmath.exp(-1j * math.pi / 4), c,
                                  corner + side * d * cmath.exp(1j * math.pi / 4)], axis=-1)
            nxt = c
        else:
            out[:, i] = np.stack([corner, corner + side * d, corner + side * d + side * d * 1j, corner + side * d * 1j],
                                 axis=-1)
            nxt = corner + side * d
        if i + 1 < modules:
            d = d * np.exp(1j * np.radians(q[:, i + 1]))
            corner = nxt
    return out


def _samples_problem(sq: np.ndarray, world: Any, obstacles: Any) -> str | None:
    """The first problem among sampled states' squares ``sq`` (``(T, n, 4)`` complex), or None."""
    infl = world.inflation
    xs, ys = sq.real, sq.imag
    out = (xs.min(axis=2) < infl - TOL) | (ys.min(axis=2) < infl - TOL) | \
        (xs.max(axis=2) > world.width - infl + TOL) | (ys.max(axis=2) > world.height - infl + TOL)
    if out.any():
        t, i = np.argwhere(out)[0]
        return f"module {i + 1} leaves the map's inflated boundary"
    pts = np.stack([xs, ys], axis=-1)
    polys = shapely.polygons(pts)
    c = sq.mean(axis=2, keepdims=True)
    f = np.maximum(0.0, 1.0 - 2.0 * TOL / np.abs(sq[..., 1:2] - sq[..., 0:1]))
    core = c + (sq - c) * f
    cores = shapely.polygons(np.stack([core.real, core.imag], axis=-1))
    if obstacles is not None and _hulls_near(pts, core, obstacles, infl):
        flat = polys.ravel()
        near, _ = obstacles.query(flat, predicate="dwithin", distance=infl - TOL)
        hit, _ = obstacles.query(cores.ravel(), predicate="intersects")
        bad = np.concatenate([near, hit])
        if len(bad):
            t, i = np.unravel_index(int(bad.min()), polys.shape)
            d = min(flat[int(bad.min())].distance(g) for g in obstacles.geometries)
            return f"module {i + 1} is {d:.4f} from an obstacle (< {infl})"
    n = sq.shape[1]
    pi, pj = np.triu_indices(n, 1)
    overlap = shapely.intersects(cores[:, pi], cores[:, pj])
    if overlap.any():
        _, p = np.argwhere(overlap)[0]
        return f"modules {pi[p] + 1} and {pj[p] + 1} overlap"
    return None


def _hulls_near(pts: np.ndarray, core: np.ndarray, obstacles: Any, infl: float) -> bool:
    """Whether the convex hull of all samples of some module comes near an obstacle (else every sample is clear)."""
    n = pts.shape[1]
    hulls = shapely.convex_hull(shapely.multipoints(pts.transpose(1, 0, 2, 3).reshape(n, -1, 2)))
    near, _ = obstacles.query(hulls, predicate="dwithin", distance=max(infl - TOL, 0.0))
    if len(near):
        return True
    core_pts = np.stack([core.real, core.imag], axis=-1).transpose(1, 0, 2, 3).reshape(n, -1, 2)
    hit, _ = obstacles.query(shapely.convex_hull(shapely.multipoints(core_pts)), predicate="intersects")
    return bool(len(hit))


def _step_problems(k, a, b, dq, n, side, hinges, world, obstacles, sample) -> list[str]:  # noqa: ANN001
    """Sample the step a -> b under the execution model; report the first bad sample."""
    reach = side * (n + 1) * 1.5  # a generous bound on any corner's distance to a hinge
    phases = []
    dx, dy = b["x"] - a["x"], b["y"] - a["y"]
    if abs(dx) + abs(dy) > 0:
        m = max(1, math.ceil(math.hypot(dx, dy) / sample))
        phases.append(("move", m))
    for j in range(n):
        if abs(dq[j]) > 0:
            m = max(1, math.ceil(abs(math.radians(dq[j])) * reach / sample))
            phases.append((j, m))
    q = np.array(a["q"], dtype=float)
    x, y = float(a["x"]), float(a["y"])
    for what, m in phases:
        f = np.arange(1, m) / m
        if len(f):
            if what == "move":
                xs, ys, qs = x + dx * f, y + dy * f, np.repeat(q[None, :], len(f), axis=0)
            else:
                xs, ys = np.full(len(f), x), np.full(len(f), y)
                qs = np.repeat(q[None, :], len(f), axis=0)
                qs[:, what] = q[what] + dq[what] * f
            bad = _samples_problem(squares_many(n, side, hinges, xs, ys, qs), world, obstacles)
            if bad:
                where = "its linear move" if what == "move" else f"the turn of hinge q{what + 1}"
                return [f"step {k - 1}->{k}: collision during {where}: {bad}"]
        if what == "move":
            x, y = float(b["x"]), float(b["y"])
        else:
            q[what] = q[what] + dq[what]
    return []
