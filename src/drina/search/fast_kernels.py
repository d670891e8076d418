"""Compiled (numba) parts of the fast engine: the A* loop, its hash table and heap, heuristic fields.

States are integer keys (mixed radix over ``ix, iy, k1..kn``).  All memory
lives in numpy arrays owned by Python (:class:`SearchState`), so that the
loop can run in chunks of expansions: between chunks Python checks the
deadline, reports progress and grows the arrays when the loop asks for room.

The loop is weighted A* with a closed set, extended to ARA* for the anytime
mode: a closed node whose ``g`` improves goes to an INCONS list instead of
being reopened, and :func:`ara_restart` rebuilds the open list from OPEN and
INCONS for the next, lower weight.  A weight iteration ends when the goal's
``g`` is at most the smallest ``f`` in the open list (for the first solution
that is the usual "goal popped").
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

from drina.compiled import borrowed, kernel
from drina.world.fast_geometry import (
    I_N,
    I_T,
    centres_blocked,
    centres_of,
    cumulative,
    fk,
    fk_centres,
    parent_bounds,
    state_clear,
    step_clear,
)

# node flags
CHECKED, VALID, CLOSED, INCONS, UNVERIFIED, HAVE, EAGER, EXPANDED = 1, 2, 4, 8, 16, 32, 64, 128
# (CLOSED: expanded in this ARA* iteration; EXPANDED: in any iteration, so its own path is checked)
# ctr slots
C_NODES, C_HEAP, C_EXP, C_GEN, C_GOAL, C_NINC, C_STATUS, C_HEAP2, C_QUEUES, C_STATE_TESTS, C_STEP_TESTS, C_BLOCKED = \
    range(12)
# (C_BLOCKED: hash entries of BLOCKED states)
#: The hash table's node for a state its module centres alone show blocked: such a state gets no node, only its
#: entry (which the table's spare slots hold; a rehash forgets them, and a state forgotten is tested again).
BLOCKED = -2
# fv slots
V_WEIGHT, V_BEST_H, V_GOAL_G, V_PRUNE = range(4)
# return codes
RUNNING, SOLVED, EXHAUSTED, NEED_ROOM, CHUNK_DONE = range(5)
#: short_of_room's answers
ROOM_OK, ROOM_NODES, ROOM_HASH, ROOM_QUEUE = range(4)
# heuristic and cost kinds
H_PAPER, H_MODULES = 0, 1
COST_PAPER, COST_TRAVEL = 0, 1

#: Everything the loop reads and writes (grown by Python when the loop returns NEED_ROOM).
SearchState = namedtuple(
    "SearchState",
    ["nkey", "ng", "nh", "npar", "nflag", "htab", "heap_f", "heap_g", "heap_n", "incons", "ctr", "fv",
     "nh2", "heap2_f", "heap2_g", "heap2_n", "ncen", "nmove"],
)

#: What the loop only reads: the moves, the lattice's bounds, the goal, the heuristic's fields.
Spec = namedtuple(
    "Spec",
    ["moves", "move_lin", "move_cost", "lo", "size", "stride", "goal", "goal_key", "hkind", "ckind",
     "field4", "mfields", "fparams", "shape_k", "tube_c", "tube_h"],
)
# Spec.tube_c, tube_h (nx, ny, n): a tube about a path (see in_tube), or arrays of shape (1, 1, n): no tube
# Spec.fparams slots
P_X0, P_Y0, P_RES, P_ANGLE_COEF, P_SHAPE_COEF, P_ALIGN, P_SIDE, P_REVERSE = range(8)
# (P_REVERSE: 1 when the search runs from the goal to the start; each step is then tested from the child to
# the parent, the direction the robot will drive it, since the execution model is not symmetric in time)


def new_state(nodes: int, heap: int, hash_slots: int, weight: float, queues: int = 1, modules: int = 2) -> SearchState:
    heap2 = heap if queues > 1 else 1
    return SearchState(
        np.zeros(nodes, dtype=np.int64), np.full(nodes, np.inf), np.zeros(nodes), np.full(nodes, -1, dtype=np.int64),
        np.zeros(nodes, dtype=np.uint8), np.full((hash_slots, 2), -1, dtype=np.int64),
        np.zeros(heap), np.zeros(heap), np.zeros(heap, dtype=np.int64), np.zeros(nodes, dtype=np.int64),
        np.array([0, 0, 0, 0, -1, 0, RUNNING, 0, queues, 0, 0, 0], dtype=np.int64), np.array([weight, np.inf, np.inf, np.inf]),
        np.zeros(nodes), np.zeros(heap2), np.zeros(heap2), np.zeros(heap2, dtype=np.int64),
        np.zeros((nodes, modules, 2)), np.full(nodes, -1, dtype=np.int64),
    )


# -- hash table -------------------------------------------------------------------
@kernel(inline=True)
def _hash(key, mask):  # noqa: ANN001, ANN202
    h = (key * 0x9E3779B97F4A7C15) & 0x7FFFFFFFFFFFFFFF
    return (h ^ (h >> 29)) & mask


@kernel(inline=True)
def _probe(htab, key, s, mask):  # noqa: ANN001, ANN202
    """From slot ``s`` on: the node of ``key`` (or -1) and its slot (or the empty slot where it would go)."""
    while True:
        k = htab[s, 0]
        if k == key:
            return htab[s, 1], s
        if k < 0:
            return -1, s
        s = (s + 1) & mask


@kernel
def hash_find(htab, key):  # noqa: ANN001, ANN201
    """The node of ``key`` (or -1) and its slot; a slot holds the key beside its node, so a probe reads one line."""
    mask = len(htab) - 1
    return _probe(htab, key, _hash(key, mask), mask)


@kernel
def hash_put(htab, slot, key, node):  # noqa: ANN001, ANN201
    htab[slot, 0] = key
    htab[slot, 1] = node


@kernel
def rehash(htab, nkey, count):  # noqa: ANN001, ANN201
    htab[:] = -1
    mask = len(htab) - 1
    for v in range(count):
        key = nkey[v]
        s = _hash(key, mask)
        while htab[s, 0] >= 0:
            s = (s + 1) & mask
        htab[s, 0] = key
        htab[s, 1] = v


# -- heap (min f, then max g) -----------------------------------------------------
@kernel(inline=True)
def _less(f1, g1, f2, g2):  # noqa: ANN001, ANN202
    return f1 < f2 or (f1 == f2 and g1 > g2)


@kernel
def heap_push(hf, hg, hn, size, f, g, node):  # noqa: ANN001, ANN201
    i = size
    while i > 0:
        p = (i - 1) >> 1
        if _less(f, g, hf[p], hg[p]):
            hf[i] = hf[p]
            hg[i] = hg[p]
            hn[i] = hn[p]
            i = p
        else:
            break
    hf[i] = f
    hg[i] = g
    hn[i] = node
    return size + 1


@kernel
def heap_pop(hf, hg, hn, size):  # noqa: ANN001, ANN201
    size -= 1
    f = hf[size]
    g = hg[size]
    node = hn[size]
    i = 0
    while True:
        c = 2 * i + 1
        if c >= size:
            break
        if c + 1 < size and _less(hf[c + 1], hg[c + 1], hf[c], hg[c]):
            c += 1
        if _less(hf[c], hg[c], f, g):
            hf[i] = hf[c]
            hg[i] = hg[c]
            hn[i] = hn[c]
            i = c
        else:
            break
    # (also when the heap is now empty: the slot is past its end)
    hf[i] = f
    hg[i] = g
    hn[i] = node
    return size


@kernel
def compact_queues(st):  # noqa: ANN001, ANN201
    """Drop the queues' stale entries (closed nodes, and nodes queued again since with a lower g) in place.

    A node whose g improves is queued again, and with two queues a node
    expanded from one stays in the other: the entries that a pop would skip.
    The queues are rebuilt from the others; entries equal in f and g may then
    leave in another order.
    """
    for q in range(2 if st.ctr[C_QUEUES] > 1 else 1):
        hf, hg, hn = (st.heap_f, st.heap_g, st.heap_n) if q == 0 else (st.heap2_f, st.heap2_g, st.heap2_n)
        slot = C_HEAP if q == 0 else C_HEAP2
        size = 0
        for t in range(st.ctr[slot]):
            f, g, u = hf[t], hg[t], hn[t]
            if (st.nflag[u] & CLOSED) or g != st.ng[u]:
                continue
            size = heap_push(hf, hg, hn, size, f, g, u)  # writes below t + 1 only: entry t was read first
        st.ctr[slot] = size


@kernel
def short_of_room(ctr, nodes, heap, heap2, hash_slots, m):  # noqa: ANN001, ANN201
    """Which array an expansion of at most ``m`` children could overflow, given the arrays' lengths.

    ROOM_OK if none; else the first of ROOM_NODES, ROOM_HASH (kept at most
    half full, BLOCKED entries included) and ROOM_QUEUE (either queue).  The
    loop asks for room (NEED_ROOM) before an expansion unless ROOM_OK.
    """
    if ctr[C_NODES] + m > nodes:
        return ROOM_NODES
    if 2 * (ctr[C_NODES] + ctr[C_BLOCKED] + m) > hash_slots:
        return ROOM_HASH
    if ctr[C_HEAP] + m > heap or (ctr[C_QUEUES] > 1 and ctr[C_HEAP2] + m > heap2):
        return ROOM_QUEUE
    return ROOM_OK


# -- keys -------------------------------------------------------------------------
@kernel
def decode(spec, key, comps):  # noqa: ANN001, ANN201
    d = len(comps)
    for t in range(d - 1, -1, -1):
        sz = spec.size[t]
        comps[t] = key % sz + spec.lo[t]
        key //= sz


@kernel
def encode(spec, comps):  # noqa: ANN001, ANN201
    key = 0
    for t in range(len(comps)):
        key += (comps[t] - spec.lo[t]) * spec.stride[t]
    return key


@kernel(inline=True)
def in_tube(spec, cc, T):  # noqa: ANN001, ANN201
    """Whether lattice state cc lies in the spec's tube (always, without one).

    Inlined: it runs for every child in a tube search, and a call that passes
    the spec costs two atomic reference count updates per array in it.

    Cell (i, j) of the grid holds, per angle dimension t (k1 .. kn), a centre
    ``tube_c[i, j, t]`` and a half-width ``tube_h[i, j, t]``: the state is in
    the tube when each of its angles is within the half-width of the centre
    (k1 the short way round).  A negative half-width marks a cell outside it.
    """
    if spec.tube_h.shape[0] == 1:
        return True
    i = cc[0] - spec.lo[0]
    j = cc[1] - spec.lo[1]
    if spec.tube_h[i, j, 0] < 0:
        return False
    for t in range(2, len(cc)):
        d = cc[t] - spec.tube_c[i, j, t - 2]
        if t == 2:
            d = (d + T // 2) % T - T // 2
        if abs(d) > spec.tube_h[i, j, t - 2]:
            return False
    return True


# -- heuristics -------------------------------------------------------------------
@kernel(inline=True)
def _bilinear(a, b, c, d, tx, ty, res):  # noqa: ANN001, ANN201
    """The bilinear blend of a cell's corner values a (i, j), b (i+1, j), c (i, j+1), d (i+1, j+1) at (tx, ty).

    A corner that is inf (unreachable) is bridged instead: the best finite
    corner plus its Euclidean distance.  (Values, not the field: an inlined
    function that takes an array and reads it in a branch has the array's
    reference count updated, atomically, on every call.)
    """
    if a < math.inf and b < math.inf and c < math.inf and d < math.inf:
        return (a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty
    best = math.inf
    for di in range(2):
        for dj in range(2):
            v = a if di == 0 and dj == 0 else (b if dj == 0 else (c if di == 0 else d))
            if v < math.inf:
                ex = tx - di
                ey = ty - dj
                v += math.sqrt(ex * ex + ey * ey) * res
                if v < best:
                    best = v
    return best


@kernel
def angle_term(goal, coef, comps, T):  # noqa: ANN001, ANN201
    """The heuristics' angle term: ``coef * (|dk1| the short way + sum |dk_i|)``."""
    d = abs(comps[2] - goal[2])
    if T - d < d:
        d = T - d
    ang = float(d)
    for t in range(3, len(comps)):
        ang += abs(comps[t] - goal[t])
    return ang * coef


