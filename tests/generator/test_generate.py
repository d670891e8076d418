"""drina generate: deterministic worlds, witnesses that are valid plans, infeasible worlds that have no path."""

from __future__ import annotations

import json

import pytest
import yaml

import drina
from drina.cli import main
from drina.generator import FAMILIES, generate, make_world
from drina.generator.write import WITNESS_SUFFIX
from drina.plan import Plan
from drina.validate import validate_plan


def test_the_same_seed_gives_the_same_files_and_another_seed_others(tmp_path):
    a = generate("tube", 2, 5, tmp_path / "a")
    b = generate("tube", 2, 5, tmp_path / "b")
    c = generate("tube", 2, 6, tmp_path / "c")
    for pa, pb in zip(a, b, strict=True):
        assert pa.read_text() == pb.read_text()
        wa = pa.with_name(pa.stem + WITNESS_SUFFIX).read_text()
        assert wa.replace(str(pa.parent.resolve()), "") == \
            pb.with_name(pb.stem + WITNESS_SUFFIX).read_text().replace(str(pb.parent.resolve()), "")
    assert a[0].read_text() != c[0].read_text().replace("tube-6-", "tube-5-")


@pytest.mark.parametrize("family", ["tube", "nook", "slalom", "chain"])
def test_a_witness_is_a_valid_plan_of_its_world_from_start_to_goal(tmp_path, family):
    (path,) = generate(family, 1, 3, tmp_path)
    problem = drina.load_scenario(path)
    assert problem.expect == "solved" and problem.world_family == family
    witness = Plan.load(path.with_name(path.stem + WITNESS_SUFFIX))
    assert witness.solved and len(witness) > 2
    # the independent check, at its default (finest) sampling
    assert validate_plan(witness, problem) == []
    data = yaml.safe_load(path.read_text())
    assert data["expect"] == "solved" and data["world_family"] == family
    # only scenarios and witnesses stand at the folder's top level
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([path.name, path.stem + WITNESS_SUFFIX])


def test_infeasible_worlds_have_no_witness_and_the_planner_proves_no_path(tmp_path):
    paths = generate("infeasible", 3, 2, tmp_path)
    for path in paths:
        problem = drina.load_scenario(path)
        assert problem.expect == "no_path"
        assert not path.with_name(path.stem + WITNESS_SUFFIX).exists()
        plan = drina.plan(problem.with_settings(limits=drina.Limits(20.0, 10**7)))
        assert plan.status == "no_path", plan.message


def test_every_family_makes_a_world_with_valid_poses():
    for family in FAMILIES:
        world = make_world(family, 11, 0)
        assert world.family == family
        assert (world.witness is None) == (world.expect == "no_path")
        if world.witness is not None:
            xs, ys, qs = world.witness
            assert (xs[0], ys[0]) == world.start[:2]
            assert [(xs[k], ys[k]) for k in world.goal_states] == [g[:2] for g in world.goals]


def test_generate_on_the_command_line(tmp_path, capsys):
    out = tmp_path / "new" / "suite"
    assert main(["generate", "--family", "chain", "--count", "2", "--seed", "4", "--out", str(out), "-q"]) == 0
    assert len(list(out.glob("*.yaml"))) == 2
    # a second run into the same folder is fine: it holds only the generator's own files
    assert main(["generate", "--family", "infeasible", "--count", "1", "--out", str(out), "-q"]) == 0
    witness = json.loads(next(out.glob(f"*{WITNESS_SUFFIX}")).read_text())
    assert witness["format"] == "drina-plan/1" and witness["stats"]["planner"] == "witness"


def _exit_code(argv):
    """main's exit code, also when argparse ends the process (SystemExit) on a bad argument."""
    try:
        return main(argv)
    except SystemExit as stop:
        return stop.code


@pytest.mark.parametrize("args,needle", [
    (["--family", "volcano", "--count", "1"], "unknown family 'volcano'"),
    (["--family", "tube", "--count", "0"], "at least 1"),
])
def test_bad_arguments_exit_2_with_one_line(tmp_path, capsys, args, needle):
    assert _exit_code(["generate", *args, "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and len(err.splitlines()) == 1
    assert not (tmp_path / "o").exists()


def test_a_folder_holding_other_files_is_refused(tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("mine")
    assert main(["generate", "--family", "tube", "--count", "1", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert "notes.txt" in err and len(err.splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


@pytest.mark.parametrize("family", ["hidden", "moving"])
def test_simulation_families_hide_or_move_obstacles_off_the_witness(tmp_path, family):
    from drina.simulate.sensing import true_map

    [path] = generate(family, 1, 3, tmp_path)
    problem = drina.load_scenario(path)
    s = problem.surroundings
    assert s is not None and (s.unknown if family == "hidden" else s.moving)
    witness = Plan.load(path.with_name(path.stem + WITNESS_SUFFIX))
    # the witness is a path of the true map (hidden obstacles included) ...
    assert validate_plan(witness, problem.with_settings(world=true_map(problem)), sample_mm=5.0) == []
    if family == "moving":  # ... and of the map with every moving obstacle where it parks
        from dataclasses import replace

        parked = replace(problem.world, obstacles=problem.world.obstacles + tuple(s.moving_at(1e6)))
        assert validate_plan(witness, problem.with_settings(world=parked), sample_mm=5.0) == []


def test_moving_obstacles_keep_to_free_space_over_their_whole_motion(tmp_path):
    # every place a generated moving obstacle takes (its sweep from before its first time to after its last)
    # keeps clear of the walls and furniture and stays inside the map: no box passes through a wall
    import shapely

    for path in generate("moving", 3, 4, tmp_path):
        problem = drina.load_scenario(path)
        w = problem.world
        walls = shapely.union_all(w.obstacles)
        for k, ob in enumerate(problem.surroundings.moving):
            sweep = ob.sweep(ob.path[0][2] - 1.0, ob.path[-1][2] + 1.0)
            assert shapely.distance(sweep, walls) >= w.inflation, (path.name, k)
            x0, y0, x1, y1 = sweep.bounds
            assert x0 >= 0 and y0 >= 0 and x1 <= w.width and y1 <= w.height, (path.name, k)
