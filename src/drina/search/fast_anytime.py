"""The fast engine's anytime driver: ARA*'s weight schedule, the bound each iteration proves, its time.

After the first solution the anytime mode lowers the weight
(:func:`next_weight`) and restarts the loop from OPEN and INCONS
(:func:`drina.search.fast_kernels.ara_restart`); each iteration that ends
proves a suboptimality bound (:func:`bound_of`) when the heuristic is
consistent for the cost (:func:`admissible`).  The search loop and these
rules meet in :meth:`drina.search.fast.FastEngine._iterations`.
"""

from __future__ import annotations

import math
from typing import Any

from drina.search import fast_kernels as K
from drina.search.base import Budget

#: (heuristic, cost) pairs whose heuristic is consistent (hence admissible) for that cost model.
CONSISTENT = {("paper", "paper")}

#: The anytime mode stops improving this share of its time (at most SHORTCUT_RESERVE_MAX_S) before its
#: deadline, for shortcutting the final path.
SHORTCUT_RESERVE = 0.05
SHORTCUT_RESERVE_MAX_S = 1.0


def admissible(heuristic: str, cost: str) -> bool:
    """Whether ``heuristic`` never overestimates the remaining ``cost`` (and is consistent)."""
    return (heuristic, cost) in CONSISTENT


def prunes(heuristic: str, cost: str) -> bool:
    """Whether h (in the improvement phase) never overestimates the cost, so that states may be pruned by it.

    The paper's pair is consistent; the module heuristic without its angle
    term is the sum of each module's free-space distance to its goal, which
    no path of the modules can beat, up to the field's discretisation (a
    16-connected grid, interpolated bilinearly): so for module travel the
    pruning is a close approximation, and the stats claim no bound for it.
    """
    return admissible(heuristic, cost) or (heuristic, cost) == ("modules", "travel")


def next_weight(w: float) -> float:
    """The weight schedule: halve the excess over 1, then 1."""
    nxt = 1.0 + (w - 1.0) / 2.0
    return 1.0 if nxt < 1.1 else nxt


def bound_of(st: K.SearchState, weight: float, cost: float) -> float:
    """The suboptimality bound that ARA*'s OPEN and INCONS prove for a path of ``cost`` (h consistent)."""
    lb = float(K.lower_bound_open(st))
    return 1.0 if lb >= cost else min(weight, cost / lb) if lb > 0 else weight


def improvement_deadline(budget: Budget, now: float, shortcut: bool) -> float:
    """When the ARA* iterations must stop: this segment's share of the time left, less the shortcut's reserve."""
    deadline = now + budget.share_left(now)
    if shortcut:
        deadline -= min(SHORTCUT_RESERVE_MAX_S, SHORTCUT_RESERVE * (deadline - now))
    return deadline


def without_angle_term(spec: K.Spec, heuristic: str) -> K.Spec | None:
    """For the improvement phase: the module heuristic's angle term overestimates module travel, so drop it.

    Returns the spec without it, or None when there is none to drop (then h need not be computed again)."""
    if heuristic != "modules" or spec.frame.angle_coef <= 0:
        return None
    return spec._replace(frame=spec.frame._replace(angle_coef=0.0))


def improved(improvements: list[dict[str, Any]], cost: float, bound: float | None) -> bool:
    """Whether an iteration's path (``cost``, proving ``bound``) improves on the best one so far."""
    if not improvements:
        return True
    best = improvements[-1]
    return cost < best["cost"] - 1e-9 or (bound is not None and bound < (best["bound"] or math.inf))
