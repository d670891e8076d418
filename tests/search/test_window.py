"""A big map's legs planned in windows (drina.search.window): valid plans, growing windows, no_path, memory, reuse."""

from __future__ import annotations

import numpy as np
import pytest

import drina
from drina import memory_budget
from drina.planner import Planner, check_problem
from drina.problem import Limits, Pose
from drina.robot import Robot
from drina.search import window
from drina.search.goal_fields import coarse_mask
from drina.validate import validate_plan
from drina.world.collision import CollisionChecker
from drina.world.map import Map

ROBOT = Robot(4, 10)
#: 1600 x 1400 positions at 1 cm: just above window.WINDOW_MIN_CELLS
SIZE = (1600.0, 1400.0)
BOXES = [[[x, y], [x + 50, y], [x + 50, y + 40], [x, y + 40]] for x in range(60, 1500, 230) for y in (100, 400, 900, 1200)]


def floor(extra: list | tuple = (), boxes: list = BOXES) -> Map:
    return Map.from_polygons(*SIZE, [*boxes, *extra])


def mission(world: Map, start: tuple[float, float], goal: tuple[float, float], time_limit: float = 60.0,
            ) -> drina.Problem:
    return drina.Problem(ROBOT, world, Pose(*start, ROBOT.shape("O")), (Pose(*goal, ROBOT.shape("O")),),
                         Limits(time_limit, 10**7), angle_step=45.0, name="window-test")


def test_the_floor_is_big_enough_for_windows() -> None:
    _, lattice, _ = check_problem(mission(floor(), (300, 700), (500, 700)))
    assert window.is_big(lattice) and window.field_scale(lattice) >= 3 and window.field_scale(lattice) % 2 == 1


def test_a_short_leg_is_planned_in_a_window_and_the_plan_is_valid_on_the_whole_map() -> None:
    problem = mission(floor(), (300, 700), (500, 700))
    plan = drina.plan(problem)
    assert plan.status == "solved", plan.message
    (tried,) = plan.stats["segments"][0]["windows"]
    assert not tried["whole_map"] and tried["cells"][0] * tried["cells"][1] < 200_000
    assert validate_plan(plan, problem) == []


def test_a_window_whose_way_round_lies_outside_it_grows_until_it_holds_one() -> None:
    # a wall across the first windows: the way round passes its ends, 250 cm above and below the leg
    wall = [[395, 450], [405, 450], [405, 950], [395, 950]]
    problem = mission(floor([wall], boxes=[]), (300, 700), (500, 700))
    plan = drina.plan(problem)
    assert plan.status == "solved", plan.message
    tries = plan.stats["segments"][0]["windows"]
    assert [t["status"] for t in tries[:-1]] == ["no_path"] * (len(tries) - 1) and len(tries) >= 2
    assert tries[-1]["cells"][1] > 500 and not tries[-1]["whole_map"]
    assert validate_plan(plan, problem) == []


def test_no_path_is_proved_on_the_whole_map_only() -> None:
    room = [[[1200, 300], [1300, 300], [1300, 310], [1200, 310]], [[1200, 390], [1300, 390], [1300, 400], [1200, 400]],
            [[1200, 310], [1210, 310], [1210, 390], [1200, 390]], [[1290, 310], [1300, 310], [1300, 390], [1290, 390]]]
    problem = mission(floor(room, boxes=[]), (300, 700), (1245, 345))  # the goal sealed in a room
    plan = drina.plan(problem)
    assert plan.status == "no_path", plan.message
    tries = plan.stats["segments"][0]["windows"]
    assert len(tries) >= 2 and tries[-1]["whole_map"] and not any(t["whole_map"] for t in tries[:-1])


def test_the_memory_cap_follows_the_window() -> None:
    problem = mission(floor(), (300, 700), (500, 700))
    # every grid array over the whole map would pass 0.2 GB; the leg's window does not
    assert memory_budget.grid_bytes(1601, 1401, 4) > 0.2e9 > 20 * window.first_windows_bytes(
        ROBOT, problem.world, problem.start, problem.goals, 45.0)
    with pytest.raises(drina.InputError, match="max_memory_gb"):
        memory_budget.check_problem(problem, limit_gb=0.2)
    assert drina.plan(problem, max_memory_gb=0.2).status == "solved"
    # a leg across the map needs the whole map's grids (a window as big), which do pass 0.03 GB
    with pytest.raises(drina.InputError, match="max_memory_gb"):
        drina.plan(mission(floor(), (100, 100), (1500, 1300)), max_memory_gb=0.03)


