"""The predefined-pattern baseline: its patterns, its footprints, its plans and its failures."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shapely.geometry import box

import drina
from drina.baseline import VARIANTS, patterns, plan_baseline
from drina.baseline import footprint as fp
from drina.baseline.search import BaselineSpace, grid_distance, shifted
from drina.kinematics import hinge_points, module_centres
from drina.problem import Limits, Pose, Problem
from drina.robot import Robot
from drina.search.lattice import Lattice
from drina.validate import validate_plan
from drina.world.collision import CollisionChecker
from drina.world.map import Map

ROBOT = Robot(4, 10.0)


def passage_problem(room: float, size: float = 1.0, step: float = 5.0, time_limit: float = 60.0) -> Problem:
    """O to O through a 16 cm gap in a 20 cm wall; the room before the wall is ``room`` cm deep."""
    h = 70.0
    wall = (room, room + 20.0)
    world = Map(room + 20.0 + 60.0, h, (box(wall[0], 0, wall[1], 27), box(wall[0], 43, wall[1], h)),
                resolution=size, inflation=2.0)
    start = Pose(room - 22.0, 30.0, ROBOT.shape("O", 90))
    goal = Pose(room + 45.0, 30.0, ROBOT.shape("O", 90))
    return Problem(ROBOT, world, start, (goal,), Limits(time_limit, 2_000_000), step, "passage")


def test_o_to_i_moves_only_modules_3_and_4_about_hinge_3():
    sc = patterns.SelfCollision(ROBOT)
    o, i = np.array(ROBOT.shape("O", 90)), np.array(ROBOT.shape("I", 90))
    m = patterns.transition(ROBOT, o, i, "O -> I", 1.0, 5.0, sc)
    assert m is not None and m.self_ok
    assert m.steps.shape == (36, 6)  # q3 from -135 to 45 in 5-degree steps, nothing else
    assert np.all(m.steps[:, 4] == 1) and not np.any(np.delete(m.steps, 4, axis=1))
    centres = module_centres(ROBOT, m.xy[:, 0], m.xy[:, 1], m.qs)
    assert np.allclose(centres[:, :2], centres[0, :2])  # modules 1 and 2 stay put
    assert not np.allclose(centres[-1, 2:], centres[0, 2:])
    # modules 3 and 4 (a 10 x 20 bar) swing about P3; its far corners are 22.36 cm from the hinge
    p3 = hinge_points(ROBOT, 0.0, 0.0, o)[2]
    reach = np.linalg.norm(m.pieces.reshape(-1, 2) - p3, axis=1).max()
    assert math.hypot(10, 20) <= reach <= math.hypot(10, 20) * 1.001
    assert m.module_travel == pytest.approx(math.pi * (math.hypot(5, 5) + math.hypot(5, 15)), rel=0.01)


def test_hinge_orders_are_fixed_and_complete():
    assert patterns.hinge_orders([1, 3]) == [(3, 1), (1, 3)]
    orders = patterns.hinge_orders([1, 2, 3])
    assert orders[:2] == [(3, 2, 1), (1, 2, 3)] and len(orders) == 6 and len(set(orders)) == 6


def test_rotated_manoeuvre_matches_one_built_at_that_heading():
    sc = patterns.SelfCollision(ROBOT)
    a = patterns.transition(ROBOT, ROBOT.shape("O", 90), ROBOT.shape("L", 90), "O -> L", 1.0, 5.0, sc)
    b = patterns.transition(ROBOT, ROBOT.shape("O", 180), ROBOT.shape("L", 180), "O -> L", 1.0, 5.0, sc)
    assert a is not None and b is not None
    assert np.allclose(patterns.rotated(a, 90.0).pieces, b.pieces)
    assert a.module_travel == pytest.approx(b.module_travel)


def test_footprint_grid_agrees_with_the_collision_checker():
    """Where the footprint test says free, every step passes steps_valid, and nowhere else."""
    world = Map(90.0, 70.0, (box(40, 0, 52, 30), box(10, 52, 30, 60), box(60, 45, 70, 70)), resolution=1.0, inflation=2.0)
    checker = CollisionChecker(ROBOT, world)
    sc = patterns.SelfCollision(ROBOT)
    parts = fp.obstacle_parts(world)
    for a, b in (("O", "I"), ("I", "L"), ("O", "T")):
        m = patterns.transition(ROBOT, ROBOT.shape(a, 90), ROBOT.shape(b, 90), f"{a} -> {b}", 1.0, 5.0, sc)
        rng = np.random.default_rng(7)
        px = rng.integers(0, 91, 150).astype(float)
        py = rng.integers(0, 71, 150).astype(float)
        free = fp.footprint_free(world, parts, m.pieces, px, py)
        for x, y, f in zip(px, py, free, strict=True):
            xs, ys = x + m.xy[:, 0], y + m.xy[:, 1]
            ok = bool(np.all(checker.states_valid(xs, ys, m.qs))) and bool(
                np.all(checker.steps_valid(xs[:-1], ys[:-1], m.qs[:-1], xs[1:], ys[1:], m.qs[1:])))
            assert f == ok, (a, b, x, y)
        assert free.any() and not free.all()


def test_state_grid_shortcut_agrees_with_states_valid():
    problem = passage_problem(60.0)
    checker = CollisionChecker(problem.robot, problem.world)
    lattice = Lattice(problem.robot, problem.world, problem.start, 5.0)
    space = BaselineSpace(problem.robot, problem.world, lattice, 90.0)
    gx, gy = lattice.grid_xy()
    rng = np.random.default_rng(3)
    ix, iy = rng.integers(0, len(gx), 400), rng.integers(0, len(gy), 400)
    for h in range(4):
        for s in range(len(space.shapes)):
            grid = space.state_free(h, s)
            q = np.broadcast_to(space.q_of(h, s), (len(ix), 4))
            assert np.array_equal(grid[ix, iy], checker.states_valid(gx[ix], gy[iy], q)), (h, space.shape_names[s])
            assert grid.any()


def test_shifted_and_grid_distance():
    g = np.arange(12).reshape(3, 4) % 2 == 0
    assert np.array_equal(shifted(g, 1, 0)[:2], g[1:]) and not shifted(g, 1, 0)[2].any()
    assert np.array_equal(shifted(g, 0, -1)[:, 1:], g[:, :-1]) and not shifted(g, 0, -1)[:, 0].any()
    free = np.ones((5, 5), dtype=bool)
    free[2, :4] = False
    d = grid_distance(free, (0, 0))
    assert d[0, 0] == 0 and d[4, 0] == 4 + 2 * 4 and np.isinf(grid_distance(free, (2, 0))).all()


def test_ample_room_plan_is_valid_and_reconfigures_in_place():
    problem = passage_problem(60.0)
    plan = plan_baseline(problem)
    assert plan.solved, plan.message
    assert plan.stats["planner"] == "baseline"
    assert validate_plan(plan, problem, sample_mm=2.0) == []
    made = plan.stats["segments"][0]["manoeuvres"]
    assert made.get("O -> I") == 1 and made.get("I -> O") == 1
    # every step changes one thing: a linear move or a single hinge (the predefined pattern)
    d = np.abs(np.diff(np.column_stack((plan.xs, plan.ys, plan.qs)), axis=0)) > 1e-9
    assert np.all(d.sum(axis=1) == 1)


def test_no_room_to_reconfigure_is_no_path():
    problem = passage_problem(34.0)  # the room fits the O, not the O -> I swing
    plan = plan_baseline(problem)
    assert plan.status == "no_path" and plan.message == "the search space was exhausted"
    assert plan.stats["expansions"] > 0


def test_energy_variant_minimises_module_travel():
    problem = passage_problem(60.0)
    a = plan_baseline(problem, "baseline")
    b = plan_baseline(problem, "baseline-energy")
    assert a.solved and b.solved
    assert b.cost["module_travel"] <= a.cost["module_travel"] + 1e-6
    assert a.cost["paper_g"] <= b.cost["paper_g"] + 1e-6
    assert validate_plan(b, problem, sample_mm=2.0) == []


def test_goal_heading_off_the_baseline_headings_is_no_path():
    problem = passage_problem(60.0)
    goal = Pose(problem.goals[0].x, problem.goals[0].y, ROBOT.shape("O", 45))
    plan = plan_baseline(problem.with_settings(goals=(goal,)))
    assert plan.status == "no_path" and "90 degrees" in plan.message


def test_variants_are_engines_and_ignore_drina_options():
    assert set(VARIANTS) <= set(drina.ENGINES)
    problem = drina.load_scenario("narrow-gap")  # 5 cm grid, 45-degree steps, planner weight 3
    plan = drina.plan(problem, engine="baseline", weight=7.0)
    assert plan.solved and validate_plan(plan, problem, sample_mm=2.0) == []


def test_a_later_goal_may_bring_a_shape_of_its_own():
    """A goal's own shape (not a named one) joins the set mid-mission, with transitions from every other shape."""
    world = Map(120.0, 120.0, (), resolution=1.0, inflation=2.0)
    q_own = (90.0, 0.0, -90.0, -135.0)  # module 3 and 4 at right angles to the O: no named shape
    goals = (Pose(60.0, 40.0, ROBOT.shape("O", 90)), Pose(60.0, 40.0, ROBOT.check_angles(q_own)))
    problem = Problem(ROBOT, world, Pose(40.0, 40.0, ROBOT.shape("O", 90)), goals, Limits(30.0, 10**6), 5.0, "own")
    plan = plan_baseline(problem)
    assert plan.solved, plan.message
    assert plan.stats["segments"][1]["shapes"][-1] == "goal 1"
    assert validate_plan(plan, problem, sample_mm=2.0) == []
