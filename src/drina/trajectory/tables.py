"""The trajectory as a table: ``TRAJ.csv`` and ``TRAJ.json`` (format ``drina-trajectory/1``, see docs/formats.md).

Both hold the same rows, one per sample, with the columns of :func:`columns`.
Files are written atomically (a temporary file in the same folder, then
renamed over the target).
"""

from __future__ import annotations

import csv
import io
import json
import os
import tempfile
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from drina.trajectory.model import Trajectory

TRAJECTORY_FORMAT = "drina-trajectory/1"

#: Units of the columns, by column name (``m{i}_...`` stands for every module).
UNITS = {
    "t": "s", "x": "cm", "y": "cm", "q": "deg",
    "m_x": "cm", "m_y": "cm", "m_yaw": "deg", "m_vx": "cm/s", "m_vy": "cm/s", "m_wz": "deg/s", "m_w": "rad/s",
}


def columns(modules: int) -> list[str]:
    """``t, x, y, q1..qn``, then per module ``m{i}_x, m{i}_y, m{i}_yaw, m{i}_vx, m{i}_vy, m{i}_wz, m{i}_w1..m{i}_w4``."""
    names = ["t", "x", "y"] + [f"q{j}" for j in range(1, modules + 1)]
    for i in range(1, modules + 1):
        names += [f"m{i}_{k}" for k in ("x", "y", "yaw", "vx", "vy", "wz")] + [f"m{i}_w{w}" for w in range(1, 5)]
    return names


def rows(traj: Trajectory) -> NDArray[np.float64]:
    """The table: one row per sample, the columns of :func:`columns`."""
    m = traj.modules
    per_module = np.concatenate(
        (m.centre, m.yaw[..., None], m.velocity, m.yaw_rate[..., None], m.wheels), axis=-1
    )  # (N, n, 10)
    return np.column_stack((traj.t, traj.configs, per_module.reshape(len(traj.t), -1)))


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _write_atomic(path: Path, text: str) -> Path:
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent or ".")
    try:
        with os.fdopen(fd, "w", newline="") as f:
            f.write(text)
        os.chmod(tmp, 0o666 & ~_umask())  # as an ordinary new file (mkstemp makes it private)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_csv(traj: Trajectory, path: str | Path) -> Path:
    """Write the table as CSV with a header row (numbers to 6 decimals)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns(traj.configs.shape[1] - 2))
    for row in np.round(rows(traj), 6):
        w.writerow([_num(v) for v in row])
    return _write_atomic(Path(path), buf.getvalue())


def to_dict(traj: Trajectory, *, scenario: str = "", source: str = "", plan_file: str = "") -> dict[str, Any]:
    """The ``drina-trajectory/1`` document."""
    n = traj.configs.shape[1] - 2
    return {
        "format": TRAJECTORY_FORMAT,
        "scenario": scenario,
        **({"source": source} if source else {}),
        **({"plan": plan_file} if plan_file else {}),
        "modules": n,
        "limits": asdict(traj.drive.limits),
        "wheels": asdict(traj.drive.wheels),
        "units": UNITS,
        "duration": round(traj.duration, 6),
        "rate": traj.rate,
        "summary": traj.summary,
        "columns": columns(n),
        "samples": [[_num(v) for v in row] for row in np.round(rows(traj), 6)],
    }


def write_json(traj: Trajectory, path: str | Path, **meta: str) -> Path:
    """Write the ``drina-trajectory/1`` document (see :func:`to_dict` for ``meta``)."""
    return _write_atomic(Path(path), json.dumps(to_dict(traj, **meta), separators=(",", ":")) + "\n")


def _num(v: float) -> float | int:
    v = float(v)
    return int(v) if v == int(v) and abs(v) < 2**53 else v