def test_a_grown_window_past_the_memory_cap_stops_the_leg_before_it_is_prepared() -> None:
    wall = [[395, 450], [405, 450], [405, 950], [395, 950]]
    plan = drina.plan(mission(floor([wall], boxes=[]), (300, 700), (500, 700)), max_memory_gb=0.01)
    assert plan.status == "limit_reached" and "memory limit" in plan.message and "window" in plan.message
    assert [t["status"] for t in plan.stats["segments"][0]["windows"]] == ["no_path", "limit_reached"]


def test_a_window_is_reused_by_later_queries_that_fit_in_it() -> None:
    planner = Planner(ROBOT, floor(), angle_step=45.0)
    q = ROBOT.shape("O")
    first = planner.solve((300, 700, q), (500, 700, q))
    made = planner.engine._windows._last
    second = planner.solve((310, 700, q), (490, 700, q))
    assert first.status == second.status == "solved"
    assert made is not None and planner.engine._windows._last is made


def test_a_state_valid_in_a_window_is_valid_on_the_whole_map() -> None:
    world = floor()
    _, lattice, _ = check_problem(mission(world, (300, 700), (500, 700)))
    win = window.WindowLattice(lattice, (-100, -400, 300, -200))  # cells below the start, about a row of boxes
    x0, y0 = win.corner
    assert win.world.obstacles and win.world.width == 400 and win.world.height == 200
    inner, outer = CollisionChecker(ROBOT, win.world), CollisionChecker(ROBOT, world)
    rng = np.random.default_rng(1)
    x, y = rng.uniform(0, 400, 4000), rng.uniform(0, 200, 4000)
    q = np.stack([rng.uniform(-180, 180, 4000), *[rng.choice([-90.0, 0.0, 90.0], 4000) for _ in range(3)]], axis=1)
    ok = inner.states_valid(x, y, q)
    assert ok.sum() > 100
    assert outer.states_valid(x[ok] + x0, y[ok] + y0, q[ok]).all()
    # and the same keys: a window state is the full lattice's state moved by the window's corner
    keys = np.array([[5, -7, 1, 0, 1, -1]])
    wx, wy, _ = win.states(keys)
    fx, fy, _ = lattice.states(keys)
    assert np.allclose(wx + x0, fx) and np.allclose(wy + y0, fy)


def test_a_coarse_mask_keeps_every_free_cell_in_its_nearest_coarse_cell() -> None:
    rng = np.random.default_rng(2)
    mask = rng.random((37, 23)) < 0.1
    for k in (1, 3, 5):
        coarse = coarse_mask(mask, k)
        assert coarse.shape == (-(-36 // k) + 1, -(-22 // k) + 1)
        i, j = np.nonzero(mask)
        assert coarse[np.rint(i / k).astype(int), np.rint(j / k).astype(int)].all()
        ci, cj = np.nonzero(coarse)
        for a, b in zip(ci, cj, strict=True):  # free only where a cell of its block is
            lo_i, lo_j = max(a * k - k // 2, 0), max(b * k - k // 2, 0)
            assert mask[lo_i:a * k + k // 2 + 1, lo_j:b * k + k // 2 + 1].any()


def test_a_gap_no_single_module_passes_is_tight_for_the_fields_of_a_big_map() -> None:
    # two boxes' corners 13.6 cm apart diagonally (inflation 2, side 10: a module needs 14): the relaxed mask, with
    # its res/sqrt2 of slack, lets a module centre through, which drew both searches of a 60 m mission into it
    boxes = [[[900, 600], [997, 600], [997, 697], [900, 697]], [[1008, 500], [1100, 500], [1100, 592], [1008, 592]]]
    problem = mission(floor(boxes, boxes=[]), (300, 700), (500, 700))
    _, lattice, _ = check_problem(problem)
    eng = drina.planner._fast_engine()
    prep = eng._prepare(lattice)
    mask, slow = eng._field_cache.field_masks(lattice, prep.free1, prep.relaxed)
    k = window.field_scale(lattice)
    i, j = 1002 - 300 - lattice.ix_min, 596 - 700 - lattice.iy_min  # the gap's middle, in the grid's cells
    assert prep.relaxed[i, j] and not prep.free1[i - 1:i + 2, j - 1:j + 2].any()  # the relaxed mask passes it
    i, j = round(i / k), round(j / k)
    assert mask[i, j] and (slow | ~mask)[i - 1:i + 2, j - 1:j + 2].all()  # the cells about it: tight or blocked
    assert slow.sum() < 30  # and nothing much else is tight
