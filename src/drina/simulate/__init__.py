"""``drina simulate``: drive a mission among obstacles that are unknown until sensed, or that move.

- :mod:`~drina.simulate.obstacles`: moving obstacles' motion, the sensor, a scenario's hidden parts;
- :mod:`~drina.simulate.fields`: reading them from a scenario file;
- :mod:`~drina.simulate.sensing`: what is known when;
- :mod:`~drina.simulate.route`: a plan being driven, its timing and its conflicts;
- :mod:`~drina.simulate.drive`: the drive loop (:func:`simulate`);
- :mod:`~drina.simulate.check`: the independent check of a run against the true map;
- :mod:`~drina.simulate.commands`: the command line.
"""

from __future__ import annotations

from typing import Any


def simulate(problem: Any, **options: Any) -> Any:
    """See :func:`drina.simulate.drive.simulate` (imported on first use)."""
    from drina.simulate.drive import simulate as run

    return run(problem, **options)
