"""Both directions at once: a segment searched from its start and from its goal, in turns of a fixed amount of work.

A confined start and a confined goal are each hard for the search that
begins there and easy for the one that ends there, so the pair turns each
direction's slow cases into the other's quick ones.  Each search is the
fast engine's one-direction generator (:meth:`FastEngine._search`), paused
at each turn; this module only takes turns and keeps the accounts.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from drina.search.base import LIMIT_REACHED, Budget, SegmentResult
from drina.search.fast_state import _resume, _reversed
from drina.search.lattice import Lattice

if TYPE_CHECKING:
    from drina.search.fast import FastEngine


def both_ways(engine: FastEngine, lattice: Lattice, start: tuple[int, ...], goal: tuple[int, ...], budget: Budget,
              segment: int) -> SegmentResult:
    """Search from the start and from the goal at once, in turns of SLICE state and step tests each.

    Each search keeps its own state and half the memory cap.  The first
    path found wins, and in the anytime mode its search goes on improving
    it with the rest of the time; a search that exhausts its space, or
    finds a module that cannot reach its goal, proves that there is no
    path.  A confined start and a confined goal are each hard for the
    search that begins there and easy for the one that ends there (a
    weighted search's heuristic pulls every module towards its goal with
    no regard for how the start's shape must change), so the pair turns
    each direction's slow cases into the other's quick ones, at about
    twice the work of the better one.  Every expansion of both counts
    against the limits.
    """
    cap = engine.max_memory / 2
    ends = ((start, goal), (goal, start))
    runs: list = [None, None]  # each made when it first runs, so that it starts with the other's work counted
    spent = [0, 0]  # each search's expansions as of its last pause
    owed = [0, 0]  # the other's expansions since this one last ran
    started = [False, False]
    ended: list[SegmentResult | None] = [None, None]
    turn = 0
    while True:
        i = turn if ended[turn] is None else 1 - turn
        turn = 1 - i
        try:
            if not started[i]:
                runs[i] = engine._search(lattice, *ends[i], budget, segment, reverse=i == 1, pause=engine.anytime,
                                       sliced=True, mem_cap=cap, spent_before=owed[i])
            got = runs[i].send(owed[i]) if started[i] else next(runs[i])
        except StopIteration as stop:
            res = ended[i] = stop.value
            _owe(owed, i, res.expansions - spent[i])
            spent[i] = res.expansions
            if res.status != LIMIT_REACHED or not res.message.startswith("memory") or ended[1 - i] is not None:
                return _winner(runs, i, res, spent, ended, budget)
            continue  # out of its memory share: the other goes on alone
        started[i] = True
        owed[i] = 0
        _owe(owed, i, got.expansions - spent[i])
        spent[i] = got.expansions
        if got.keys is not None:  # the first path (anytime mode): improve it, the other search dropped
            _drop(runs, 1 - i, spent, ended, budget, lattice.dims)
            return _winner(runs, i, _resume(runs[i], owed[i]), spent, ended, budget)


def _drop(runs: list, t: int, spent: list[int], ended: list[SegmentResult | None], budget: Budget,
          dims: int) -> None:
    """Close search ``t`` (if still running) and take its expansions off the budget (a paused search has not)."""
    if ended[t] is None:
        if runs[t] is not None:
            runs[t].close()
        budget.expansions -= spent[t]
        ended[t] = SegmentResult("stopped", np.zeros((0, dims), dtype=np.int64), spent[t], 0)


def _owe(owed: list[int], i: int, n: int) -> None:
    """Search ``i`` made ``n`` more expansions: each other search takes them off its limit when it next runs."""
    for t in range(len(owed)):
        if t != i:
            owed[t] += n


def _winner(runs: list, i: int, res: SegmentResult, spent: list[int], ended: list[SegmentResult | None],
            budget: Budget) -> SegmentResult:
    """The segment's result from search ``i``'s, with the other's work counted (and its search closed)."""
    j = 1 - i
    _drop(runs, j, spent, ended, budget, res.path.shape[1] if res.path.ndim == 2 else 2)
    other = ended[j]
    assert other is not None
    names = ("forward", "reverse")
    res.stats["search"] = names[i]
    res.stats["searches"] = {names[i]: {"expansions": res.expansions, "ended": res.status, "won": True},
                             names[j]: {"expansions": other.expansions, "ended": other.status}}
    res.expansions += other.expansions
    res.generated += other.generated
    return _reversed(res) if i == 1 else res