@kernel(inline=True)
def module_values(mfields, fp, cen, vals):  # noqa: ANN001, ANN201
    """Each module centre's field distance to its goal centre into ``vals``; returns their sum (inf if one is inf).

    ``mfields`` and ``fp`` are the spec's ``mfields`` and ``fparams``.  It
    runs for every new state, so it is inlined (at numba's level) and takes
    arrays, not the spec (a call that passes the spec costs two atomic
    reference count updates per array in it; see docs/engines.md).
    """
    res = fp[P_RES]
    nx = mfields.shape[1]
    ny = mfields.shape[2]
    s = 0.0
    for i in range(cen.shape[0]):
        gx = (cen[i, 0] - fp[P_X0]) / res
        gy = (cen[i, 1] - fp[P_Y0]) / res
        ci = min(max(int(math.floor(gx)), 0), nx - 2)
        cj = min(max(int(math.floor(gy)), 0), ny - 2)
        v = _bilinear(mfields[i, ci, cj], mfields[i, ci + 1, cj], mfields[i, ci, cj + 1], mfields[i, ci + 1, cj + 1],
                      gx - ci, gy - cj, res)
        vals[i] = v
        s += v
    return s


# (The functions that run for every new state take the arrays they read, not the spec: a function
# that takes a tuple updates the reference count of every array in it, atomically, on every call.)
@kernel
def heuristic_of(hkind, field4, lo, goal, coef, comps, msum, T):  # noqa: ANN001, ANN201
    """h of a state from its lattice components and its module sum (unused by the paper heuristic).

    The search loop writes this out instead of calling it: called there
    (inlined or not), its arrays' reference counts are updated for every new
    state (the optimised IR, checked twice).
    """
    h = msum
    if hkind == H_PAPER:
        h = field4[comps[0] - lo[0], comps[1] - lo[1]]
    return h + angle_term(goal, coef, comps, T)


