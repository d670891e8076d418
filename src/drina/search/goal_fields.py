"""The heuristic's distance fields toward each goal, made once per goal, and preparation's clock.

The fast engine's heuristic reads one distance field per module (and, for
``heuristic: paper``, module 1's 4-connected one) toward the goal of its
search.  :class:`FieldCache` makes them once per goal and keeps the last
:data:`FIELDS_KEPT` goals' (a segment's forward search needs its goal's, its
reverse search its start's, i.e. the previous goal's, which the previous
segment's forward search made).  On a big lattice the fields are bounded by
the mission (:data:`BOUNDED_FIELD_CELLS`), and on a big map (see
:mod:`drina.search.window`) the module fields are made on a grid
:func:`~drina.search.window.field_scale` times coarser than the lattice's,
over the cells whose block of lattice cells holds a point of the relaxed mask
(:func:`coarse_mask`).  :func:`check_time` is the deadline between
preparation steps (raising :class:`OutOfTime`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from drina.kinematics import module_centres
from drina.search.base import Budget, Progress
from drina.search.fields import FieldTimeout, distance_field
from drina.search.lattice import Lattice
from drina.search.window import field_scale, is_big


@dataclass
class GoalFields:
    """The heuristic's fields toward one goal (see :meth:`FieldCache.get`)."""

    lattice: Lattice
    field4: NDArray[np.float64]
    mfields: NDArray[np.float64]
    centres: NDArray[np.float64]
    #: up to which distance each module's field is exact (inf: everywhere; see BOUNDED_FIELD_CELLS)
    exact_to: NDArray[np.float64]
    #: the module fields' grid: where its point (0, 0) lies and its step (the lattice's, or coarser on a big map)
    grid: tuple[float, float, float] = (0.0, 0.0, 1.0)


#: How many goals' fields an engine keeps: a segment's two searches need its goal's and its start's (the
#: previous goal's), so that the next segment's reverse search finds its fields made.
FIELDS_KEPT = 2

#: On a lattice of more positions than this, each module's field stops once it has settled every cell within
#: FIELD_REACH[0] times the search's start centre's distance plus FIELD_REACH[1] module sides; the cells beyond
#: read that bound (a lower bound of their distance), so a short mission on a big floor makes a small field.
BOUNDED_FIELD_CELLS = 2_000_000
FIELD_REACH = (1.5, 10.0)


#: On a big map, a move of a module field into a *tight* cell (one that a module centre may be near but where no
#: lattice point within a cell has a single module's clearance, L/2: a gap a module cannot pass, which the
#: relaxed mask's res/sqrt2 of slack lets through) costs this many times its length.  Without it, a diagonal
#: gap of 13.6 cm between two boxes' corners (inflation 2, side 10) drew both searches of a 60 m mission into
#: it from either side until the time limit; with it the fields go round such gaps unless no way round is
#: shorter than the penalty, and no cell is lost (the fields stay finite wherever the relaxed mask reaches).
TIGHT_FACTOR = 100.0


class OutOfTime(Exception):
    """The time limit passed while preparing (caught by the search, which ends with ``limit_reached``)."""


def make_field(free: NDArray[np.bool_], si: list, sj: list, sd: list, res: float, neighbourhood: int,
               budget: Budget | None, what: str, probe: tuple[int, int] | None = None, side: float = 0.0,
               slow: NDArray[np.bool_] | None = None) -> tuple[NDArray[np.float64], float]:
    """A distance field (:func:`drina.search.fields.distance_field`), stopped by the budget's deadline.

    With ``probe`` it is bounded (see BOUNDED_FIELD_CELLS); returns the field and the distance it is exact to.
    ``slow`` cells cost TIGHT_FACTOR times their length.
    """
    try:
        return distance_field(free, np.array(si, dtype=np.int64), np.array(sj, dtype=np.int64),
                              np.array(sd, dtype=np.float64), res, neighbourhood,
                              None if budget is None else budget.deadline, probe=probe,
                              reach=(FIELD_REACH[0], FIELD_REACH[1] * side), slow=slow, slow_factor=TIGHT_FACTOR)
    except FieldTimeout:
        raise OutOfTime(what) from None


