"""Loading (or, after installing, compiling) every kernel of the fast engine before any time limit starts."""

from __future__ import annotations

import math

from drina.robot import Robot
from drina.search import fast_kernels as K
from drina.search.base import SOLVED, Budget
from drina.search.fast_state import _short_of_room
from drina.search.lattice import Lattice
from drina.world.collision import CollisionChecker

_WARM = False


def warm_up() -> None:
    """Compile, or load from numba's disk cache, every kernel of the engine: once per process.

    Two tiny searches (two modules, three grid steps past a box), an anytime
    one and an optimal one, run the search loop, its restarts, the heuristic
    fields, the collision tests, the bound and the shortcutting; what growing
    the search's arrays calls from Python is compiled on its own.  :class:`FastEngine` calls it when it is created, which
    :func:`drina.plan` does before the mission's time limit starts: the first
    plan after installing spends a few minutes compiling, later processes
    about a second loading, and neither counts against the limit.
    """
    global _WARM
    if _WARM:
        return
    _WARM = True  # first: the warm-up's own engine must not warm up again
    from shapely.geometry import box

    from drina.problem import Pose
    from drina.world.map import Map

    robot = Robot(2, 10.0)
    world = Map(100.0, 60.0, (box(45.0, 0.0, 55.0, 15.0),), resolution=5.0, inflation=1.0)
    start, goal = Pose(20.0, 30.0, (0.0, 0.0)), Pose(35.0, 30.0, (0.0, 0.0))
    lattice = Lattice(robot, world, start, 90.0)
    # The default search (two queues, anytime), and an optimal one (one queue, admissible heuristic: its bound).
    from drina.search.fast import FastEngine

    for engine in (FastEngine(weight=2.0, anytime=True), FastEngine(weight=1.0, heuristic="paper", cost="paper")):
        # No time limit: on a fresh cache, compiling takes minutes, and a search whose deadline passed while
        # it compiled would stop before the kernels that run after its loop (shortcutting) were compiled.
        res = engine.search(CollisionChecker(robot, world), lattice, lattice.key_of(start, field="start"),
                            lattice.key_of(goal, field="goal"), Budget.of(math.inf, 100_000))
        if res.status != SOLVED:  # pragma: no cover - the warm-up problem is solvable
            raise RuntimeError(f"drina's warm-up search ended {res.status}: {res.message}")
    # The search above is too small for its arrays to grow: compile what growing them calls from Python too
    # (the room test, the rehash of a grown table, the compaction of full queues).
    state = K.new_state(1, 1, 4, 1.0)
    _short_of_room(state, 1)
    K.rehash(state.htab, state.nkey, 1)
    K.compact_queues(state)