@kernel
def shape_heuristic_of(shape_k, fp, comps, vals, msum):  # noqa: ANN001, ANN201
    """The second queue's h: the module sum plus the distance of the hinge angles to the straight shape.

    With ``align_weight > 0`` it adds a penalty for neighbours whose distances
    to go differ by less than a side: a chain that lies along its way has
    neighbours one side apart.
    """
    d = 0.0
    for t in range(3, len(comps)):
        d += abs(comps[t] - shape_k[t - 3])
    side = fp[P_SIDE]
    pen = 0.0
    for i in range(1, len(vals)):
        gap = side - abs(vals[i] - vals[i - 1])
        if gap > 0.0:
            pen += gap
    # (the penalty is summed also when its weight is 0: reading vals in one branch only would cost
    # reference count updates on every call)
    return msum + fp[P_SHAPE_COEF] * d + fp[P_ALIGN] * pen


@kernel
def heuristic(spec, comps, cen, T):  # noqa: ANN001, ANN201
    """h of a state (its lattice components and module centres), unweighted; inf when hopeless."""
    vals = np.empty(cen.shape[0])
    msum = module_values(spec.mfields, spec.fparams, cen, vals) if spec.hkind == H_MODULES else 0.0
    return heuristic_of(spec.hkind, spec.field4, spec.lo, spec.goal, spec.fparams[P_ANGLE_COEF], comps, msum, T)


@kernel
def shape_heuristic(spec, comps, cen):  # noqa: ANN001, ANN201
    """:func:`shape_heuristic_of` from the module centres."""
    vals = np.empty(cen.shape[0])
    msum = module_values(spec.mfields, spec.fparams, cen, vals)
    return shape_heuristic_of(spec.shape_k, spec.fparams, comps, vals, msum)


# -- the loop -----------------------------------------------------------------------
@kernel(inline=True)
def _heap_add(hf, hg, hn, ctr, slot, f, g, node):  # noqa: ANN001, ANN202
    """Push onto the heap whose size is ``ctr[slot]`` (the loop's form of _push: arrays, not the state)."""
    ctr[slot] = heap_push(hf, hg, hn, ctr[slot], f, g, node)


@kernel
def _push(st, f, g, node):  # noqa: ANN001, ANN202
    _heap_add(st.heap_f, st.heap_g, st.heap_n, st.ctr, C_HEAP, f, g, node)


@kernel
def _push2(st, f, g, node):  # noqa: ANN001, ANN202
    _heap_add(st.heap2_f, st.heap2_g, st.heap2_n, st.ctr, C_HEAP2, f, g, node)


