"""The baseline the paper compares DRiNA* against: rigid shapes, reconfigured only standing still.

The paper's existing methods ([21] modified A*, [24] heat conduction, [23]
EBITR*) share one limit (section III-A, Fig. 3): the robot moves as one of a
few rigid shapes and changes shape only while standing still, by a
predefined pattern in which only the modules needed for the change rotate,
one after another, while the others stay put.  This package implements that
limit as a planner of its own (see ``docs/reproduce.md`` for every
assumption):

- a search over module 1's position on the grid, a heading from a fixed set
  (default every 90 degrees, the axis-aligned headings of the grid-based
  tetromino planners) and a shape from a fixed set (the robot's named shapes,
  plus the start's and the goals' shapes);
- rigid moves (one grid cell), rigid turns about module 1's centre (in the
  lattice's angle steps), and in-place transitions between every pair of
  shapes by the pattern of :mod:`drina.baseline.patterns`;
- an edge is allowed only when its whole swept area is free
  (:mod:`drina.baseline.footprint`), tested exactly under the same step
  execution model and tolerance as :class:`~drina.world.collision.CollisionChecker`.

Its plans are ordinary drina plans (every step a lattice step), checked by
the same :func:`~drina.validate.validate_plan`.  Two variants, registered as
engines of :func:`drina.plan` when this package is imported:

- ``baseline``: minimises the paper's equation (6), the objective DRiNA*
  uses, so that the comparison isolates the predefined pattern;
- ``baseline-energy``: minimises the module travel (the paper's energy
  proxy), the objective closest to EBITR*'s energy-efficient planning [23].
  It is *not* EBITR* (no sampling, no batch-informed trees), only its cost.
"""

from __future__ import annotations

from typing import Any

from drina.baseline.search import BaselineEngine
from drina.plan import Plan
from drina.planner import plan as _plan
from drina.planner import register_engine
from drina.problem import Problem

#: The variants by name: what each minimises.
VARIANTS: dict[str, str] = {"baseline": "paper", "baseline-energy": "travel"}


def _factory(name: str, cost: str):  # noqa: ANN202 - an engine factory
    def make(heading_step: float = 90.0, **_ignored: Any) -> BaselineEngine:
        # options meant for DRiNA*'s engines (weight, heuristic, ...) do not apply here
        engine = BaselineEngine(cost=cost, heading_step=heading_step)
        engine.planner = name  # what the plan's stats.planner says
        return engine

    return make


for _name, _cost in VARIANTS.items():
    register_engine(_name, _factory(_name, _cost))


def plan_baseline(problem: Problem, variant: str = "baseline", **options: Any) -> Plan:
    """Plan ``problem`` with a baseline variant; the plan's ``stats.planner`` names the variant."""
    if variant not in VARIANTS:
        raise ValueError(f"unknown baseline variant {variant!r} (known: {', '.join(VARIANTS)})")
    return _plan(problem, engine=variant, **options)


__all__ = ["VARIANTS", "BaselineEngine", "plan_baseline"]
