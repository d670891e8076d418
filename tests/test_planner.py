"""The planner facade's own checks: sane grid and angle steps, goals really on the grid, engines named in files."""

from dataclasses import replace

import pytest

import drina
from drina.errors import InputError
from drina.planner import check_problem, plan
from drina.problem import Pose


def test_a_grid_so_coarse_that_the_goal_would_snap_onto_the_start_is_refused():
    p = drina.load_scenario("open-space")
    world = replace(p.world, width=1e7, height=1e7, resolution=1e7)
    coarse = p.with_settings(world=world, goals=(Pose(p.start.x + 5, p.start.y, p.start.q),))
    with pytest.raises(InputError, match="off the grid") as err:
        check_problem(coarse)
    assert err.value.field == "goals[0]"


@pytest.mark.parametrize("change,field,problem", [
    ({"angle_step": 1e12}, "planner.angle_step", r"must be in \[0.01, 360\]"),
    ({"angle_step": 1e-9}, "planner.angle_step", r"must be in \[0.01, 360\]"),
    ({"resolution": 1e8}, "map.resolution", r"must be in \(0, 80\]"),
])
def test_steps_out_of_range_are_refused_before_any_work(change, field, problem):
    p = drina.load_scenario("open-space")
    if "resolution" in change:
        p = p.with_settings(world=replace(p.world, resolution=change["resolution"]))
    else:
        p = p.with_settings(**change)
    with pytest.raises(InputError, match=problem) as err:
        plan(p, engine="paper")
    assert err.value.field == field and err.value.file == p.source


def test_a_grid_past_the_memory_cap_is_refused_with_its_estimate():
    p = drina.load_scenario("open-space")
    fine = p.with_settings(world=replace(p.world, resolution=0.01))
    with pytest.raises(InputError, match=r"12001 x 8001 positions.*about 17.5 GB.*max_memory_gb = 1.5") as err:
        plan(fine, engine="paper")
    assert err.value.field == "map.resolution"
    with pytest.raises(InputError, match="max_memory_gb = 0.01"):
        plan(p.with_settings(world=replace(p.world, resolution=0.1), options={"max_memory_gb": 0.01}), engine="paper")


def test_an_unknown_engine_in_a_scenario_names_the_file():
    p = drina.load_scenario("open-space")
    with pytest.raises(InputError) as err:
        plan(p.with_settings(options={"engine": "warp-drive"}))
    assert (err.value.field, err.value.file) == ("planner.engine", p.source)
    with pytest.raises(InputError) as err:
        plan(p, engine="warp-drive")
    assert err.value.field == "engine"


# -- drina.Planner: prepare once, solve many --------------------------------------------------------
def test_a_planner_answers_as_plan_does_and_reuses_its_preparation():
    import drina
    from drina.validate import validate_plan

    problem = drina.load_scenario("paper-fig5c")
    planner = drina.Planner(problem.robot, problem.world)
    first = planner.solve(problem.start, list(problem.goals))
    ref = drina.plan(problem)
    assert first.status == ref.status == "solved"
    assert first.stats["expansions"] == ref.stats["expansions"]
    assert first.cost["module_travel"] == ref.cost["module_travel"]
    again = planner.solve(problem.start, list(problem.goals))
    assert again.stats["expansions"] == ref.stats["expansions"]
    # replanning from a state of the plan: the same lattice, so the map's preparation is not done again
    k = len(first) // 2
    mid = drina.Pose(float(first.xs[k]), float(first.ys[k]), tuple(float(v) for v in first.qs[k]))
    rest = planner.solve(mid, problem.goals[-1], time_limit=30.0)
    assert rest.solved
    sub = problem.with_settings(start=mid, goals=(problem.goals[-1],))
    assert validate_plan(rest, sub) == []
    assert rest.stats["segments"][0]["prepare_s"] < first.stats["segments"][0]["prepare_s"]


def test_a_planner_takes_tuples_and_its_own_grid_and_limits():
    import drina

    problem = drina.load_scenario("narrow-gap")
    planner = drina.Planner(problem.robot, problem.world, resolution=5, angle_step=45, weight=3)
    s, g = problem.start, problem.goals[0]
    plan = planner.solve((s.x, s.y, s.q), [(g.x, g.y, g.q)], max_expansions=3)
    assert plan.status == "limit_reached" and plan.stats["expansions"] <= 3
    assert planner.solve((s.x, s.y, s.q), (g.x, g.y, g.q)).solved
    with pytest.raises(drina.InputError):
        drina.Planner(problem.robot, problem.world, weight=-1)
    with pytest.raises(drina.InputError):
        planner.solve("here", [(g.x, g.y, g.q)])
