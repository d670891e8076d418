"""Writing a generated world: its scenario file and its witness plan, each atomically, the witness checked first."""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

import yaml

from drina.errors import InputError
from drina.generator.families import ANGLE_STEP, INFLATION, RESOLUTION, World
from drina.io_safety import make_output_folder
from drina.io_safety import write_text_atomic as write_atomic

WITNESS_SUFFIX = ".witness.plan.json"
#: validate_plan's sampling of each witness step (mm): the witness keeps at least 1 cm beyond the inflation, and
#: its free space holds the exact swept hulls of every step, so a coarser sampling than the default 0.5 mm
#: (ten times faster) still checks what the construction promises
WITNESS_SAMPLE_MM = 5.0


def check_out_dir(out: Path) -> Path:
    """The output folder, made if missing (and writable); InputError if it holds files that are not a generator's."""
    if out.exists() and not out.is_dir():
        raise InputError("exists and is not a folder", field="--out", file=str(out))
    if out.is_dir():
        for p in out.iterdir():
            own = p.name.endswith((".yaml", WITNESS_SUFFIX)) or (p.name == "maps" and p.is_dir())
            if not own:
                raise InputError(f"holds {p.name!r}, which is not a generated scenario: give an empty or new folder",
                                 field="--out", file=str(out))
    return make_output_folder(out, field="--out")


def _r(v: float) -> float | int:
    v = round(float(v), 4)
    return int(v) if v == int(v) else v


def _pose(p: tuple[float, float, tuple[float, ...]]) -> dict[str, Any]:
    return {"x": _r(p[0]), "y": _r(p[1]), "q": [_r(v) for v in p[2]]}


def scenario_dict(world: World, name: str) -> dict[str, Any]:
    """The world as a drina-scenario/1 mapping."""
    data: dict[str, Any] = {
        "format": "drina-scenario/1",
        "name": name,
        "description": world.description,
        "world_family": world.family,
        "expect": world.expect,
        "robot": {"modules": world.robot.modules, "side": _r(world.robot.side)},
        "map": {
            "size": [_r(world.width), _r(world.height)],
            "resolution": _r(RESOLUTION),
            "inflation": _r(INFLATION),
            "obstacles": [[[_r(x), _r(y)] for x, y in list(p.exterior.coords)[:-1]] for p in world.obstacles],
        },
        "start": _pose(world.start),
        "goals": [_pose(g) for g in world.goals],
        "planner": {"angle_step": _r(ANGLE_STEP)},
    }
    if world.unknown:  # drina simulate's fields
        data["map"]["unknown_obstacles"] = [[[_r(x), _r(y)] for x, y in list(p.exterior.coords)[:-1]]
                                            for p in world.unknown]
    if world.moving:
        data["map"]["moving_obstacles"] = world.moving
    if world.sensor is not None:
        data["sensor"] = world.sensor
    return data


def witness_plan(world: World, name: str, source: Path):  # noqa: ANN201 - drina.plan.Plan
    """The witness as a drina-plan/1 Plan (segments end at the goal states)."""
    from drina.plan import Plan

    xs, ys, qs = world.witness  # type: ignore[misc]
    segments, first = [], 0
    for k, last in enumerate(world.goal_states):
        segments.append((k, first, last))
        first = last
    return Plan(scenario=name, status="solved", robot=world.robot, xs=xs, ys=ys, qs=qs, segments=segments,
                stats={"planner": "witness", "world_family": world.family}, source=str(source.resolve()))


def witness_problems(world: World) -> list[str]:
    """What is wrong with the witness of ``world`` against its scenario as written and read back ([] if fine)."""
    from drina.scenario import load_scenario
    from drina.validate import validate_plan

    if world.witness is None:
        return []
    from drina.simulate.sensing import true_map

    with tempfile.TemporaryDirectory() as tmp:
        path = write_atomic(Path(tmp) / "check.yaml", _yaml(world, "check"))
        problem = load_scenario(path)  # with unknown obstacles, the witness must be a path of the true map
        return validate_plan(witness_plan(world, "check", path), problem.with_settings(world=true_map(problem)),
                             sample_mm=WITNESS_SAMPLE_MM)


def _yaml(world: World, name: str) -> str:
    return yaml.safe_dump(scenario_dict(world, name), default_flow_style=None, sort_keys=False, width=200)


def write_world(world: World, name: str, out: Path) -> Path:
    """Write ``OUT/NAME.yaml`` and (feasible worlds) ``OUT/NAME.witness.plan.json``; returns the scenario's path.

    The witness must have passed :func:`witness_problems` (``make_world`` sees to it).
    """
    path = write_atomic(out / f"{name}.yaml", _yaml(world, name))
    if world.witness is not None:
        write_atomic(out / f"{name}{WITNESS_SUFFIX}", witness_plan(world, name, path).to_json() + "\n")
    return path
