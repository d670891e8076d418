"""The Plan result and its JSON file (format ``drina-plan/1``, see docs/formats.md)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from drina.costs import module_travel, paper_g
from drina.errors import InputError
from drina.kinematics import module_corners
from drina.robot import Robot

PLAN_FORMAT = "drina-plan/1"


@dataclass
class Plan:
    """A planner's answer: status, states from start to last goal, costs and statistics.

    ``xs``, ``ys`` have shape ``(T,)`` and ``qs`` ``(T, n)``; ``segments`` holds
    ``(goal index, first state, last state)`` for each goal reached.  The costs
    are always recomputed from the states, never carried over from a search.
    """

    scenario: str
    status: str
    robot: Robot
    xs: NDArray[np.float64]
    ys: NDArray[np.float64]
    qs: NDArray[np.float64]
    segments: list[tuple[int, int, int]] = field(default_factory=list)
    message: str = ""
    stats: dict[str, Any] = field(default_factory=dict)
    problem: Any = field(default=None, repr=False, compare=False)
    #: Where the scenario came from (an absolute file path), so that a reader of
    #: the plan file can find the map again; filled from ``problem`` if empty.
    source: str = ""

    def __post_init__(self) -> None:
        if not self.source and self.problem is not None and getattr(self.problem, "source", ""):
            self.source = str(Path(self.problem.source).resolve())

    @property
    def solved(self) -> bool:
        return self.status == "solved"

    def __len__(self) -> int:
        return int(len(self.xs))

    @property
    def cost(self) -> dict[str, float]:
        if not len(self.xs):
            return {"module_travel": 0.0, "paper_g": 0.0}
        return {
            "module_travel": module_travel(self.robot, self.xs, self.ys, self.qs),
            "paper_g": paper_g(self.robot, self.xs, self.ys, self.qs),
        }

    def corners(self) -> NDArray[np.float64]:
        """Every state's module squares: shape ``(T, n, 4, 2)``."""
        return module_corners(self.robot, self.xs, self.ys, self.qs)

    # -- JSON ------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        corners = self.corners() if len(self.xs) else np.zeros((0, self.robot.modules, 4, 2))
        states = [
            {
                "x": _num(x),
                "y": _num(y),
                "q": [_num(v) for v in q],
                "modules": np.round(c, 6).tolist(),
            }
            for x, y, q, c in zip(self.xs, self.ys, self.qs, corners, strict=True)
        ]
        cost = {k: round(v, 6) for k, v in self.cost.items()}
        return {
            "format": PLAN_FORMAT,
            "scenario": self.scenario,
            **({"source": self.source} if self.source else {}),
            "status": self.status,
            "message": self.message,
            "robot": self.robot.describe(),
            "cost": cost,
            "stats": self.stats,
            "segments": [{"goal": g, "first_state": a, "last_state": b} for g, a, b in self.segments],
            "states": states,
        }

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), separators=(",", ":"))

    def save(self, path: str | Path) -> Path:
        """Write the plan file atomically (a temporary file renamed over ``path``: a failure leaves it untouched)."""
        from drina.io_safety import write_text_atomic

        return write_text_atomic(path, self.to_json() + "\n")

    @classmethod
    def from_dict(cls, data: dict[str, Any], *, file: str = "", max_memory_gb: float | None = None) -> Plan:
        """A Plan from a plan file's JSON object, every field checked (see :mod:`drina.plan_file`)."""
        from drina.memory_budget import max_memory_gb as checked_gb
        from drina.plan_file import plan_fields

        try:
            return cls(**plan_fields(data, max_memory_gb=checked_gb(max_memory_gb)))
        except InputError as exc:
            raise exc.located(file=file) from None

    # -- pictures (drina.viz, imported on first use) ----------------------------
    def plot(self, path: str | Path, problem: Any = None, **options: Any) -> Path:
        """Draw the plan over its map into a PNG, SVG or PDF file (see :func:`drina.viz.plot_plan`)."""
        from drina.viz import plot_plan

        return plot_plan(self, path, problem=problem, **options)

    def animate(self, path: str | Path, problem: Any = None, **options: Any) -> Path:
        """Write a GIF (or MP4) of the robot moving (see :func:`drina.viz.animate_plan`)."""
        from drina.viz import animate_plan

        return animate_plan(self, path, problem=problem, **options)

    def write_viewer(self, path: str | Path, problem: Any = None, **options: Any) -> Path:
        """Write the self-contained interactive HTML viewer (see :func:`drina.viz.write_viewer`)."""
        from drina.viz import write_viewer

        return write_viewer(self, path, problem=problem, **options)

    @classmethod
    def load(cls, path: str | Path, *, max_memory_gb: float | None = None) -> Plan:
        """Read a plan file (safely: see :mod:`drina.plan_file`)."""
        from drina.memory_budget import max_memory_gb as checked_gb
        from drina.plan_file import read_plan_file

        return cls(**read_plan_file(path, max_memory_gb=checked_gb(max_memory_gb)))


def _num(v: float) -> float | int:
    v = float(v)
    r = round(v, 9)
    if math.isfinite(r) and r == int(r):
        return int(r)
    return r
