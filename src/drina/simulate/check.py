"""The independent check of a simulated run: its driven states against the true map, and against the moving
obstacles at the times they were driven.

1. :func:`drina.validate.validate_plan` against the scenario's map with its
   unknown obstacles added (the true map): every state and every step,
   sampled, with shapely, sharing no geometry code with the planner or the
   drive loop.  A run that stopped between two goals is checked with its
   last state as one more goal (the driven states are all real).
2. For each moving obstacle, every state at every moment it stood there
   (``stats.times``: arrival and departure) and every step, sampled under
   validate's execution model (translate, then turn the hinges in chain
   order) with the step's time shared among its phases by their length, at
   most ``sample_mm`` apart for any corner and for the obstacle: each
   sample's module squares must keep the inflation from the obstacle at that
   sample's time.  (The drive loop's own test holds for any timing inside a
   step; this one checks one such timing, independently.)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import shapely

from drina.plan import Plan
from drina.problem import Pose, Problem
from drina.simulate.obstacles import MovingObstacle
from drina.simulate.sensing import true_map
from drina.validate import TOL, squares_many, validate_plan

#: The most samples of one step or one wait.
MAX_SAMPLES = 2000


def run_problems(plan: Plan | dict[str, Any], problem: Problem, *, sample_mm: float = 0.5) -> list[str]:
    """Everything wrong with the driven states of a run of ``problem`` on the true map, or ``[]``."""
    data = plan.to_dict() if isinstance(plan, Plan) else plan
    states = data["states"]
    if not states:
        return []
    truth = problem.with_settings(world=true_map(problem))
    segs = list(data.get("segments", []))
    reached = len(segs)
    end = segs[-1]["last_state"] if segs else 0
    if len(states) - 1 > end:  # driven past the last goal reached: that last state is one more goal
        last = states[-1]
        goals = tuple(truth.goals[:reached]) + (Pose(last["x"], last["y"], tuple(last["q"])),)
        truth = truth.with_settings(goals=goals)
        segs.append({"goal": reached, "first_state": end, "last_state": len(states) - 1})
        data = {**data, "status": "solved", "segments": segs}
    elif data.get("status") != "solved" and reached:
        truth = truth.with_settings(goals=tuple(truth.goals[:reached]))
        data = {**data, "status": "solved"}
    errors = validate_plan(data, truth, sample_mm=sample_mm)
    s = problem.surroundings
    if s is not None and s.moving:
        times = data.get("stats", {}).get("times")
        if not isinstance(times, list) or len(times) != len(states):
            errors.append("stats.times does not give each state's arrival and departure")
        else:
            errors += moving_problems(data, problem, times, sample_mm)
    return errors


def _phases(a: dict, b: dict, n: int, reach: float) -> list[tuple[str | int, float]]:
    """The step's phases under validate's execution model, each with its length (cm of corner travel)."""
    dq = [(qb - qa + 180.0) % 360.0 - 180.0 if j == 0 else qb - qa for j, (qa, qb) in enumerate(zip(a["q"], b["q"]))]
    out: list[tuple[str | int, float]] = []
    move = math.hypot(b["x"] - a["x"], b["y"] - a["y"])
    if move > 0:
        out.append(("move", move))
    out += [(j, abs(math.radians(dq[j])) * reach) for j in range(n) if dq[j] != 0]
    return out


def _step_samples(a: dict, b: dict, n: int, reach: float, m: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``m + 1`` configurations along the step and their fractions of the step's time (0 to 1)."""
    phases = _phases(a, b, n, reach)
    total = sum(length for _, length in phases) or 1.0
    f = np.linspace(0.0, 1.0, m + 1)
    x = np.full(m + 1, float(a["x"]))
    y = np.full(m + 1, float(a["y"]))
    q = np.repeat(np.asarray(a["q"], dtype=float)[None, :], m + 1, axis=0)
    dq = [(qb - qa + 180.0) % 360.0 - 180.0 if j == 0 else qb - qa for j, (qa, qb) in enumerate(zip(a["q"], b["q"]))]
    done = 0.0
    for what, length in phases:
        share = np.clip((f * total - done) / length, 0.0, 1.0)
        if what == "move":
            x += (b["x"] - a["x"]) * share
            y += (b["y"] - a["y"]) * share
        else:
            q[:, what] += dq[what] * share
        done += length
    return x, y, q, f