@kernel
def add_start(st, spec, geo, w, start_key, h0, h2):  # noqa: ANN001, ANN201
    v, s = hash_find(st.htab, start_key)
    node = st.ctr[C_NODES]
    st.ctr[C_NODES] = node + 1
    hash_put(st.htab, s, start_key, node)
    st.nkey[node] = start_key
    st.ng[node] = 0.0
    st.nh[node] = h0
    st.npar[node] = -1
    st.nflag[node] = CHECKED | VALID | HAVE
    n = geo.ip[I_N]
    comps = np.zeros(n + 2, dtype=np.int64)
    decode(spec, start_key, comps)
    m = np.zeros(n, dtype=np.int64)
    cumulative(geo, comps, m)
    corners = np.zeros((n, 4, 2))
    hinges = np.zeros((n, 2))
    fp = spec.fparams
    fk(geo, fp[P_X0] + (comps[0] - spec.lo[0]) * fp[P_RES], fp[P_Y0] + (comps[1] - spec.lo[1]) * fp[P_RES], m, corners, hinges)
    centres_of(corners, st.ncen[node])
    st.fv[V_BEST_H] = h0
    st.nh2[node] = h2
    _push(st, st.fv[V_WEIGHT] * h0, 0.0, node)
    if st.ctr[C_QUEUES] > 1 and h2 < math.inf:
        _push2(st, st.fv[V_WEIGHT] * h2, 0.0, node)
    if start_key == spec.goal_key:
        st.ctr[C_GOAL] = node
        st.fv[V_GOAL_G] = 0.0


@kernel
def _edge_ok(st, spec, geo, w, parent, child, mi, comps, m, corners, hinges, cen, dk):  # noqa: ANN001, ANN202
    """Whether the step between nodes ``parent`` and ``child`` (= parent + move ``mi``) is free along its motion.

    Tested from the parent, or from the child by the opposite move when the
    search runs backwards (``P_REVERSE``): the robot drives the path the
    other way round.
    """
    n = geo.ip[I_N]
    fp = spec.fparams
    res = fp[P_RES]
    back = fp[P_REVERSE] != 0.0
    sgn = -1 if back else 1
    decode(spec, st.nkey[child if back else parent], comps)
    x = fp[P_X0] + (comps[0] - spec.lo[0]) * res
    y = fp[P_Y0] + (comps[1] - spec.lo[1]) * res
    cumulative(geo, comps, m)
    for i in range(n):
        dk[i] = sgn * spec.moves[mi, 2 + i]
    fk(geo, x, y, m, corners, hinges)
    centres_of(corners, cen)
    parent_bounds(geo, w, corners, cen, hinges)
    st.ctr[C_STEP_TESTS] += 1
    return step_clear(geo, w, x, y, m, corners, cen, x + sgn * spec.moves[mi, 0] * res,
                      y + sgn * spec.moves[mi, 1] * res, dk)


@kernel
def _repair(st, spec, geo, w, u, comps, cc, m, corners, hinges, cen, dk,  # noqa: ANN001, ANN202
            cand_g, cand_p, cand_m, ucomps):  # noqa: ANN001
    """Node u's (lazily accepted) edge is not free: give it its best free edge from an expanded state, if any.

    Expanded in any iteration, not only closed in this one: after an ARA*
    restart the states expanded before are open no more, and those still
    consistent will not offer their steps again, so leaving them out would
    cut u off from its best parent for good (found by the property test
    that the anytime mode ends at the optimum).  u itself was never expanded
    (its step would have been checked then), so it has no descendants and
    the new parent cannot close a cycle.
    """
    T = geo.ip[I_T]
    dims = len(comps)
    M = spec.moves.shape[0]
    bad_parent = st.npar[u]
    bad_move = st.nmove[u]
    decode(spec, st.nkey[u], ucomps)
    k = 0
    for mi in range(M):
        ok = True
        for t in range(dims):
            cc[t] = ucomps[t] - spec.moves[mi, t]
        cc[2] = cc[2] % T
        for t in range(dims):
            if t != 2 and (cc[t] < spec.lo[t] or cc[t] >= spec.lo[t] + spec.size[t]):
                ok = False
                break
        if not ok:
            continue
        p, _ = hash_find(st.htab, encode(spec, cc))
        if p < 0 or not (st.nflag[p] & EXPANDED) or (p == bad_parent and mi == bad_move):
            continue
        if spec.ckind == COST_PAPER:
            g = st.ng[p] + spec.move_cost[mi]
        else:
            g = st.ng[p]
            for i in range(st.ncen.shape[1]):
                ex = st.ncen[u, i, 0] - st.ncen[p, i, 0]
                ey = st.ncen[u, i, 1] - st.ncen[p, i, 1]
                g += math.sqrt(ex * ex + ey * ey)
        cand_g[k] = g
        cand_p[k] = p
        cand_m[k] = mi
        k += 1
    # cheapest candidate first (picked, not sorted: usually the first one checked is free)
    best = math.inf
    bp = -1
    bm = -1
    for _ in range(k):
        c = -1
        for t in range(k):
            if cand_p[t] >= 0 and (c < 0 or cand_g[t] < cand_g[c]):
                c = t
        if _edge_ok(st, spec, geo, w, cand_p[c], u, cand_m[c], comps, m, corners, hinges, cen, dk):
            best = cand_g[c]
            bp = cand_p[c]
            bm = cand_m[c]
            break
        cand_p[c] = -1
    st.ng[u] = best
    st.npar[u] = bp
    st.nmove[u] = bm
    st.nflag[u] &= ~np.uint8(UNVERIFIED)
    # from now on this state's steps are checked when offered: it never needs another repair
    st.nflag[u] |= EAGER
    if best < math.inf:
        weight = st.fv[V_WEIGHT]
        _push(st, best + weight * st.nh[u], best, u)
        if st.ctr[C_QUEUES] > 1:
            if st.nh2[u] < math.inf:
                _push2(st, best + weight * st.nh2[u], best, u)
    if st.nkey[u] == spec.goal_key:
        st.fv[V_GOAL_G] = best


@kernel(inline=True)
def _new_node(htab, slot, key, nkey, ng, npar, nmove, nflag, ctr, flags):  # noqa: ANN001, ANN202
    """A new node for ``key`` in hash slot ``slot`` (the empty slot its probe found), with no parent; returns it."""
    if htab[slot, 0] >= 0:
        # a sibling inserted since the probe took that slot
        _, slot = hash_find(htab, key)
    v = ctr[C_NODES]
    ctr[C_NODES] = v + 1
    hash_put(htab, slot, key, v)
    nkey[v] = key
    ng[v] = math.inf
    npar[v] = -1
    nmove[v] = -1
    nflag[v] = flags
    return v


