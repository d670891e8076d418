"""The anytime mode's improvements beyond ARA*: tube refinement and split re-planning (methods of the fast engine).

:class:`Improvements` is a part of :class:`drina.search.fast.FastEngine`:
its methods use the engine's own search, shortcutting and costs.
"""

from __future__ import annotations

import copy
import time
from typing import Any

import numpy as np
from numpy.typing import NDArray

from drina.kinematics import module_centres
from drina.search import fast_kernels as K
from drina.search.base import SOLVED, Budget
from drina.search.fast_state import _resume, _start_search
from drina.search.fast_tube import path_tube
from drina.search.lattice import Lattice
from drina.world.fast_geometry import Geo, make_work

#: Tube refinement (anytime mode): the tube's starting radius (grid cells) and angle half-width (angle steps), ...
REFINE_RADIUS = 1
REFINE_HALFWIDTH = 1
#: ... the weight of its searches, and the most rounds it runs.
REFINE_WEIGHT = 1.5
REFINE_MAX_ROUNDS = 12
#: ... and its share of the anytime mode's improvement time (the rest goes to ARA*).
REFINE_SHARE = 0.5

#: Split re-planning (``split: true``, anytime mode): its share of the improvement time, ...
SPLIT_SHARE = 0.5
#: ... and each half gets a share of the time left that follows its cost, but at least this much.
SPLIT_MIN_TIME_SHARE = 0.25


