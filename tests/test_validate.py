"""The independent checker catches what it must."""

import copy

import pytest

import drina
from drina.validate import validate_plan


@pytest.fixture(scope="module")
def solved():
    problem = drina.load_scenario("open-space")
    plan = drina.plan(problem, engine="paper")
    assert plan.solved
    return problem, plan.to_dict()


def test_a_good_plan_passes(solved):
    problem, d = solved
    assert validate_plan(d, problem) == []


def broken(d, fn):
    d = copy.deepcopy(d)
    fn(d)
    return d


def test_catches_wrong_cost(solved):
    problem, d = solved
    errs = validate_plan(broken(d, lambda d: d["cost"].update(module_travel=d["cost"]["module_travel"] + 1)), problem)
    assert any("module_travel" in e for e in errs)


def test_catches_listed_corners_that_do_not_match(solved):
    problem, d = solved

    def shift(d):
        d["states"][3]["modules"][2][1][0] += 0.5

    errs = validate_plan(broken(d, shift), problem)
    assert any("listed corners" in e for e in errs)


def test_catches_a_jump(solved):
    problem, d = solved

    def jump(d):
        for s in d["states"][5:]:
            s["x"] += 3
            for m in s["modules"]:
                for c in m:
                    c[0] += 3

    errs = validate_plan(broken(d, jump), problem)
    assert any("more than one grid step" in e for e in errs)


def test_a_diagonal_step_is_one_grid_step_but_two_cells_along_an_axis_are_not(solved):
    problem, d = solved
    res = problem.world.resolution

    def shift_from(k, dx, dy):
        def f(d):
            for s in d["states"][k:]:
                s["x"] += dx
                s["y"] += dy
                for m in s["modules"]:
                    for c in m:
                        c[0] += dx
                        c[1] += dy
        return f

    # a step that moved along x now moves one cell along y as well: the diagonal successor set's step
    states = d["states"]
    k = next(i for i in range(1, len(states)) if abs(states[i]["x"] - states[i - 1]["x"]) > 0
             and abs(states[i]["y"] - states[i - 1]["y"]) < 1e-9)
    errs = validate_plan(broken(d, shift_from(k, 0.0, res)), problem)
    assert not any("grid step" in e for e in errs)
    errs = validate_plan(broken(d, shift_from(k, 0.0, 2 * res)), problem)
    assert any("more than one grid step" in e for e in errs)


def test_catches_a_collision(solved):
    problem, d = solved
    # put an obstacle across the path
    from shapely.geometry import box

    blocked = problem.with_settings(world=type(problem.world)(
        problem.world.width, problem.world.height, problem.world.obstacles + (box(49, 30, 51, 50),),
        problem.world.resolution, problem.world.inflation))
    errs = validate_plan(d, blocked)
    assert any("obstacle" in e for e in errs)


def test_catches_a_missed_goal(solved):
    problem, d = solved
    d2 = broken(d, lambda d: d["segments"][0].update(last_state=len(d["states"]) - 2))
    errs = validate_plan(d2, problem)
    assert any("is not goal 0" in e for e in errs)


def test_catches_a_broken_hinge(solved):
    problem, d = solved

    def detach(d):
        for c in d["states"][0]["modules"][3]:
            c[1] += 5

    errs = validate_plan(broken(d, detach), problem)
    assert any("share no hinge" in e for e in errs)