@kernel
def run(st, spec, geo, w, exp_limit, anytime, lazy_steps, work_limit):  # noqa: ANN001, ANN201
    """Expand until solved, exhausted, ``exp_limit`` total expansions, ``work_limit`` state and step tests, or out
    of room; returns the reason.

    States are tested when they leave the queue (most generated states never
    do); a state found invalid then is dropped.  With ``lazy_steps`` steps
    are checked lazily too (except a step that improves an already closed
    state, in the anytime mode; the engine passes ``lazy_steps`` only until
    the first solution): a child is queued on
    the strength of its state test, and the step that reached it is checked
    when it comes out of the queue (or, for the goal, before it is accepted);
    a node whose step is not free falls back to its best free step from an
    already closed state (:func:`_repair`).  So only the steps of expanded
    states are ever checked, and every path of parent pointers from a closed
    state (or an accepted goal) consists of checked steps.
    """
    lazy = lazy_steps
    back = spec.fparams[P_REVERSE] != 0.0
    # views without owners: the collision tests and _edge_ok, which take these tuples, then make no
    # atomic reference count updates (see drina.compiled.borrowed); Python holds the arrays meanwhile
    st = borrowed(st)
    spec = borrowed(spec)
    geo = borrowed(geo)
    w = borrowed(w)
    # the search state's and the spec's arrays as locals: reading a field of a tuple in the loop, or
    # passing the tuple to a function, costs atomic reference count updates of its arrays (perf, gdb)
    (nkey, ng, nh, npar, nflag, htab, heap_f, heap_g, heap_n, incons, ctr, fv, nh2, heap2_f, heap2_g, heap2_n,
     ncen, nmove) = st
    s_moves = spec.moves
    move_cost = spec.move_cost
    s_lo = spec.lo
    s_size = spec.size
    goal_key = spec.goal_key
    ckind = spec.ckind
    hkind = spec.hkind
    field4 = spec.field4
    s_goal = spec.goal
    shape_k = spec.shape_k
    n = geo.ip[I_N]
    T = geo.ip[I_T]
    dims = n + 2
    M = s_moves.shape[0]
    comps = np.zeros(dims, dtype=np.int64)
    cc = np.zeros(dims, dtype=np.int64)
    ma = np.zeros(n, dtype=np.int64)
    mb = np.zeros(n, dtype=np.int64)
    dk = np.zeros(n, dtype=np.int64)
    corners_a = np.zeros((n, 4, 2))
    hinges = np.zeros((n, 2))
    cen_a = np.zeros((n, 2))
    cen_b = np.zeros((n, 2))
    mvals = np.zeros(n)
    t_comps = np.zeros(dims, dtype=np.int64)
    t_cc = np.zeros(dims, dtype=np.int64)
    t_m = np.zeros(n, dtype=np.int64)
    t_corners = np.zeros((n, 4, 2))
    t_hinges = np.zeros((n, 2))
    t_cen = np.zeros((n, 2))
    t_dk = np.zeros(n, dtype=np.int64)
    c_mi = np.zeros(M, dtype=np.int64)
    c_key = np.zeros(M, dtype=np.int64)
    c_slot = np.zeros(M, dtype=np.int64)
    c_v = np.zeros(M, dtype=np.int64)
    # _repair's candidates (allocated once: it runs for every lazily accepted step found blocked)
    r_g = np.zeros(M)
    r_p = np.zeros(M, dtype=np.int64)
    r_m = np.zeros(M, dtype=np.int64)
    r_u = np.zeros(dims, dtype=np.int64)
    fp = spec.fparams
    g_field = geo.field
    g_fp = geo.fp
    mfields = spec.mfields
    res = fp[P_RES]
    angle_coef = fp[P_ANGLE_COEF]
    weight = fv[V_WEIGHT]
    N = len(nkey)
    Q = len(heap_f)
    H = len(htab)
    hmask = H - 1
    # the module sum: for the module heuristic and the second queue (the paper's heuristic needs none)
    need_sum = hkind == H_MODULES or ctr[C_QUEUES] > 1
    tube = spec.tube_h.shape[0] > 1
    while True:
        if ctr[C_EXP] >= exp_limit or ctr[C_STATE_TESTS] + ctr[C_STEP_TESTS] >= work_limit:
            return CHUNK_DONE
        two = ctr[C_QUEUES] > 1
        if short_of_room(ctr, N, Q, len(heap2_f), H, M) != ROOM_OK:
            return NEED_ROOM
        # queue 1 (the heuristic asked for); with two queues, every other expansion from queue 2
        use2 = two and (ctr[C_EXP] & 1) == 1 and ctr[C_HEAP2] > 0
        if not use2 and ctr[C_HEAP] == 0:
            if two and ctr[C_HEAP2] > 0:
                use2 = True
            else:
                gl = ctr[C_GOAL]
                if gl >= 0 and fv[V_GOAL_G] < math.inf and (nflag[gl] & UNVERIFIED):
                    if _edge_ok(st, spec, geo, w, npar[gl], gl, nmove[gl], t_comps, t_m, t_corners, t_hinges, t_cen, t_dk):
                        nflag[gl] &= ~np.uint8(UNVERIFIED)
                    else:
                        _repair(st, spec, geo, w, gl, t_comps, t_cc, t_m, t_corners, t_hinges, t_cen, t_dk, r_g, r_p, r_m, r_u)
                    continue
                return SOLVED if gl >= 0 and fv[V_GOAL_G] < math.inf else EXHAUSTED
        if use2:
            u = heap2_n[0]
            fu = heap2_f[0]
            gu = heap2_g[0]
        else:
            u = heap_n[0]
            fu = heap_f[0]
            gu = heap_g[0]
        if (nflag[u] & CLOSED) or gu != ng[u]:
            if use2:
                ctr[C_HEAP2] = heap_pop(heap2_f, heap2_g, heap2_n, ctr[C_HEAP2])
            else:
                ctr[C_HEAP] = heap_pop(heap_f, heap_g, heap_n, ctr[C_HEAP])
            continue
        if fv[V_GOAL_G] <= fu and fv[V_GOAL_G] < math.inf:
            gl = ctr[C_GOAL]
            if nflag[gl] & UNVERIFIED:
                if _edge_ok(st, spec, geo, w, npar[gl], gl, nmove[gl], t_comps, t_m, t_corners, t_hinges, t_cen, t_dk):
                    nflag[gl] &= ~np.uint8(UNVERIFIED)
                else:
                    _repair(st, spec, geo, w, gl, t_comps, t_cc, t_m, t_corners, t_hinges, t_cen, t_dk, r_g, r_p, r_m, r_u)
                continue
            return SOLVED
        if use2:
            ctr[C_HEAP2] = heap_pop(heap2_f, heap2_g, heap2_n, ctr[C_HEAP2])
        else:
            ctr[C_HEAP] = heap_pop(heap_f, heap_g, heap_n, ctr[C_HEAP])
        if not (nflag[u] & CHECKED):
            nflag[u] |= CHECKED
            ctr[C_STATE_TESTS] += 1
            decode(spec, nkey[u], t_comps)
            cumulative(geo, t_comps, t_m)
            fk(geo, fp[P_X0] + (t_comps[0] - s_lo[0]) * res, fp[P_Y0] + (t_comps[1] - s_lo[1]) * res, t_m,
               t_corners, t_hinges)
            centres_of(t_corners, t_cen)
            if not state_clear(geo, t_corners, t_cen):
                continue
            nflag[u] |= VALID
        elif not (nflag[u] & VALID):
            continue  # tested (and found invalid) when it was popped before
        if nflag[u] & UNVERIFIED:
            if _edge_ok(st, spec, geo, w, npar[u], u, nmove[u], t_comps, t_m, t_corners, t_hinges, t_cen, t_dk):
                nflag[u] &= ~np.uint8(UNVERIFIED)
            else:
                _repair(st, spec, geo, w, u, t_comps, t_cc, t_m, t_corners, t_hinges, t_cen, t_dk, r_g, r_p, r_m, r_u)
                continue
        nflag[u] |= CLOSED | EXPANDED
        ctr[C_EXP] += 1
        decode(spec, nkey[u], comps)
        xa = fp[P_X0] + (comps[0] - s_lo[0]) * res
        ya = fp[P_Y0] + (comps[1] - s_lo[1]) * res
        cumulative(geo, comps, ma)
        fk(geo, xa, ya, ma, corners_a, hinges)
        centres_of(corners_a, cen_a)
        parent_bounds(geo, w, corners_a, cen_a, hinges)
        # The children's keys and hash slots first, then their probes in a loop of their own, then the
        # children: the probes are cache misses, and in a short loop of their own they overlap.
        nc = 0
        for mi in range(M):
            ok = True
            for t in range(dims):
                cc[t] = comps[t] + s_moves[mi, t]
            cc[2] = cc[2] % T
            for t in range(dims):
                if t != 2 and (cc[t] < s_lo[t] or cc[t] >= s_lo[t] + s_size[t]):
                    ok = False
                    break
            if not ok or (tube and not in_tube(spec, cc, T)):
                continue
            key = encode(spec, cc)
            c_mi[nc] = mi
            c_key[nc] = key
            c_slot[nc] = _hash(key, hmask)
            nc += 1
        for c in range(nc):
            c_v[c], c_slot[c] = _probe(htab, c_key[c], c_slot[c], hmask)
        for c in range(nc):
            mi = c_mi[c]
            key = c_key[c]
            v = c_v[c]
            slot = c_slot[c]
            if v == BLOCKED:
                continue
            for t in range(dims):
                cc[t] = comps[t] + s_moves[mi, t]
            cc[2] = cc[2] % T
            if v >= 0:
                fl = nflag[v]
                if (fl & CHECKED) and not (fl & VALID):
                    continue
                if (fl & CLOSED) and not anytime:
                    continue
            gn = gu
            if ckind == COST_PAPER:
                gn = gu + move_cost[mi]
                if v >= 0 and gn >= ng[v]:
                    continue
            xb = xa + s_moves[mi, 0] * res
            yb = ya + s_moves[mi, 1] * res
            for i in range(n):
                dk[i] = s_moves[mi, 2 + i]
            known = v >= 0 and (nflag[v] & HAVE)
            if known:
                # a valid state seen before: its centres and h are cached, no kinematics needed
                if ckind == COST_TRAVEL:
                    tr = 0.0
                    for i in range(n):
                        ex = ncen[v, i, 0] - cen_a[i, 0]
                        ey = ncen[v, i, 1] - cen_a[i, 1]
                        tr += math.sqrt(ex * ex + ey * ey)
                    gn = gu + tr
                    if gn >= ng[v]:
                        continue
            else:
                cumulative(geo, cc, mb)
                fk_centres(geo, xb, yb, mb, cen_b)
                if v < 0 and centres_blocked(g_field, g_fp, cen_b):
                    # blocked, by the centres alone: remembered in the hash table only, never queued
                    ctr[C_STATE_TESTS] += 1
                    if htab[slot, 0] >= 0:
                        _, slot = hash_find(htab, key)  # a sibling took the slot since the probe
                    hash_put(htab, slot, key, BLOCKED)
                    ctr[C_BLOCKED] += 1
                    continue
                if ckind == COST_TRAVEL:
                    tr = 0.0
                    for i in range(n):
                        ex = cen_b[i, 0] - cen_a[i, 0]
                        ey = cen_b[i, 1] - cen_a[i, 1]
                        tr += math.sqrt(ex * ex + ey * ey)
                    gn = gu + tr
                    if v >= 0 and gn >= ng[v]:
                        continue
            if v < 0:
                v = _new_node(htab, slot, key, nkey, ng, npar, nmove, nflag, ctr, 0)
            if not (nflag[v] & HAVE):
                # the state test waits until the state leaves the queue; centres and h are needed now
                nflag[v] |= HAVE
                if key == goal_key:
                    nflag[v] |= CHECKED | VALID  # the planner checked the goal
                for i in range(n):
                    ncen[v, i, 0] = cen_b[i, 0]
                    ncen[v, i, 1] = cen_b[i, 1]
                if key == goal_key:
                    nh[v] = 0.0
                    nh2[v] = 0.0
                else:
                    msum = module_values(mfields, fp, cen_b, mvals) if need_sum else 0.0
                    # heuristic_of, written out (see there)
                    if hkind == H_PAPER:
                        msum = field4[cc[0] - s_lo[0], cc[1] - s_lo[1]]
                    nh[v] = msum + angle_term(s_goal, angle_coef, cc, T)
                    if two:
                        nh2[v] = shape_heuristic_of(shape_k, fp, cc, mvals, msum)
            hv = nh[v]
            if hv == math.inf or gn + hv >= fv[V_PRUNE]:
                # (V_PRUNE: an incumbent's cost, set by the engine when h never overestimates the cost)
                continue
            if lazy and not (nflag[v] & (EAGER | CLOSED)):
                # (a closed state improved in the anytime mode is checked at once: it is not popped again
                # before a path through it may be returned)
                nflag[v] |= UNVERIFIED
            else:
                if back:
                    # (from the child: it overwrites the parent's bounds in w, which only forward tests read)
                    if not _edge_ok(st, spec, geo, w, u, v, mi, t_comps, t_m, t_corners, t_hinges, t_cen, t_dk):
                        continue
                else:
                    ctr[C_STEP_TESTS] += 1
                    if not step_clear(geo, w, xa, ya, ma, corners_a, cen_a, xb, yb, dk):
                        continue
            ctr[C_GEN] += 1
            ng[v] = gn
            npar[v] = u
            nmove[v] = mi
            if hv < fv[V_BEST_H]:
                fv[V_BEST_H] = hv
            if key == goal_key:
                ctr[C_GOAL] = v
                fv[V_GOAL_G] = gn
            if nflag[v] & CLOSED:
                if not (nflag[v] & INCONS):
                    nflag[v] |= INCONS
                    incons[ctr[C_NINC]] = v
                    ctr[C_NINC] += 1
            else:
                _heap_add(heap_f, heap_g, heap_n, ctr, C_HEAP, gn + weight * hv, gn, v)
                if two and nh2[v] < math.inf:
                    # (a state the second queue's guidance cannot place stays in the first queue only: an
                    # infinite f at the head of a queue would pass for "the goal is not worse than anything left")
                    _heap_add(heap2_f, heap2_g, heap2_n, ctr, C_HEAP2, gn + weight * nh2[v], gn, v)


