"""The fast engine's search state in Python's hands: starting it, growing its arrays, pausing a search.

The compiled loop (:mod:`drina.search.fast_kernels`) works in arrays that
Python owns and grows when the loop asks for room; a search from Python is
a generator that can pause at its turns and at its first solution.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Generator
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from drina.search import fast_kernels as K
from drina.search.base import SegmentResult
from drina.world.fast_geometry import Geo


@dataclass
class _Paused:
    """A search paused at its first solution (see :func:`drina.search.fast_pair.both_ways`)."""

    keys: NDArray[np.int64]  # the path, lattice coordinates
    expansions: int
    generated: int
    nbytes: int
    loop_s: float


def _resume(gen: Generator[_Paused, int, SegmentResult], spent: int = 0) -> SegmentResult:
    """Run a search generator to its end (resuming it with ``spent`` if it is paused)."""
    try:
        gen.send(spent) if inspect.getgeneratorstate(gen) == inspect.GEN_SUSPENDED else next(gen)
    except StopIteration as stop:
        return stop.value
    raise RuntimeError("a search paused twice")


def _reversed(res: SegmentResult) -> SegmentResult:
    """A reverse search's result as the forward segment's: the path from the start to the goal."""
    return SegmentResult(res.status, np.ascontiguousarray(res.path[::-1]), res.expansions, res.generated,
                         res.message, res.stats)


def _start_search(spec: K.Spec, geo: Geo, work: Any, start: NDArray[np.int64], centres: NDArray[np.float64],
                  h0: float, weight: float, queues: int) -> K.SearchState:
    """A new search state holding the start (lattice components ``start``, module ``centres``, its ``h0``)."""
    h2 = float(K.shape_heuristic(spec, start, centres)) if queues > 1 else 0.0
    nodes0 = 1 << 13
    st = K.new_state(nodes0, 2 * nodes0, 4 * nodes0, weight, queues, centres.shape[0])
    K.add_start(st, spec, geo, work, int(K.encode(spec, start)), h0, h2)
    return st


def _work(st: K.SearchState) -> int:
    """A search's work so far: its state and step tests."""
    return int(st.ctr[K.C_STATE_TESTS] + st.ctr[K.C_STEP_TESTS])


def _nbytes(st: K.SearchState) -> int:
    return sum(a.nbytes for a in st)


def _grow(st: K.SearchState, cap: float = math.inf, room: int = 0) -> K.SearchState | None:
    """The search state with room for ``room`` more nodes and queue entries (one expansion's children).

    Returns ``st`` itself, or None (with ``st`` unchanged but for dropped
    queue entries) when that would pass ``cap`` bytes.  When only the hash
    table is full (half its slots taken) and the nodes alone would fill at
    most a quarter of it, its BLOCKED entries are dropped (forgotten: such
    a state is tested again when it is next generated).
    Otherwise the arrays that are filling up double, in place
    (``ndarray.resize``): a copy would hold the old and the new arrays at
    once, half as much again as the cap at the last growth; nothing else
    holds a view of them between calls of the loop.  The hash table keeps
    at least four slots per node, except at the last growth that fits the
    cap, where two are enough.  When nothing more fits, the queues' stale
    entries are dropped instead, if that leaves a quarter of them free.
    """
    nodes = int(st.ctr[K.C_NODES])
    two = st.ctr[K.C_QUEUES] > 1
    heap = int(max(st.ctr[K.C_HEAP], st.ctr[K.C_HEAP2] if two else 0))
    N = len(st.nkey)
    Q = len(st.heap_f)
    H = len(st.htab)
    if _short_of_room(st, room) == K.ROOM_HASH and 4 * (nodes + room) <= H:
        # the BLOCKED entries fill it: drop them (a queue short of room too grows at the loop's next call)
        _rehash(st, nodes)
        return st
    newN = 2 * N if nodes > N // 2 else N
    newQ = 2 * Q if heap > Q // 2 else Q
    newH = H
    while newH < 4 * newN:
        newH *= 2
    if newN == N and newQ == Q and newH == H:
        newN, newQ, newH = 2 * N, 2 * Q, 2 * H
    node_arrays = (st.nkey, st.ng, st.nh, st.npar, st.nflag, st.incons, st.nh2, st.ncen, st.nmove)
    heap_arrays = (st.heap_f, st.heap_g, st.heap_n) + ((st.heap2_f, st.heap2_g, st.heap2_n)
                                                       if len(st.heap2_f) > 1 else ())

    def sizes(hash_slots: int) -> list[tuple[NDArray, int]]:
        return [(a, newN) for a in node_arrays] + [(a, newQ) for a in heap_arrays] + [(st.htab, hash_slots)]

    def total(grown: list[tuple[NDArray, int]]) -> int:
        return _nbytes(st) + sum((size - len(a)) * (a.nbytes // len(a)) for a, size in grown)

    grown = sizes(newH)
    if total(grown) > cap:
        # the last growth: the hash table as it is, if it stays at most half full (longer probes, twice the nodes)
        grown = sizes(H)
        if H < 2 * newN or total(grown) > cap:
            return _compacted(st, room)
        newH = H
    for a, size in grown:
        if size != len(a):
            # the loop initialises every node and heap entry it creates; resize fills the tail with zeros
            a.resize((size, *a.shape[1:]), refcheck=False)
    if newH != H:
        _rehash(st, nodes)
    return st


def _short_of_room(st: K.SearchState, room: int) -> int:
    """What the search loop would find short of room for ``room`` more children (:func:`K.short_of_room`)."""
    return int(K.short_of_room(st.ctr, len(st.nkey), len(st.heap_f), len(st.heap2_f), len(st.htab), room))


def _rehash(st: K.SearchState, nodes: int) -> None:
    """The hash table rebuilt from the nodes (its BLOCKED entries dropped)."""
    K.rehash(st.htab, st.nkey, nodes)
    st.ctr[K.C_BLOCKED] = 0


def _compacted(st: K.SearchState, room: int) -> K.SearchState | None:
    """The search state with its BLOCKED entries and its queues' stale entries dropped, if that makes room.

    Room as the loop counts it (:func:`K.short_of_room`), and the queues must
    come out at most three quarters full (else the next call would follow at once).
    """
    why = _short_of_room(st, room)
    if why == K.ROOM_NODES:
        return None
    if why == K.ROOM_HASH:
        _rehash(st, int(st.ctr[K.C_NODES]))
        if _short_of_room(st, room) == K.ROOM_HASH:
            return None  # the nodes alone fill the table
    K.compact_queues(st)
    if _short_of_room(st, room) != K.ROOM_OK:
        return None
    queues = [(st.ctr[K.C_HEAP], len(st.heap_f))]
    if st.ctr[K.C_QUEUES] > 1:
        queues.append((st.ctr[K.C_HEAP2], len(st.heap2_f)))
    if any(count > 0.75 * length for count, length in queues):
        return None
    return st
