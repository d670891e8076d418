"""What a run of ``drina simulate`` knew when, for the pictures: unknown obstacles faded until sensed, moving
obstacles where they were at each state's time, and the moments the robot replanned.

A run's plan file holds the states driven, ``stats.times`` (each state's
arrival and departure, seconds) and ``stats.events``; the obstacles come from
its scenario (the plan's ``source``).  A plan that is not such a run, or whose
scenario has no unknown or moving obstacles, has no overlay.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from shapely.geometry import Polygon

from drina.plan import Plan
from drina.problem import Problem

#: Drawing of unknown obstacles before they are sensed, and of moving ones.
UNSENSED_ALPHA = 0.22
MOVING_COLOUR = "#7a3e9d"
REPLAN_COLOUR = "#d62728"


@dataclass
class RunOverlay:
    """``unknown`` polygons with the state at which each was sensed (-1: never), ``moving`` obstacles' polygons
    at each state's time (``places[k][i]``: obstacle k at state i), ``times`` of the states (arrival, s),
    ``replans`` (states at which the robot replanned) and ``events`` (``(state, message)``)."""

    unknown: list[Polygon]
    sensed_at: list[int]
    places: list[list[Polygon]]
    moving_sensed_at: list[int]
    times: NDArray[np.float64]
    replans: list[int] = field(default_factory=list)
    events: list[tuple[int, str]] = field(default_factory=list)

    def known(self, k: int, state: int) -> bool:
        """Whether unknown obstacle ``k`` was known at ``state``."""
        return 0 <= self.sensed_at[k] <= state

    def last_event(self, state: int) -> str:
        """The message of the last event at or before ``state`` ("" if none)."""
        text = ""
        for s, message in self.events:
            if s > state:
                break
            text = message
        return text


def _sensed(events: list[dict], kind: str, count: int) -> list[int]:
    at = [-1] * count
    for e in events:
        if e.get("event") == "sensed" and e.get("kind") == kind and isinstance(e.get("obstacle"), int):
            k = e["obstacle"]
            if 0 <= k < count and at[k] < 0:
                at[k] = int(e.get("state", 0))
    return at


def run_overlay(plan: Plan, problem: Problem | None) -> RunOverlay | None:
    """The overlay of a simulated run (None when ``plan`` is not one or its scenario hides and moves nothing)."""
    stats: dict[str, Any] = plan.stats if isinstance(plan.stats, dict) else {}
    s = getattr(problem, "surroundings", None)
    times = stats.get("times")
    events = stats.get("events")
    if s is None or not isinstance(events, list) or not isinstance(times, list) or len(times) != len(plan):
        return None
    try:
        arrive = np.asarray([float(t[0]) for t in times], dtype=float)
    except (TypeError, ValueError, IndexError):
        return None
    events = [e for e in events if isinstance(e, dict)]
    places = [list(m.places(arrive)) if len(arrive) else [] for m in s.moving]
    replans = sorted({int(e.get("state", 0)) for e in events if e.get("event") == "replanned"})
    said = [(int(e.get("state", 0)), f"t = {float(e.get('t', 0.0)):.2f} s: {e.get('message', '')}") for e in events]
    return RunOverlay(list(s.unknown), _sensed(events, "unknown", len(s.unknown)), places,
                      _sensed(events, "moving", len(s.moving)), arrive, replans, said)