@kernel
def lower_bound_open(st):  # noqa: ANN001, ANN201
    """min over OPEN and INCONS of g + h (unweighted): a lower bound on the optimal cost if h is admissible."""
    best = math.inf
    for t in range(st.ctr[C_HEAP]):
        u = st.heap_n[t]
        if (st.nflag[u] & CLOSED) or st.heap_g[t] != st.ng[u]:
            continue
        v = st.ng[u] + st.nh[u]
        if v < best:
            best = v
    for t in range(st.ctr[C_NINC]):
        u = st.incons[t]
        v = st.ng[u] + st.nh[u]
        if v < best:
            best = v
    return best


@kernel
def ara_restart(st, weight):  # noqa: ANN001, ANN201
    """Next ARA* iteration: OPEN <- OPEN + INCONS with f = g + weight h, CLOSED <- {}."""
    keep = np.zeros(st.ctr[C_NODES], dtype=np.bool_)
    for t in range(st.ctr[C_HEAP]):
        u = st.heap_n[t]
        if not (st.nflag[u] & CLOSED) and st.heap_g[t] == st.ng[u]:
            keep[u] = True
    for t in range(st.ctr[C_NINC]):
        keep[st.incons[t]] = True
    st.ctr[C_HEAP] = 0
    st.ctr[C_HEAP2] = 0
    st.ctr[C_QUEUES] = 1
    st.ctr[C_NINC] = 0
    st.fv[V_WEIGHT] = weight
    for u in range(st.ctr[C_NODES]):
        st.nflag[u] &= ~np.uint8(CLOSED | INCONS)
        if keep[u]:
            _push(st, st.ng[u] + weight * st.nh[u], st.ng[u], u)


