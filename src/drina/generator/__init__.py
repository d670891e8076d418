"""``drina generate``: worlds no one hand-picked, by the hundred, each feasible one with a witness path.

::

    import drina
    paths = drina.generate("tube", count=20, seed=1, out="suite/")

Each world is ``OUT/NAME.yaml`` (a drina-scenario/1 file, polygons) and, when
feasible, ``OUT/NAME.witness.plan.json``: a drina-plan/1 file of a path that
proves it solvable, built with the map (the free space is carved around it)
and checked by :func:`drina.validate.validate_plan` against the written
scenario before it is written.  Infeasible worlds carry ``expect: no_path``.
The same family, count and seed always give the same files.
"""

from __future__ import annotations

import zlib
from pathlib import Path

import numpy as np

from drina.errors import InputError
from drina.generator.families import FAMILIES, World
from drina.generator.write import check_out_dir, witness_problems, write_world

__all__ = ["FAMILIES", "World", "generate", "make_world"]

#: Draws of a family's recipe before a world is given up (each draw that leads nowhere costs a new one).
MAX_DRAWS = 60


def make_world(family: str, seed: int, index: int) -> World:
    """World ``index`` of ``family`` for ``seed`` (deterministic); the first draw whose recipe works."""
    if family not in FAMILIES:
        raise InputError(f"unknown family {family!r} (known: {', '.join(FAMILIES)})", field="--family")
    salt = zlib.crc32(family.encode())
    for draw in range(MAX_DRAWS):
        rng = np.random.default_rng([seed, salt, index, draw])
        world = FAMILIES[family](rng)
        # a witness that fails the independent check (it should not) costs a draw, never a bad file
        if world is not None and world_poses_valid(world) and not witness_problems(world):
            return world
    raise RuntimeError(f"family {family!r} made no world in {MAX_DRAWS} draws (seed {seed}, index {index})")


def world_poses_valid(world: World) -> bool:
    """Whether the start and every goal of ``world`` are valid states of its map."""
    from drina.world.collision import CollisionChecker, explain_state
    from drina.world.map import Map

    checker = CollisionChecker(world.robot, Map(world.width, world.height, tuple(world.obstacles), 1.0, 2.0))
    return all(explain_state(checker, x, y, q) is None for x, y, q in [world.start, *world.goals])


def generate(family: str, count: int, seed: int, out: str | Path) -> list[Path]:
    """Write ``count`` worlds of ``family`` into the folder ``out`` (made if missing); returns the scenario files."""
    if family not in FAMILIES:
        raise InputError(f"unknown family {family!r} (known: {', '.join(FAMILIES)})", field="--family")
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise InputError(f"must be an integer of at least 1, got {count!r}", field="--count")
    out = check_out_dir(Path(out))
    paths = []
    for index in range(count):
        world = make_world(family, seed, index)
        paths.append(write_world(world, f"{family}-{seed}-{index:03d}", out))
    return paths
