"""A mission stopped by a limit keeps its solved legs: states, segments, the failed leg named; checked and drawn."""

import json

import pytest

import drina
from drina.cli import main
from drina.problem import Limits, Pose
from drina.validate import validate_plan


@pytest.fixture(scope="module")
def stopped() -> tuple[drina.Problem, drina.Plan]:
    base = drina.load_scenario("narrow-gap")
    first = Pose(base.start.x + 10, base.start.y, base.start.q)
    problem = base.with_settings(goals=(first,) + base.goals, limits=Limits(30, 20))
    return problem, drina.plan(problem)


def test_the_plan_keeps_the_legs_it_solved(stopped):
    problem, plan = stopped
    assert plan.status == "limit_reached"
    assert plan.message.startswith("goal 2 of 2: ") and plan.message.endswith("the plan keeps its way to goal 1")
    assert plan.segments == [(0, 0, len(plan) - 1)]
    assert (plan.xs[-1], plan.ys[-1]) == (problem.goals[0].x, problem.goals[0].y)
    assert [s["status"] for s in plan.stats["segments"]] == ["solved", "limit_reached"]
    assert validate_plan(plan, problem) == []


def test_validate_plan_checks_the_states_of_a_plan_that_is_not_solved(stopped):
    problem, plan = stopped
    d = plan.to_dict()
    d["states"][1]["x"] += 3 * problem.world.resolution
    assert any("more than one grid step" in e for e in validate_plan(d, problem))
    d = plan.to_dict()
    d["segments"] = [{"goal": 0, "first_state": 0, "last_state": len(plan) - 1},
                     {"goal": 1, "first_state": len(plan) - 1, "last_state": len(plan) - 1}]
    assert any("not solved has 2 segments for 2 goals" in e for e in validate_plan(d, problem))


def test_the_plan_file_viewers_and_drina_plan_take_it(stopped, tmp_path):
    problem, plan = stopped
    path = tmp_path / "stopped.plan.json"
    plan.save(path)
    loaded = drina.Plan.load(path)
    assert loaded.status == "limit_reached" and len(loaded) == len(plan) and loaded.segments == plan.segments
    plan.plot(tmp_path / "stopped.png", problem=problem)
    plan.write_viewer(tmp_path / "stopped.html", problem=problem)
    assert (tmp_path / "stopped.png").stat().st_size > 0 and (tmp_path / "stopped.html").stat().st_size > 0
    scenario = tmp_path / "two.yaml"
    scenario.write_text(
        "format: drina-scenario/1\nrobot: {modules: 4, side: 10}\n"
        "map: {size: [160, 80], resolution: 5, obstacles: [[[70, 0], [90, 0], [90, 32], [70, 32]], "
        "[[70, 48], [90, 48], [90, 80], [70, 80]]]}\n"
        "start: {x: 30, y: 40, shape: O}\ngoals: [{x: 40, y: 40, shape: O}, {x: 130, y: 40, shape: O}]\n"
        "planner: {max_expansions: 20}\n")
    out = tmp_path / "two.plan.json"
    assert main(["plan", str(scenario), "-o", str(out), "-q"]) == 1
    written = json.loads(out.read_text())
    assert written["status"] == "limit_reached" and written["states"] and len(written["segments"]) == 1
