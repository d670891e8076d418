"""What a search reports about itself: the keys of a segment's stats (the plan file's ``stats.segments[]``)."""

from __future__ import annotations

from typing import Any, TypedDict


class SegmentStats(TypedDict, total=False):
    """A fast-engine segment's statistics (JSON-ready; docs/engines.md, "Statistics", says what each means)."""

    weight: float
    heuristic: str
    cost: str
    successors: str
    moves: int
    anytime: bool
    admissible: bool
    h_start: float
    prepare_s: float
    queues: int
    lazy_steps_dropped_at: int
    stopped: str
    loop_s: float
    nodes: int
    state_tests: int
    step_tests: int
    memory_mb: float
    search_s: float
    optimal: bool
    final_weight: float
    cost_value: float
    bound: float | None
    improvements: list[dict[str, Any]]
    weights_completed: list[float]
    shortcut: dict[str, Any]
    search: str
    searches: dict[str, dict[str, Any]]
