"""The fast engine's options, its capabilities, and the settings that are not options.

A user chooses the :class:`FastOptions`; everything else below is a named
constant, each the value the generated suite and the shipped scenarios
were measured with (docs/engines.md, "Options"; the options removed and
why are listed there).
"""

from __future__ import annotations

from dataclasses import dataclass

from drina.search.options import Capabilities, option

HEURISTICS = ("modules", "paper")
COSTS = ("travel", "paper")
SUCCESSORS = ("auto", "paper", "diagonal", "local", "single")


@dataclass(frozen=True)
class FastOptions:
    """The fast engine's options (a scenario's ``planner:`` fields, ``--set KEY=VALUE``, ``Planner(**options)``)."""

    weight: float = option(5.0, "`f = g + weight * h`: 1 with `heuristic: paper` and `cost: paper` is optimal, "
                                "larger finds a path sooner", low=0.0, open_low=True)
    heuristic: str = option("modules", "`modules`: every module's free-space distance to its goal centre; "
                                       "`paper`: equation (8), module 1's", choices=HEURISTICS)
    cost: str = option("travel", "`travel`: module travel, the distance all module centres move; "
                                 "`paper`: equation (6)", choices=COSTS)
    successors: str = option("auto", "the moves: `paper` (5 x 3^n - 1), `diagonal` (9 x 3^n - 1), `local`, `single`; "
                                     "`auto` is `paper` up to five modules, `local` above", choices=SUCCESSORS)
    anytime: bool = option(False, "after the first path, lower the weight and improve it until the time limit (ARA*)")
    shortcut: bool = option(True, "replace stretches of the found path by cheaper direct lattice paths "
                                  "(paper and diagonal moves)")
    max_memory_gb: float = option(1.5, "the search stops with `limit_reached` before its arrays pass this many GB",
                                  low=0.0, open_low=True)


CAPABILITIES = Capabilities(optimal_at_unit_weight=True, anytime=True, proves_no_path=True)

#: Factor on the angle term of the ``modules`` heuristic (its distance of every hinge to its goal angle).
ANGLE_WEIGHT = 1.0
#: Weight of the second open list's straight-shape term: each hinge step away from the robot's straight shape
#: costs this many module sides times the angle step (docs/engines.md, "The second open list").
STRAIGHT_WEIGHT = 25.0
#: Weight of the second open list's alignment term (neighbouring modules one side apart in distance-to-go).
ALIGN_WEIGHT = 5.0