def check_time(budget: Budget | None, what: str, segment: int = 0, cells: float = 0.0,
               seconds_per_cell: float = 0.0) -> None:
    """Between preparation steps: stop past the deadline, or when the next step (``cells`` at an estimated
    ``seconds_per_cell``, for a step that cannot look at the clock itself) would end past it; and report the
    phase to the progress callback."""
    if budget is None:
        return
    now = time.perf_counter()
    if now + cells * seconds_per_cell >= budget.deadline:
        raise OutOfTime(what)
    if budget.on_progress is not None:
        budget.on_progress(Progress(0, 0, math.inf, now - budget.started, segment, phase="preparing",
                                    detail=f"{what}, {cells / 1e6:.1f} M cells" if cells else what))


def coarse_mask(mask: NDArray[np.bool_], k: int) -> NDArray[np.bool_]:
    """The cells of a grid ``k`` (odd) times coarser: cell ``I`` is free when a cell of ``mask`` within ``k // 2`` of
    ``k I`` (along each axis) is.  Every free cell of ``mask`` lies in the block of the coarse cell nearest to it,
    so a chain of free cells maps to a chain of free coarse cells (no passage is lost)."""
    if k == 1:
        return mask
    nx, ny = mask.shape
    h = k // 2
    cx, cy = -(-(nx - 1) // k) + 1, -(-(ny - 1) // k) + 1
    padded = np.zeros((cx * k, cy * k), dtype=np.bool_)
    padded[h:h + nx, h:h + ny] = mask
    return padded.reshape(cx, k, cy, k).any(axis=(1, 3))


def _dilated(mask: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """``mask`` grown by one cell (its 8 neighbours)."""
    out = mask.copy()
    out[1:] |= mask[:-1]
    out[:-1] |= mask[1:]
    rows = out.copy()
    out[:, 1:] |= rows[:, :-1]
    out[:, :-1] |= rows[:, 1:]
    return out


class FieldCache:
    """Each goal's fields, made on first use and kept for the next :data:`FIELDS_KEPT` - 1 goals."""

    def __init__(self, kept: int = FIELDS_KEPT) -> None:
        self.kept = kept
        self._made: dict[tuple, GoalFields] = {}  # by (lattice, goal, fields wanted); kept in use order
        self._coarse: tuple | None = None  # the last big map's field masks: (lattice, mask, slow)

    def get(self, lattice: Lattice, free1: NDArray[np.bool_], relaxed: NDArray[np.bool_], goal: tuple[int, ...],
            need_fields: bool, paper: bool, budget: Budget | None = None, segment: int = 0,
            start: tuple[int, ...] | None = None) -> GoalFields:
        """The heuristic's distance fields toward ``goal``, made once per goal (and kept for the next search).

        Module 1's 4-connected field over single-module free cells (the
        paper's heuristic, equation (8)'s inner A*) only for ``heuristic:
        paper``; with ``need_fields`` every module's 16-connected field to its
        goal centre over the relaxed mask.
        """
        key = (id(lattice), tuple(int(v) for v in goal), need_fields, paper)
        probes = self.probes(lattice, start)
        hit = self._made.pop(key, None)
        if hit is not None and hit.lattice is lattice and self.covers(lattice, hit, probes):
            self._made[key] = hit  # most recently used last
            return hit
        for other in [k for k, v in self._made.items() if v.lattice is not lattice]:
            del self._made[other]  # another lattice's (a window that grew, another map): not needed again
        while len(self._made) >= self.kept:  # before making new ones: never more than ``kept`` alive
            self._made.pop(next(iter(self._made)))
        robot = lattice.robot
        n = robot.modules
        nx, ny = lattice.grid_shape
        res = lattice.resolution
        goal_c = np.asarray(goal, dtype=np.int64)
        if paper:
            check_time(budget, "module 1's distance field", segment, nx * ny)
            gi, gj = goal[0] - lattice.ix_min, goal[1] - lattice.iy_min
            field4 = make_field(free1, [gi], [gj], [0.0], res, 4, budget, "module 1's distance field")[0]
        else:
            field4 = np.full((1, 1), np.inf)  # read by the paper's heuristic only (reachability uses labels4)
        gx_, gy_, gq = lattice.states(goal_c[None, :])
        centres = module_centres(robot, gx_[0], gy_[0], gq[0])
        x0 = lattice.origin.x + lattice.ix_min * res
        y0 = lattice.origin.y + lattice.iy_min * res
        scale = field_scale(lattice)
        fres = scale * res
        mask, slow = self.field_masks(lattice, free1, relaxed) if need_fields else (relaxed, None)
        # the paper's heuristic with one queue reads no module field (reachability uses the relaxed mask's labels)
        mfields = np.zeros((n, *mask.shape)) if need_fields else np.full((n, 2, 2), np.inf)
        exact_to = np.full(n, np.inf)
        for i, (cx, cy) in enumerate(centres if need_fields else ()):
            check_time(budget, f"distance field of module {i + 1} of {n}", segment, mask.size)
            fi, fj = (cx - x0) / fres, (cy - y0) / fres
            si, sj, sd = [], [], []
            for a in range(int(math.floor(fi)) - 1, int(math.floor(fi)) + 3):
                for b in range(int(math.floor(fj)) - 1, int(math.floor(fj)) + 3):
                    si.append(a)
                    sj.append(b)
                    sd.append(math.hypot(a - fi, b - fj) * fres)
            mfields[i], exact_to[i] = make_field(mask, si, sj, sd, fres, 16, budget,
                                             f"distance field of module {i + 1}", None if probes is None else probes[i],
                                             lattice.robot.side, slow)
        made = self._made[key] = GoalFields(lattice, field4, mfields, centres, exact_to, (x0, y0, fres))
        return made

    def field_masks(self, lattice: Lattice, free1: NDArray[np.bool_], relaxed: NDArray[np.bool_],
                    ) -> tuple[NDArray[np.bool_], NDArray[np.bool_] | None]:
        """The module fields' mask and its tight cells (see TIGHT_FACTOR): ``relaxed`` and none on a small map; on a
        big map (made once per lattice) the coarse_mask of ``relaxed`` and the coarse cells that hold a tight
        lattice point."""
        if not is_big(lattice):
            return relaxed, None
        if self._coarse is None or self._coarse[0] is not lattice:
            scale = field_scale(lattice)
            tight = relaxed & ~_dilated(free1)
            mask = coarse_mask(relaxed, scale)
            # a coarse cell with a tight point is tight, and so are its neighbours: a coarse cell holds both sides
            # of a gap, and a diagonal step between two of them would go round a single tight cell
            slow = coarse_mask(tight, scale)
            if scale > 1:
                slow = _dilated(slow)
            slow &= mask
            self._coarse = (lattice, mask, slow)
        return self._coarse[1], self._coarse[2]

    @staticmethod
    def probes(lattice: Lattice, start: tuple[int, ...] | None) -> list[tuple[int, int]] | None:
        """The field cells of the search's start centres, by which a big lattice's fields are bounded (else None)."""
        nx, ny = lattice.grid_shape
        if start is None or nx * ny <= BOUNDED_FIELD_CELLS:
            return None
        k = field_scale(lattice)
        fnx, fny = -(-(nx - 1) // k) + 1, -(-(ny - 1) // k) + 1
        x, y, q = lattice.states(np.asarray([start], dtype=np.int64))
        x0 = lattice.origin.x + lattice.ix_min * lattice.resolution
        y0 = lattice.origin.y + lattice.iy_min * lattice.resolution
        step = k * lattice.resolution
        return [(min(max(round((cx - x0) / step), 0), fnx - 1), min(max(round((cy - y0) / step), 0), fny - 1))
                for cx, cy in module_centres(lattice.robot, x[0], y[0], q[0])]

    @staticmethod
    def covers(lattice: Lattice, made: GoalFields, probes: list[tuple[int, int]] | None) -> bool:
        """Whether fields made for one search are exact far enough for a search from ``probes``."""
        if not np.isfinite(made.exact_to).any():
            return True
        if probes is None:
            return False
        for f, bound, (i, j) in zip(made.mfields, made.exact_to, probes, strict=True):
            if math.isfinite(bound) and not FIELD_REACH[0] * f[i, j] + FIELD_REACH[1] * lattice.robot.side <= bound:
                return False
        return True
