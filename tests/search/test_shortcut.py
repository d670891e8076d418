"""Shortcutting: direct lattice paths are paper moves, a shortcut path is cheaper, valid and ends where it did."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import box

import drina
from drina.problem import Limits, Pose, Problem
from drina.robot import Robot
from drina.search.fast import COSTS, FastEngine
from drina.search.lattice import Lattice
from drina.search.shortcut import _direct, _partial, shortcut
from drina.validate import validate_plan
from drina.world.fast_geometry import build_geo, make_work
from drina.world.map import Map
from tests.world.kernels import FastChecker


def _moves_ok(path: np.ndarray, T: int, diagonal: bool = False) -> bool:
    """Every step is one move of the paper's set (or, with ``diagonal``, of the diagonal set)."""
    d = np.diff(path, axis=0)
    d[:, 2] = (d[:, 2] + T // 2) % T - T // 2
    lin = np.abs(d[:, :2]).max(axis=1) if diagonal else np.abs(d[:, :2]).sum(axis=1)
    return bool((lin <= 1).all() and (np.abs(d[:, 2:]) <= 1).all() and (np.abs(d).sum(axis=1) > 0).all())


@settings(max_examples=300, deadline=None)
@given(st.integers(2, 6), st.data(), st.booleans())
def test_the_direct_path_is_made_of_paper_moves_and_reaches_its_end(n: int, data: st.DataObject,
                                                                    diagonal: bool) -> None:
    T = 72
    a = np.array([data.draw(st.integers(0, 50)), data.draw(st.integers(0, 50)), data.draw(st.integers(0, T - 1)),
                  *[data.draw(st.integers(-18, 18)) for _ in range(n - 1)]], dtype=np.int64)
    b = np.array([a[0] + data.draw(st.integers(-15, 15)), a[1] + data.draw(st.integers(-15, 15)),
                  data.draw(st.integers(0, T - 1)), *[data.draw(st.integers(-18, 18)) for _ in range(n - 1)]],
                 dtype=np.int64)
    out = np.zeros((200, n + 2), dtype=np.int64)
    S = _direct(a, b, T, out, diagonal)
    dk1 = (b[2] - a[2] + T // 2) % T - T // 2
    lin = max(abs(b[0] - a[0]), abs(b[1] - a[1])) if diagonal else abs(b[0] - a[0]) + abs(b[1] - a[1])
    assert S == max(lin, abs(dk1), *np.abs(b[3:] - a[3:]))
    path = out[: S + 1]
    assert (path[0] == a).all() and (path[-1] == b).all()
    if S:
        assert _moves_ok(path, T, diagonal)
        # monotone in every coordinate: nothing is undone
        d = np.diff(path, axis=0)
        d[:, 2] = (d[:, 2] + T // 2) % T - T // 2
        assert all((np.sign(d[:, t]) * np.sign((b - a)[t] if t != 2 else dk1) >= 0).all() for t in range(n + 2))


def _wiggly_problem() -> tuple[Problem, Lattice]:
    robot = Robot(3, 6.0)
    world = Map(100.0, 40.0, (box(36.0, 0.0, 44.0, 14.0),), resolution=2.0, inflation=1.0)
    problem = Problem(robot, world, Pose(10.0, 30.0, (0.0, 0.0, 0.0)), (Pose(70.0, 30.0, (0.0, 0.0, 0.0)),),
                      Limits(20.0, 100000), 15.0, "wiggly")
    return problem, Lattice(robot, world, problem.start, problem.angle_step)


def test_a_wiggly_path_is_straightened_and_stays_valid() -> None:
    problem, lat = _wiggly_problem()
    T = lat.heading_steps
    # start -> goal along y = 30 with detours: a hinge turned and back, a side-step and back
    row = [lat.key_of(problem.start, field="start")]
    cur = np.array(row[0])
    # (hinges bend the negative way: joint ranges [-180, 0])
    plan_moves = [(1, 0, 0, -1, 0)] * 3 + [(1, 0, 0, 1, 0)] * 3 + [(0, 1, 0, 0, 0)] * 2 + [(1, 0, 0, 0, -1)] * 2 + \
        [(1, 0, 0, 0, 1)] * 2 + [(0, -1, 0, 0, 0)] * 2 + [(1, 0, 0, 0, 0)] * 20
    for mv in plan_moves:
        cur = cur + np.array(mv)
        row.append(cur.copy())
    path = np.array(row, dtype=np.int64)
    assert tuple(path[-1]) == lat.key_of(problem.goals[0], field="goal")
    fc = FastChecker(lat)
    assert fc.states_valid(path).all() and fc.steps_valid(path[:-1], path[1:]).all()
    geo = build_geo(lat.robot, lat.world, np.cumsum(np.asarray(lat.q0, dtype=float)), lat.angle_step,
                    (lat.origin.x, lat.origin.y), lat.resolution)
    eng = FastEngine()
    before = eng._path_cost(lat, None, path)
    out, passes = shortcut(geo, make_work(3), path, (lat.origin.x, lat.origin.y), lat.resolution,
                           COSTS["travel"], lat.robot.side * np.radians(lat.angle_step))
    after = eng._path_cost(lat, None, out)
    assert passes >= 1
    assert after < before - 1.0
    assert (out[0] == path[0]).all() and (out[-1] == path[-1]).all()
    assert _moves_ok(out, T)
    assert fc.states_valid(out).all() and fc.steps_valid(out[:-1], out[1:]).all()
    # the straight run from start to goal is the cheapest path here: 30 linear moves, no turn
    assert len(out) == 31 and (out[:, 2:] == path[0, 2:]).all()


def test_shortcut_never_cuts_through_an_obstacle() -> None:
    """A detour round a wall must stay: the direct line through it is rejected by the state and step tests."""
    robot = Robot(2, 6.0)
    world = Map(80.0, 60.0, (box(36.0, 0.0, 44.0, 45.0),), resolution=2.0, inflation=1.0)
    problem = Problem(robot, world, Pose(10.0, 10.0, (0.0, 0.0)), (Pose(70.0, 10.0, (0.0, 0.0)),),
                      Limits(20.0, 200000), 90.0, "wall")
    for sc in (False, True):
        plan = drina.plan(problem, engine="fast", shortcut=sc)
        assert plan.solved
        assert validate_plan(plan, problem) == []
        assert max(plan.ys) > 45.0  # it goes over the wall's top end
    seg = plan.stats["segments"][0]["shortcut"]
    assert seg["cost_after"] <= seg["cost_before"]
    assert abs(plan.cost["module_travel"] - seg["cost_after"]) < 1e-6


def test_the_engine_reports_what_shortcutting_saved_and_can_skip_it() -> None:
    problem, _ = _wiggly_problem()
    on = drina.plan(problem, engine="fast", weight=5.0)
    off = drina.plan(problem, engine="fast", weight=5.0, shortcut=False)
    assert on.solved and off.solved
    assert "shortcut" not in off.stats["segments"][0]
    sc = on.stats["segments"][0]["shortcut"]
    assert abs(sc["cost_before"] - off.cost["module_travel"]) < 1e-6
    assert on.cost["module_travel"] <= off.cost["module_travel"] + 1e-9
    assert validate_plan(on, problem) == []


def _walk(data: st.DataObject, n: int, T: int, length: int) -> np.ndarray:
    """A random lattice path of paper moves (no null step)."""
    cur = np.array([20, 20, data.draw(st.integers(0, T - 1)), *[0] * (n - 1)], dtype=np.int64)
    rows = [cur.copy()]
    for _ in range(length):
        lin = data.draw(st.sampled_from([(0, 0), (1, 0), (-1, 0), (0, 1), (0, -1)]))
        ang = [data.draw(st.integers(-1, 1)) for _ in range(n)]
        if not any(lin) and not any(ang):
            ang[0] = 1
        cur = cur + np.array([*lin, *ang])
        cur[2] %= T
        rows.append(cur.copy())
    return np.array(rows, dtype=np.int64)


@settings(max_examples=300, deadline=None)
@given(st.integers(1, 5), st.data(), st.booleans())
def test_a_partial_shortcut_is_made_of_paper_moves_and_keeps_the_other_dimensions(n: int, data: st.DataObject,
                                                                                  diagonal: bool) -> None:
    T = 72
    P = _walk(data, n, T, data.draw(st.integers(2, 14)))
    i = data.draw(st.integers(0, len(P) - 3))
    j = data.draw(st.integers(i + 2, len(P) - 1))
    d = n + 2
    lo, hi = data.draw(st.sampled_from([(0, 2), (2, d), *[(t, t + 1) for t in range(2, d)]]))
    out = np.zeros((j - i + 1, d), dtype=np.int64)
    S = _partial(P, i, j, T, lo, hi, out, diagonal)
    if S == 0:
        return
    path = out[: S + 1]
    assert S <= j - i
    assert (path[0] == P[i]).all() and (path[-1] == P[j]).all()
    assert _moves_ok(path, T, diagonal)
    # the chosen dimensions are monotone
    dd = np.diff(path, axis=0)
    dd[:, 2] = (dd[:, 2] + T // 2) % T - T // 2
    net = P[j] - P[i]
    net[2] = (net[2] + T // 2) % T - T // 2
    for t in range(lo, hi):
        assert (np.sign(dd[:, t]) * np.sign(net[t]) >= 0).all()
    # the others follow the original stretch, state by state, in order
    others = [t for t in range(d) if not lo <= t < hi]
    s = i
    for row in path:
        while s <= j and not (P[s, others] == row[others]).all():
            s += 1
        assert s <= j


def test_partial_shortcuts_straighten_what_direct_ones_cannot() -> None:
    """On `narrow-gap` the direct phase leaves detours that only partial replacements remove."""
    problem = drina.load_scenario("narrow-gap")
    raw = drina.plan(problem, engine="fast", shortcut=False)
    assert raw.solved
    lat = Lattice(problem.robot, problem.world, problem.start, problem.angle_step)
    keys = np.array([lat.key_of(Pose(x, y, tuple(q)), field="state") for x, y, q in zip(raw.xs, raw.ys, raw.qs,
                                                                                     strict=True)])
    geo = build_geo(lat.robot, lat.world, np.cumsum(np.asarray(lat.q0, dtype=float)), lat.angle_step,
                    (lat.origin.x, lat.origin.y), lat.resolution)
    eng = FastEngine()
    fc = FastChecker(lat)
    costs = {}
    for partial in (False, True):
        out, _ = shortcut(geo, make_work(problem.robot.modules), keys, (lat.origin.x, lat.origin.y), lat.resolution,
                          COSTS["travel"], lat.robot.side * np.radians(lat.angle_step), partial=partial)
        assert (out[0] == keys[0]).all() and (out[-1] == keys[-1]).all()
        assert _moves_ok(out, lat.heading_steps)
        assert fc.states_valid(out).all() and fc.steps_valid(out[:-1], out[1:]).all()
        costs[partial] = eng._path_cost(lat, None, out)
    assert costs[True] < costs[False] - 1.0


def test_the_anytime_mode_uses_partial_shortcuts() -> None:
    problem = drina.load_scenario("narrow-gap").with_settings(limits=Limits(time_limit=1.0))
    plan = drina.plan(problem, engine="fast", anytime=True)
    assert plan.solved and validate_plan(plan, problem) == []
    assert plan.stats["segments"][0]["shortcut"]["partial"] is True
    assert drina.plan(problem, engine="fast").stats["segments"][0]["shortcut"]["partial"] is False
