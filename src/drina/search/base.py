"""What every engine shares: the search budget, the result of one segment, progress, the weight check."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

SOLVED = "solved"
NO_PATH = "no_path"
LIMIT_REACHED = "limit_reached"


@dataclass
class Progress:
    """A snapshot of a running search, handed to a progress callback."""

    expansions: int
    generated: int
    best_h: float
    elapsed: float
    segment: int = 0
    #: what the engine is doing: ``preparing`` (the map's and the goal's fields), ``searching`` or ``improving``
    phase: str = "searching"
    #: the phase's own figures in a few words (the field being made and its cells, the best cost so far)
    detail: str = ""


ProgressCallback = Callable[[Progress], None]


@dataclass
class Budget:
    """What a mission may still spend: a wall-clock deadline and a number of expansions."""

    deadline: float
    expansions: int
    started: float = field(default_factory=time.perf_counter)
    on_progress: ProgressCallback | None = None
    progress_every: float = 0.5
    #: Segments of the mission still to plan, this one included (set by the planner; lets an
    #: anytime engine leave time for the later segments).
    segments_left: int = 1

    @classmethod
    def of(cls, time_limit: float, max_expansions: int, on_progress: ProgressCallback | None = None) -> Budget:
        now = time.perf_counter()
        return cls(deadline=now + time_limit, expansions=max_expansions, started=now, on_progress=on_progress)

    def share_left(self, now: float) -> float:
        """This segment's share of the time left at ``now``: what remains over the segments still to plan."""
        return max(0.0, self.deadline - now) / max(1, self.segments_left)


@dataclass
class SegmentResult:
    """How one segment's search ended; ``path`` holds lattice keys from start to goal."""

    status: str
    path: NDArray[np.int64]
    expansions: int
    generated: int
    message: str = ""
    stats: dict = field(default_factory=dict)