def moving_problems(data: dict, problem: Problem, times: list, sample_mm: float = 0.5) -> list[str]:
    """The moments a moving obstacle comes within the inflation of the robot, as driven."""
    s = problem.surroundings
    rob = data["robot"]
    n, side = int(rob["modules"]), float(rob["side"])
    hinges = list(rob.get("hinges") or problem.robot.hinges)
    reach = side * (n + 1) * 1.5
    states = data["states"]
    infl = problem.world.inflation
    gap = sample_mm / 10.0
    errors = []
    for k, ob in enumerate(s.moving if s is not None else ()):
        speed = _top_speed(ob)
        for i, st in enumerate(states):
            arrive, leave = float(times[i][0]), float(times[i][1])
            if leave > arrive:  # standing still
                m = min(MAX_SAMPLES, max(1, math.ceil(speed * (leave - arrive) / gap)))
                ts = np.linspace(arrive, leave, m + 1)
                bad = _samples_hit(squares_many(n, side, hinges, np.full(m + 1, st["x"]), np.full(m + 1, st["y"]),
                                                np.repeat(np.asarray(st["q"], dtype=float)[None], m + 1, axis=0)),
                                   ob, ts, infl)
                if bad is not None:
                    errors.append(f"state {i}: map.moving_obstacles[{k}] comes within the inflation of the standing "
                                  f"robot at t = {bad:.3f} s")
            if i + 1 < len(states):
                t0, t1 = leave, float(times[i + 1][0])
                length = sum(v for _, v in _phases(st, states[i + 1], n, reach))
                m = min(MAX_SAMPLES, max(1, math.ceil(max(length, speed * (t1 - t0)) / gap)))
                x, y, q, f = _step_samples(st, states[i + 1], n, reach, m)
                bad = _samples_hit(squares_many(n, side, hinges, x, y, q), ob, t0 + f * (t1 - t0), infl)
                if bad is not None:
                    errors.append(f"step {i}->{i + 1}: map.moving_obstacles[{k}] comes within the inflation of the "
                                  f"robot at t = {bad:.3f} s")
            if len(errors) > 20:
                return errors + ["... (stopped after 20 problems)"]
    return errors


def _top_speed(ob: MovingObstacle) -> float:
    if ob.velocity is not None:
        return math.hypot(*ob.velocity)
    p = np.asarray(ob.path, dtype=float)
    if len(p) < 2:
        return 0.0
    return float(np.max(np.hypot(np.diff(p[:, 0]), np.diff(p[:, 1])) / np.diff(p[:, 2])))


def _samples_hit(sq: np.ndarray, ob: MovingObstacle, ts: np.ndarray, infl: float) -> float | None:
    """The first time ``ts[i]`` at which the squares ``sq[i]`` (``(m, n, 4)`` complex) are within the inflation of
    the obstacle (or overlap it), or None."""
    polys = shapely.polygons(np.stack([sq.real, sq.imag], axis=-1))  # (m, n)
    # a coarse look first: the obstacle's places against all the samples' squares
    hull = shapely.convex_hull(shapely.union_all(polys.ravel()))
    if shapely.distance(hull, ob.sweep(float(ts[0]), float(ts[-1]))) >= infl + TOL:
        return None
    obs = np.asarray([ob.at(float(t)) for t in ts], dtype=object)
    d = shapely.distance(polys, obs[:, None])
    cores = shapely.buffer(polys, -TOL)
    hit = (d < infl - TOL) | shapely.intersects(cores, obs[:, None])
    rows = np.flatnonzero(hit.any(axis=1))
    return float(ts[rows[0]]) if len(rows) else None
