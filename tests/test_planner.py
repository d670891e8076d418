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