@kernel
def recompute_h(st, spec, geo):  # noqa: ANN001, ANN201
    """Recompute every valid node's h with the spec's current parameters (after they change)."""
    n = geo.ip[I_N]
    T = geo.ip[I_T]
    comps = np.zeros(n + 2, dtype=np.int64)
    m = np.zeros(n, dtype=np.int64)
    corners = np.zeros((n, 4, 2))
    hinges = np.zeros((n, 2))
    cen = np.zeros((n, 2))
    fp = spec.fparams
    res = fp[P_RES]
    for u in range(st.ctr[C_NODES]):
        if ((st.nflag[u] & CHECKED) and not (st.nflag[u] & VALID)) or st.nkey[u] == spec.goal_key:
            continue
        decode(spec, st.nkey[u], comps)
        cumulative(geo, comps, m)
        fk(geo, fp[P_X0] + (comps[0] - spec.lo[0]) * res, fp[P_Y0] + (comps[1] - spec.lo[1]) * res, m, corners, hinges)
        centres_of(corners, cen)
        st.nh[u] = heuristic(spec, comps, cen, T)


@kernel
def path_nodes(st, node):  # noqa: ANN001, ANN201
    cnt = 0
    u = node
    while u >= 0:
        cnt += 1
        u = st.npar[u]
    out = np.zeros(cnt, dtype=np.int64)
    u = node
    for t in range(cnt - 1, -1, -1):
        out[t] = st.nkey[u]
        u = st.npar[u]
    return out


