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

The loop inlines :mod:`drina.search.fast_heuristics` (``module_values`` and
others).  numba's disk cache keys this file's kernels on this file alone, so
a change there is compiled in only when this file changes too (its kernels
then compile again): the module fields' own grid slots (``P_FX0``, ``P_FY0``,
``P_FRES``, issue 24) came with this paragraph.
"""

from __future__ import annotations

import math

import numpy as np

from drina.compiled import borrowed, kernel
from drina.search.fast_heuristics import (  # noqa: F401
    _bilinear,
    angle_term,
    heuristic,
    heuristic_of,
    module_values,
    shape_heuristic,
    shape_heuristic_of,
)
from drina.search.fast_keys import decode, decode_many, encode, in_tube  # noqa: F401
from drina.search.fast_layout import (  # noqa: F401 - the layout, used here and through this module
    BLOCKED,
    C_BLOCKED,
    C_EXP,
    C_GEN,
    C_GOAL,
    C_HEAP,
    C_HEAP2,
    C_NINC,
    C_NODES,
    C_QUEUES,
    C_STATE_TESTS,
    C_STATUS,
    C_STEP_TESTS,
    CHECKED,
    CHUNK_DONE,
    CLOSED,
    COST_PAPER,
    COST_TRAVEL,
    EAGER,
    EXHAUSTED,
    EXPANDED,
    H_MODULES,
    H_PAPER,
    HAVE,
    INCONS,
    NEED_ROOM,
    P_ALIGN,
    P_ANGLE_COEF,
    P_RES,
    P_REVERSE,
    P_SHAPE_COEF,
    P_SIDE,
    P_X0,
    P_Y0,
    ROOM_HASH,
    ROOM_NODES,
    ROOM_OK,
    ROOM_QUEUE,
    RUNNING,
    SOLVED,
    UNVERIFIED,
    V_BEST_H,
    V_GOAL_G,
    V_PRUNE,
    V_WEIGHT,
    VALID,
    SearchState,
    Spec,
    new_state,
)
from drina.search.fast_queues import _hash, _less, _probe, hash_find, hash_put, heap_pop, heap_push, rehash  # noqa: F401
from drina.world.fast_geometry import I_N, I_T, cumulative, fk, fk_centres
from drina.world.fast_validity import centres_blocked, centres_of, parent_bounds, state_clear, step_clear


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