class Improvements:
    """Tube refinement and split re-planning, for the fast engine's anytime mode."""

    def _split_halves(self, lattice: Lattice, keys: NDArray[np.int64], stats: dict[str, Any], deadline: float,
                      budget: Budget, segment: int, reverse: bool) -> NDArray[np.int64]:
        """Plan the two halves of a path again, each from its middle outwards; the joined path if cheaper.

        A search's path is worst near its own start: there the heuristic
        pulls every module towards a goal far away, and a weighted search
        follows it with no regard for how the start's shape has to change;
        near its goal the heuristic fields guide each module to its place.
        So the path is split at the state ``m`` in the middle of its cost
        (:meth:`_split_state`), and a reverse search from ``m`` to the
        segment's start plans the first half (the start's shape now at that
        search's goal end), then a forward search from ``m`` to the goal the
        second.  Each is this engine's own search (anytime mode, seeding,
        shortcutting and tube refinement as set; no split of its own), with
        a share of the time to ``deadline`` that follows its half's cost (at
        least SPLIT_MIN_TIME_SHARE); the first half's unused time goes to the
        second.  The halves are joined at ``m``, the joined path shortcut,
        and kept when cheaper.  ``keys`` and the result are in the search's
        order (``reverse``: from the segment's goal).  The stats get
        ``split``.
        """
        t0 = time.perf_counter()
        drive = np.ascontiguousarray(keys[::-1]) if reverse else keys
        before = self._path_cost(lattice, None, drive)
        m = self._split_state(lattice, drive)
        info: dict[str, Any] = {"state": m, "states": int(len(drive)), "cost_before": before, "halves": [],
                                "expansions": 0, "generated": 0, "loop_s": 0.0}
        best, best_cost = drive, before
        eng = copy.copy(self)  # shares the map's preparation
        eng.split = False
        paths: list[NDArray[np.int64]] = []
        if m is not None:
            mid = tuple(int(v) for v in drive[m])
            share = self._path_cost(lattice, None, drive[:m + 1]) / before if before > 0 else 0.5
            share = min(max(share, SPLIT_MIN_TIME_SHARE), 1.0 - SPLIT_MIN_TIME_SHARE)
            ends = (tuple(int(v) for v in drive[0]), tuple(int(v) for v in drive[-1]))
            for half, end in enumerate(ends):
                now = time.perf_counter()
                if now >= deadline or budget.expansions <= 0:
                    break
                sub = Budget(deadline=now + share * (deadline - now) if half == 0 else deadline,
                             expansions=budget.expansions, started=budget.started, on_progress=budget.on_progress,
                             progress_every=budget.progress_every)
                # the first half from m back to the start, tested the way the robot drives it
                res = _resume(eng._search(lattice, mid, end, sub, segment, reverse=half == 0))
                spent = budget.expansions - sub.expansions
                budget.expansions = sub.expansions
                info["expansions"] += spent
                info["generated"] += res.generated
                info["loop_s"] += float(res.stats.get("loop_s", 0.0))
                info["halves"].append({"direction": "reverse" if half == 0 else "forward", "status": res.status,
                                       "expansions": spent,
                                       "cost": res.stats.get("cost_value") if res.status == SOLVED else None,
                                       "stopped": res.stats.get("stopped"),
                                       "time_s": round(time.perf_counter() - now, 6)})
                if res.status != SOLVED:
                    break
                paths.append(np.ascontiguousarray(res.path[::-1]) if half == 0 else res.path)
        if len(paths) == 2:
            joined = np.ascontiguousarray(np.concatenate([paths[0], paths[1][1:]]))
            if self._shortcuts(lattice, joined):
                joined = self._shortcut(lattice, self._prepare(lattice).geo, make_work(lattice.robot.modules),
                                        joined, {}, budget.deadline)
            info["joined_cost"] = cost = self._path_cost(lattice, None, joined)
            if cost < best_cost - 1e-9 * max(1.0, best_cost):
                best, best_cost = joined, cost
        info["cost_after"] = best_cost
        info["loop_s"] = round(info["loop_s"], 6)
        info["time_s"] = round(time.perf_counter() - t0, 6)
        stats["split"] = info
        stats["cost_value"] = best_cost
        return np.ascontiguousarray(best[::-1]) if reverse else best

    def _split_state(self, lattice: Lattice, keys: NDArray[np.int64]) -> int | None:
        """Where :meth:`_split_halves` splits a path: the inner state nearest the middle of its cost (None: none)."""
        cum = np.cumsum([0.0] + [self._path_cost(lattice, None, keys[k - 1:k + 1]) for k in range(1, len(keys))])
        if len(keys) < 3 or cum[-1] <= 0:
            return None
        return int(np.clip(np.argmin(np.abs(cum - cum[-1] / 2)), 1, len(keys) - 2))

    def _tube_search(self, lattice: Lattice, spec: K.Spec, geo: Geo, work: Any, keys: NDArray[np.int64],
                     radius: int, halfwidth: int, deadline: float, budget: Budget,
                     ) -> tuple[NDArray[np.int64] | None, int, str, float]:
        """Search again from the start of the path ``keys`` (lattice rows) to its end, inside a tube about it.

        Same lattice, moves, tests, cost, heuristic (with its angle term) and
        queues as the first search, weight :data:`REFINE_WEIGHT`; only states
        in :func:`path_tube` are generated.  Returns (the path or None,
        expansions, why it ended: "solved", "exhausted", "time", "memory" or
        "expansions", seconds).
        """
        t0 = time.perf_counter()
        tube_c, tube_h = path_tube(lattice, keys, radius, halfwidth)
        fparams = spec.fparams.copy()
        # the angle term back (the anytime mode drops it): without it the searches lose their way here
        fparams[K.P_ANGLE_COEF] = self._angle_coef(lattice)
        tspec = spec._replace(tube_c=tube_c, tube_h=tube_h, fparams=fparams)
        start_c = np.ascontiguousarray(keys[0], dtype=np.int64)
        x, y, q = lattice.states(start_c[None, :])
        centres0 = module_centres(lattice.robot, x[0], y[0], q[0])
        h0 = float(K.heuristic(tspec, start_c, centres0, lattice.heading_steps))
        queues = 2 if self._use_straight_queue(lattice.robot) else 1
        st = _start_search(tspec, geo, work, start_c, centres0, h0, REFINE_WEIGHT, queues)
        chunk = 256
        while True:
            if time.perf_counter() >= deadline:
                why = "time"
                break
            if st.ctr[K.C_EXP] >= budget.expansions:
                why = "expansions"
                break
            limit = min(budget.expansions, int(st.ctr[K.C_EXP]) + chunk)
            code, grown, chunk = self._chunk(st, tspec, geo, work, limit, chunk, False, self.lazy_steps,
                                             self.max_memory)
            if code == K.NEED_ROOM:
                if grown is None:
                    why = "memory"
                    break
                st = grown
            elif code == K.SOLVED:
                why = "solved"
                break
            elif code == K.EXHAUSTED:
                why = "exhausted"
                break
        expansions = int(st.ctr[K.C_EXP])
        budget.expansions -= expansions
        took = time.perf_counter() - t0
        if why != "solved":
            return None, expansions, why, took
        return K.decode_many(tspec, K.path_nodes(st, int(st.ctr[K.C_GOAL]))), expansions, why, took

    def _refine(self, lattice: Lattice, spec: K.Spec, geo: Geo, work: Any, keys: NDArray[np.int64],
                stats: dict[str, Any], deadline: float, budget: Budget) -> NDArray[np.int64]:
        """Improve a solution by tube searches (:meth:`_tube_search`) and shortcutting, until the deadline.

        Each round searches a tube about the best path so far; a cheaper path
        (after shortcutting) becomes the best and the next tube is built about
        it, with the starting width; when a round finds nothing cheaper, the
        next one widens the tube.  The stats list each round.
        """
        best = keys
        best_cost = self._path_cost(lattice, None, keys)
        radius, halfwidth = REFINE_RADIUS, REFINE_HALFWIDTH
        rounds: list[dict[str, Any]] = []
        loop_s = 0.0
        while time.perf_counter() < deadline and budget.expansions > 0 and len(rounds) < REFINE_MAX_ROUNDS:
            t0 = time.perf_counter()
            path, expansions, why, took = self._tube_search(lattice, spec, geo, work, best, radius, halfwidth,
                                                            deadline, budget)
            loop_s += took
            cost = None
            if path is not None:
                if self._shortcuts(lattice, path):
                    path = self._shortcut(lattice, geo, work, path, {}, deadline, spec.fparams[K.P_REVERSE] != 0.0)
                cost = self._path_cost(lattice, None, path)
            rounds.append({"radius": radius, "halfwidth": halfwidth, "ended": why, "expansions": expansions,
                           "cost": cost, "time_s": round(time.perf_counter() - t0, 6)})
            if cost is not None and cost < best_cost - 1e-9 * max(1.0, best_cost):
                best, best_cost = path, cost
                radius, halfwidth = REFINE_RADIUS, REFINE_HALFWIDTH
            elif why in ("exhausted", "solved"):
                radius, halfwidth = 2 * radius, 2 * halfwidth
            else:
                break  # out of time, memory or expansions
        stats["refine"] = {"rounds": rounds, "cost_before": self._path_cost(lattice, None, keys),
                           "cost_after": best_cost, "expansions": sum(r["expansions"] for r in rounds),
                           "loop_s": round(loop_s, 6)}
        stats["cost_value"] = best_cost
        return best