@kernel
def decode_many(spec, keys):  # noqa: ANN001, ANN201
    d = len(spec.lo)
    out = np.zeros((len(keys), d), dtype=np.int64)
    comps = np.zeros(d, dtype=np.int64)
    for t in range(len(keys)):
        decode(spec, keys[t], comps)
        out[t] = comps
    return out


# -- fields ---------------------------------------------------------------------------
@kernel
def grid_dijkstra(free, seeds_i, seeds_j, seeds_d, res, neighbourhood):  # noqa: ANN001, ANN201
    """Shortest path lengths over ``free`` cells from the seeds (map units).

    ``neighbourhood``: 4 (unit moves, each costing ``res``), 8 (plus diagonals)
    or 16 (plus knight moves, whose two cells crossed must be free).  The grid
    is padded by two blocked cells on every side and flattened, so that a
    neighbour is one offset away and needs no bounds test.
    """
    nx, ny = free.shape
    P = 2
    W = ny + 2 * P
    NP = (nx + 2 * P) * W
    ok = np.zeros(NP, dtype=np.bool_)
    for i in range(nx):
        base = (i + P) * W + P
        for j in range(ny):
            ok[base + j] = free[i, j]
    dist = np.full(NP, np.inf)
    di = np.array([1, -1, 0, 0, 1, 1, -1, -1, 1, 2, 2, 1, -1, -2, -2, -1])
    dj = np.array([0, 0, 1, -1, 1, -1, 1, -1, 2, 1, -1, -2, -2, -1, 1, 2])
    k = 4 if neighbourhood == 4 else (8 if neighbourhood == 8 else 16)
    off = np.zeros(k, dtype=np.int64)
    via1 = np.zeros(k, dtype=np.int64)
    via2 = np.zeros(k, dtype=np.int64)
    cost = np.zeros(k)
    for t in range(k):
        off[t] = di[t] * W + dj[t]
        cost[t] = res * math.sqrt(di[t] * di[t] + dj[t] * dj[t])
        if t >= 8:
            # a knight move crosses two cells: the half-step along its long axis, and the rest
            ha = di[t] // 2 if abs(di[t]) == 2 else 0
            hb = dj[t] // 2 if abs(dj[t]) == 2 else 0
            via1[t] = ha * W + hb
            via2[t] = (di[t] - ha) * W + (dj[t] - hb)
    cap = 1024
    hd = np.zeros(cap)
    hc = np.zeros(cap, dtype=np.int64)
    size = 0
    for s in range(len(seeds_i)):
        i, j = seeds_i[s], seeds_j[s]
        if 0 <= i < nx and 0 <= j < ny and free[i, j]:
            c = (i + P) * W + j + P
            if seeds_d[s] < dist[c]:
                dist[c] = seeds_d[s]
                if size >= cap:
                    cap *= 2
                    hd = np.concatenate((hd, np.zeros(cap - len(hd))))
                    hc = np.concatenate((hc, np.zeros(cap - len(hc), dtype=np.int64)))
                size = _dpush(hd, hc, size, seeds_d[s], c)
    # (the loop is a function of its own that returns when the queue may overflow, so that the queue's
    # arrays never change inside it: an array variable that a loop reassigns has its reference count
    # updated, atomically, at every use)
    while size > 0:
        size = _dijkstra_settle(ok, dist, off, via1, via2, cost, hd, hc, size)
        if size > 0:
            hd = np.concatenate((hd, np.zeros(len(hd))))
            hc = np.concatenate((hc, np.zeros(len(hc), dtype=np.int64)))
    return _crop(dist, nx, ny, P, W)


@kernel
def _dijkstra_settle(ok, dist, off, via1, via2, cost, hd, hc, size):  # noqa: ANN001, ANN202
    """grid_dijkstra's loop: settle cells until the queue is empty (returns 0) or might overflow (its size)."""
    k = len(off)
    cap = len(hd)
    while size > 0:
        if size + k > cap:
            return size
        d = hd[0]
        c = hc[0]
        size = _dpop(hd, hc, size)
        if d > dist[c]:
            continue
        for t in range(k):
            a = c + off[t]
            if not ok[a]:
                continue
            if t >= 8 and (not ok[c + via1[t]] or not ok[c + via2[t]]):
                continue
            nd = d + cost[t]
            if nd < dist[a]:
                dist[a] = nd
                size = _dpush(hd, hc, size, nd, a)
    return 0


@kernel
def _crop(dist, nx, ny, P, W):  # noqa: ANN001, ANN202
    out = np.empty((nx, ny))
    for i in range(nx):
        base = (i + P) * W + P
        for j in range(ny):
            out[i, j] = dist[base + j]
    return out


@kernel(inline=True)
def _dpush(hd, hc, size, d, c):  # noqa: ANN001, ANN202
    i = size
    while i > 0:
        p = (i - 1) >> 1
        if d < hd[p]:
            hd[i] = hd[p]
            hc[i] = hc[p]
            i = p
        else:
            break
    hd[i] = d
    hc[i] = c
    return size + 1


@kernel(inline=True)
def _dpop(hd, hc, size):  # noqa: ANN001, ANN202
    size -= 1
    d = hd[size]
    c = hc[size]
    i = 0
    while True:
        ch = 2 * i + 1
        if ch >= size:
            break
        if ch + 1 < size and hd[ch + 1] < hd[ch]:
            ch += 1
        if hd[ch] < d:
            hd[i] = hd[ch]
            hc[i] = hc[ch]
            i = ch
        else:
            break
    # (also when the heap is now empty: the slot is past its end)
    hd[i] = d
    hc[i] = c
    return size
