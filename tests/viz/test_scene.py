"""Finding a plan's map, and what every picture shares (waypoints, costs so far)."""

from __future__ import annotations

import json
import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest

import drina
from drina.plan import Plan
from drina.viz.scene import VizWarning, find_problem, make_scene

from .conftest import synthetic_plan


def test_plan_records_its_source_and_old_files_still_load(planned: Plan, tmp_path: Path) -> None:
    d = planned.to_dict()
    assert Path(d["source"]).is_absolute() and Path(d["source"]).name == "open-space.yaml"
    # every field of the format is still there
    for key in ("format", "scenario", "status", "message", "robot", "cost", "stats", "segments", "states"):
        assert key in d
    old = dict(d)
    del old["source"]
    f = tmp_path / "old.plan.json"
    f.write_text(json.dumps(old))
    loaded = Plan.load(f)
    assert loaded.source == ""
    assert len(loaded) == len(planned)
    assert Plan.from_dict(d).source == d["source"]


def test_map_found_from_the_plan_file_source(plan_file: Path) -> None:
    plan = Plan.load(plan_file)
    problem, note = find_problem(plan, plan_file=plan_file)
    assert note == ""
    assert problem is not None and problem.name == "open-space"
    assert len(problem.world.obstacles) == 1


def test_scenario_moved_next_to_the_plan_is_found(planned: Plan, tmp_path: Path) -> None:
    scen = tmp_path / "mine.yaml"
    shutil.copy(planned.problem.source, scen)
    d = planned.to_dict()
    d["source"] = str(tmp_path / "gone" / "mine.yaml")  # where it was on another machine
    d["scenario"] = "not-shipped"
    f = tmp_path / "p.plan.json"
    f.write_text(json.dumps(d))
    problem, note = find_problem(Plan.load(f), plan_file=f)
    assert problem is not None, note
    assert Path(problem.source) == scen


def test_shipped_name_is_the_fallback(planned: Plan) -> None:
    d = planned.to_dict()
    d.pop("source")
    problem, note = find_problem(Plan.from_dict(d))
    assert problem is not None and problem.name == "open-space" and note == ""


def test_no_map_gives_a_warning_and_the_robot_only(planned: Plan) -> None:
    d = planned.to_dict()
    d["source"] = "/nowhere/at/all.yaml"
    d["scenario"] = "no-such-scenario"
    plan = Plan.from_dict(d)
    with pytest.warns(VizWarning, match="no map found.*--scenario"):
        scene = make_scene(plan)
    assert scene.world is None
    xmin, xmax, ymin, ymax = scene.bounds()
    c = scene.corners.reshape(-1, 2)
    assert xmin < c[:, 0].min() and xmax > c[:, 0].max() and ymin < c[:, 1].min() and ymax > c[:, 1].max()
    # the start and goal shown are the plan's own waypoints
    assert [label for label, _ in scene.asked_poses()] == ["start", "goal"]


def test_explicit_scenario_wins_and_a_wrong_robot_is_refused(planned: Plan) -> None:
    problem, note = find_problem(planned, "narrow-gap")
    assert problem is not None and problem.name == "narrow-gap"
    other = drina.Problem(drina.Robot(3, 10.0), problem.world, problem.start, problem.goals)
    with pytest.warns(VizWarning, match="another robot"):
        scene = make_scene(planned, other)
    assert scene.problem is None


def test_explicit_missing_scenario_is_an_input_error(planned: Plan) -> None:
    with pytest.raises(drina.InputError):
        find_problem(planned, "/no/such/file.yaml")


def test_costs_so_far_end_at_the_plan_costs(planned: Plan) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        scene = make_scene(planned)
    assert scene.travel_so_far[0] == 0.0
    assert scene.travel_so_far[-1] == pytest.approx(planned.cost["module_travel"])
    assert scene.paper_g_so_far[-1] == pytest.approx(planned.cost["paper_g"])
    assert np.all(np.diff(scene.travel_so_far) >= 0)
    assert "solved" in scene.title() and "module travel" in scene.title()
    assert f"{len(planned)} states" in scene.title()


def test_a_trajectory_scene_counts_samples_and_seconds(planned: Plan, open_space_problem) -> None:  # noqa: ANN001
    from drina.viz.scene import trajectory_scene

    scene, times, fps = trajectory_scene(make_scene(planned, open_space_problem), 10.0)
    title = scene.title()
    assert f"{len(times)} samples, {times[-1]:.1f} s" in title and "states" not in title


def test_waypoints_and_segments() -> None:
    plan = synthetic_plan(61, goals=3)
    scene = make_scene(plan)
    assert scene.waypoint_states() == [0, 20, 40, 60]
    assert [scene.segment_of(i) for i in (0, 19, 20, 39, 40, 60)] == [0, 0, 1, 1, 2, 2]
    labels = [label for label, _ in scene.asked_poses()]
    assert labels[0] == "start" and len(labels) == 2  # narrow-gap asks for one goal


def test_drina_plan_writes_the_source_the_pictures_use(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from drina.cli import main

    scen = tmp_path / "room.yaml"
    shutil.copy(drina.load_scenario("open-space").source, scen)
    out = tmp_path / "room.plan.json"
    assert main(["plan", str(scen), "-o", str(out), "-q"]) == 0
    assert json.loads(out.read_text())["source"] == str(scen.resolve())
    problem, note = find_problem(Plan.load(out))
    assert problem is not None and Path(problem.source) == scen.resolve() and note == ""
