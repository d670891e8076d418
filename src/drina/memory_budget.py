"""Memory budgets: estimate a large allocation before making it, and refuse one that would pass the cap.

Every estimate here is a deliberate over-estimate of the arrays the work
allocates (grid cells x bytes per cell, image pixels, plan states x modules,
figure pixels).  An input whose estimate passes ``max_memory_gb`` (default
:data:`DEFAULT_MAX_MEMORY_GB`, for plan as for plot, animate and view) is
refused with one line naming the field and the estimate, before anything big
is allocated.
"""

from __future__ import annotations

import math
from typing import Any

from drina.errors import InputError

DEFAULT_MAX_MEMORY_GB = 1.5
#: The range max_memory_gb may take (GB).
MAX_MEMORY_RANGE = (0.01, 1024.0)

#: Successor-set sizes by name (rows of drina.search.lattice's sets), for the moves table's estimate.
_SUCCESSORS = {
    "paper": lambda n: 5 * 3**n - 1,
    "diagonal": lambda n: 9 * 3**n - 1,
    "single": lambda n: 10 * n + 4,
    "local": lambda n: 30 * n - 16,
}


def max_memory_gb(value: Any, *, field: str = "planner.max_memory_gb", file: str = "") -> float:
    """A checked ``max_memory_gb`` (None: the default)."""
    if value is None:
        return DEFAULT_MAX_MEMORY_GB
    lo, hi = MAX_MEMORY_RANGE
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (lo <= value <= hi):
        raise InputError(f"must be a number from {lo:g} to {hi:g} (GB), got {value!r}", field=field, file=file)
    return float(value)


def human(nbytes: float) -> str:
    """``1.2 GB``, ``340 MB``, ``3.4e+12 GB`` ..."""
    if nbytes >= 1e9:
        gb = nbytes / 1e9
        return f"{gb:.1f} GB" if gb < 100 else f"{gb:,.0f} GB" if gb < 1e6 else f"{gb:.2g} GB"
    return f"{max(nbytes / 1e6, 0.1):.0f} MB" if nbytes >= 1e6 else f"{nbytes / 1e3:.0f} kB"


def check(estimate: float, *, what: str, field: str, file: str = "", limit_gb: float = DEFAULT_MAX_MEMORY_GB) -> None:
    """Raise InputError when ``estimate`` bytes pass ``limit_gb``."""
    if not math.isfinite(estimate) or estimate > limit_gb * 1e9:
        raise InputError(f"{what} would need about {human(estimate)} of memory, more than max_memory_gb = {limit_gb:g} "
                         f"allows", field=field, file=file)


def _count(v: float) -> str:
    return f"{v:.0f}" if v < 1e9 else f"{v:.3g}"


#: Bytes per lattice position of a map's preparation: clearance, masks, their labels and module 1's field.
PREP_BYTES_PER_CELL = 22.0
#: Bytes per position and module of the anytime refinement's path tube (four integer tables).
TUBE_BYTES_PER_CELL = 32.0


def grid_bytes(nx: float, ny: float, modules: int) -> float:
    """Bytes the engines allocate per grid of ``nx`` x ``ny`` positions for ``modules`` modules, everything counted.

    Clearance, masks, labels and the module-1 field (22 bytes a cell), one
    distance field per module (8 n) and the path tube's four integer tables (32 n).
    """
    return prep_bytes(nx, ny, modules, tube=True) + field_bytes(nx, ny, modules)


def prep_bytes(nx: float, ny: float, modules: int = 0, *, tube: bool = False) -> float:
    """Bytes of a grid's preparation (see PREP_BYTES_PER_CELL), and of the path tube with ``tube``."""
    return float(nx) * float(ny) * (PREP_BYTES_PER_CELL + (TUBE_BYTES_PER_CELL * modules if tube else 0.0))


def field_bytes(nx: float, ny: float, modules: int) -> float:
    """Bytes of one goal's module fields on a field grid of ``nx`` x ``ny`` cells."""
    return float(nx) * float(ny) * 8.0 * modules


def check_problem(problem: Any, *, successors: str | None = None, limit_gb: float = DEFAULT_MAX_MEMORY_GB,
                  grid: float | None = None) -> None:
    """Refuse a problem whose grid, heading tables or successor table would pass the memory cap.

    ``grid`` is what the engine will allocate for the map's grids (bytes; an
    engine that plans in windows of a big map knows it), else every grid
    array over the whole map (:func:`grid_bytes`).
    """
    world, robot, file = problem.world, problem.robot, problem.source
    res = world.resolution
    nx, ny = math.floor(world.width / res + 1e-9) + 1, math.floor(world.height / res + 1e-9) + 1
    from drina.search.window import WINDOW_MIN_CELLS  # (which imports this module)

    big = nx * ny > WINDOW_MIN_CELLS
    check(grid_bytes(nx, ny, robot.modules) if grid is None else grid, field="map.resolution", file=file,
          limit_gb=limit_gb, what=f"a grid of {_count(nx)} x {_count(ny)} positions at resolution {res:g}"
          + (" (planned in windows: the largest first window about a leg)" if grid is not None and big else ""))
    steps = 360.0 / problem.angle_step
    check(steps * robot.modules * 16.0, field="planner.angle_step", file=file, limit_gb=limit_gb,
          what=f"{steps:.3g} heading steps")
    rows = _SUCCESSORS.get(successors or "", None)
    if rows is not None:
        n = robot.modules
        count = rows(n)
        check(float(count) * (2 + n) * 8.0 * 3, field="robot.modules", file=file, limit_gb=limit_gb,
              what=f"the {successors!r} successor set for {n} modules ({float(count):.3g} moves)")
