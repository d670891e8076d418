"""The fast engine's A* loop, compiled (numba), in stages: pop, test the state, test its step or repair it,
generate the children, relax each.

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

The stages are inlined at numba's level (one compiled loop, no calls) and
take the loop's tuples as the loop borrowed them (:func:`drina.compiled.borrowed`):
reading an array out of a borrowed tuple makes no reference count update.
The heuristic is :mod:`drina.search.fast_heuristics`, the open lists
:mod:`drina.search.fast_heap`, the hash table :mod:`drina.search.fast_hash`.

"""

from __future__ import annotations

import math

import numpy as np

from drina.compiled import borrowed, kernel
from drina.search.fast_hash import _hash, _probe, hash_find, hash_put, rehash  # noqa: F401 - used through here
from drina.search.fast_heap import compact_queues, heap_add, heap_pop, heap_push, push, push2  # noqa: F401
from drina.search.fast_heuristics import (  # noqa: F401
    angle_term,
    heuristic,
    module_values,
    shape_heuristic,
    shape_heuristic_of,
)
from drina.search.fast_keys import decode, decode_many, encode  # noqa: F401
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
    C_SEEN,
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
    Frame,
    Scratch,
    SearchState,
    Spec,
    new_scratch,
    new_state,
)
from drina.search.fast_pose import pose_of_key, travel
from drina.world.fast_geometry import I_N, I_T, cumulative, fk_centres
from drina.world.fast_validity import centres_blocked, parent_bounds, state_clear, step_clear

#: _pop's answers besides SOLVED and EXHAUSTED: expand the node it popped, or look at the queues again
EXPAND, AGAIN = -1, -2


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
    pose_of_key(geo, spec, start_key, np.zeros(n + 2, dtype=np.int64), np.zeros(n, dtype=np.int64),
                np.zeros((n, 4, 2)), np.zeros((n, 2)), st.ncen[node])
    st.fv[V_BEST_H] = h0
    st.nh2[node] = h2
    push(st, st.fv[V_WEIGHT] * h0, 0.0, node)
    if st.ctr[C_QUEUES] > 1 and h2 < math.inf:
        push2(st, st.fv[V_WEIGHT] * h2, 0.0, node)
    if start_key == spec.goal_key:
        st.ctr[C_GOAL] = node
        st.fv[V_GOAL_G] = 0.0


@kernel
def _edge_ok(st, spec, geo, w, sc, parent, child, mi):  # noqa: ANN001, ANN202
    """Whether the step between nodes ``parent`` and ``child`` (= parent + move ``mi``) is free along its motion.

    Tested from the parent, or from the child by the opposite move when the
    search runs backwards (``frame.reverse``): the robot drives the path the
    other way round.  Uses the scratch's ``t_*`` arrays.
    """
    back = spec.frame.reverse
    sgn = -1 if back else 1
    x, y = pose_of_key(geo, spec, st.nkey[child if back else parent], sc.t_comps, sc.t_m, sc.t_corners, sc.t_hinges,
                       sc.t_cen)
    for i in range(geo.ip[I_N]):
        sc.t_dk[i] = sgn * spec.moves[mi, 2 + i]
    parent_bounds(geo, w, sc.t_corners, sc.t_cen, sc.t_hinges)
    st.ctr[C_STEP_TESTS] += 1
    res = spec.frame.res
    return step_clear(geo, w, x, y, sc.t_m, sc.t_corners, sc.t_cen, x + sgn * spec.moves[mi, 0] * res,
                      y + sgn * spec.moves[mi, 1] * res, sc.t_dk)


@kernel
def _repair(st, spec, geo, w, sc, u):  # noqa: ANN001, ANN202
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
    st.ctr[C_SEEN] += spec.moves.shape[0]  # (a repair looks at every move into u: the loop's calls count them)
    cc, ucomps, cand_g, cand_p, cand_m = sc.t_cc, sc.r_u, sc.r_g, sc.r_p, sc.r_m
    dims = len(cc)
    bad_parent = st.npar[u]
    bad_move = st.nmove[u]
    decode(spec, st.nkey[u], ucomps)
    k = 0
    for mi in range(spec.moves.shape[0]):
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
        cand_g[k] = st.ng[p] + (spec.move_cost[mi] if spec.ckind == COST_PAPER else travel(st.ncen[p], st.ncen[u]))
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
        if _edge_ok(st, spec, geo, w, sc, cand_p[c], u, cand_m[c]):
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
        push(st, best + weight * st.nh[u], best, u)
        if st.ctr[C_QUEUES] > 1:
            if st.nh2[u] < math.inf:
                push2(st, best + weight * st.nh2[u], best, u)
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


# -- the loop's stages ------------------------------------------------------------------
@kernel(inline=True)
def _step_ok_or_repaired(st, spec, geo, w, sc, u):  # noqa: ANN001, ANN202
    """Test node u's lazily accepted step; if it is blocked, repair u (re-queued with its best free step)."""
    if _edge_ok(st, spec, geo, w, sc, st.npar[u], u, st.nmove[u]):
        st.nflag[u] &= ~np.uint8(UNVERIFIED)
        return True
    _repair(st, spec, geo, w, sc, u)
    return False


@kernel(inline=True)
def _pop(st, spec, geo, w, sc):  # noqa: ANN001, ANN202
    """The next node to expand, popped: (EXPAND, node, its g); or (AGAIN, ...), or (SOLVED or EXHAUSTED, ...).

    Queue 1 (the heuristic asked for); with two queues, every other
    expansion from queue 2.  Stale entries are dropped; a goal whose g is at
    most the head's f ends the iteration, once its step is verified.
    """
    ctr, fv, nflag = st.ctr, st.fv, st.nflag
    two = ctr[C_QUEUES] > 1
    use2 = two and (ctr[C_EXP] & 1) == 1 and ctr[C_HEAP2] > 0
    gl = ctr[C_GOAL]
    if not use2 and ctr[C_HEAP] == 0:
        if two and ctr[C_HEAP2] > 0:
            use2 = True
        elif gl >= 0 and fv[V_GOAL_G] < math.inf and (nflag[gl] & UNVERIFIED):
            _step_ok_or_repaired(st, spec, geo, w, sc, gl)
            return AGAIN, -1, 0.0
        else:
            return (SOLVED if gl >= 0 and fv[V_GOAL_G] < math.inf else EXHAUSTED), -1, 0.0
    hf, hg, hn = (st.heap2_f, st.heap2_g, st.heap2_n) if use2 else (st.heap_f, st.heap_g, st.heap_n)
    slot = C_HEAP2 if use2 else C_HEAP
    u = hn[0]
    fu = hf[0]
    gu = hg[0]
    if (nflag[u] & CLOSED) or gu != st.ng[u]:
        ctr[slot] = heap_pop(hf, hg, hn, ctr[slot])
        return AGAIN, -1, 0.0
    if fv[V_GOAL_G] <= fu and fv[V_GOAL_G] < math.inf:
        if nflag[gl] & UNVERIFIED:
            _step_ok_or_repaired(st, spec, geo, w, sc, gl)
            return AGAIN, -1, 0.0
        return SOLVED, -1, 0.0
    ctr[slot] = heap_pop(hf, hg, hn, ctr[slot])
    return EXPAND, u, gu


@kernel(inline=True)
def _state_ok(st, spec, geo, sc, u):  # noqa: ANN001, ANN202
    """Whether node u's state is free: tested the first time it leaves a queue (most generated states never do)."""
    nflag = st.nflag
    if not (nflag[u] & CHECKED):
        nflag[u] |= CHECKED
        st.ctr[C_STATE_TESTS] += 1
        pose_of_key(geo, spec, st.nkey[u], sc.t_comps, sc.t_m, sc.t_corners, sc.t_hinges, sc.t_cen)
        if not state_clear(geo, sc.t_corners, sc.t_cen):
            return False
        nflag[u] |= VALID
        return True
    return (nflag[u] & VALID) != 0  # (found invalid when it was popped before)


@kernel(inline=True)
def _close(st, spec, geo, w, sc, u):  # noqa: ANN001, ANN202
    """Close and count node u; its pose into the scratch (``comps``, ``ma``, ``corners_a``, ``cen_a``) and the
    step tests' bounds into ``w``; returns its position."""
    st.nflag[u] |= CLOSED | EXPANDED
    st.ctr[C_EXP] += 1
    xa, ya = pose_of_key(geo, spec, st.nkey[u], sc.comps, sc.ma, sc.corners_a, sc.hinges, sc.cen_a)
    parent_bounds(geo, w, sc.corners_a, sc.cen_a, sc.hinges)
    return xa, ya


@kernel(inline=True)
def _children(st, spec, sc, T):  # noqa: ANN001, ANN202
    """The expanded state's children in the lattice's bounds: their moves, keys, nodes and hash slots (scratch
    ``c_*``); returns how many.  The keys and slots first, then the probes in a loop of their own: the probes
    are cache misses, and in a short loop of their own they overlap."""
    comps, cc, s_moves, s_lo, s_size = sc.comps, sc.cc, spec.moves, spec.lo, spec.size
    dims = len(comps)
    hmask = len(st.htab) - 1
    nc = 0
    for mi in range(s_moves.shape[0]):
        ok = True
        for t in range(dims):
            cc[t] = comps[t] + s_moves[mi, t]
        cc[2] = cc[2] % T
        for t in range(dims):
            if t != 2 and (cc[t] < s_lo[t] or cc[t] >= s_lo[t] + s_size[t]):
                ok = False
                break
        if not ok:
            continue
        key = encode(spec, cc)
        sc.c_mi[nc] = mi
        sc.c_key[nc] = key
        sc.c_slot[nc] = _hash(key, hmask)
        nc += 1
    for c in range(nc):
        sc.c_v[c], sc.c_slot[c] = _probe(st.htab, sc.c_key[c], sc.c_slot[c], hmask)
    return nc


@kernel(inline=True)
def _child_cost(st, spec, geo, sc, v, slot, key, gu, mi, xa, ya):  # noqa: ANN001, ANN202
    """The child's g through the expanded state (inf: not better than it has, or blocked by its centres alone).

    A child seen before has its centres cached; a new one's are computed
    into ``cen_b`` (its angles into ``mb``), and one whose centres alone are
    blocked is remembered in the hash table only, never queued.
    """
    ng, nflag = st.ng, st.nflag
    gn = gu
    if spec.ckind == COST_PAPER:
        gn = gu + spec.move_cost[mi]
        if v >= 0 and gn >= ng[v]:
            return math.inf
    if v >= 0 and (nflag[v] & HAVE):
        if spec.ckind == COST_TRAVEL:
            gn = gu + travel(sc.cen_a, st.ncen[v])
            if gn >= ng[v]:
                return math.inf
        return gn
    res = spec.frame.res
    cumulative(geo, sc.cc, sc.mb)
    fk_centres(geo, xa + spec.moves[mi, 0] * res, ya + spec.moves[mi, 1] * res, sc.mb, sc.cen_b)
    if v < 0 and centres_blocked(geo.field, geo.fp, sc.cen_b):
        st.ctr[C_STATE_TESTS] += 1
        if st.htab[slot, 0] >= 0:
            _, slot = hash_find(st.htab, key)  # a sibling took the slot since the probe
        hash_put(st.htab, slot, key, BLOCKED)
        st.ctr[C_BLOCKED] += 1
        return math.inf
    if spec.ckind == COST_TRAVEL:
        gn = gu + travel(sc.cen_a, sc.cen_b)
        if v >= 0 and gn >= ng[v]:
            return math.inf
    return gn


@kernel(inline=True)
def _first_sight(st, spec, sc, v, key, need_sum, two, T):  # noqa: ANN001, ANN202
    """A child seen for the first time (its centres in ``cen_b``): cache its centres and h (and h2)."""
    # the state test waits until the state leaves the queue; centres and h are needed now
    st.nflag[v] |= HAVE
    for i in range(sc.cen_b.shape[0]):
        st.ncen[v, i, 0] = sc.cen_b[i, 0]
        st.ncen[v, i, 1] = sc.cen_b[i, 1]
    if key == spec.goal_key:
        st.nflag[v] |= CHECKED | VALID  # the planner checked the goal
        st.nh[v] = 0.0
        st.nh2[v] = 0.0
        return
    cc, fr = sc.cc, spec.frame
    msum = module_values(spec.mfields, fr, sc.cen_b, sc.mvals) if need_sum else 0.0
    # heuristic_of, written out (called, its arrays' reference counts would be updated for every new state)
    if spec.hkind == H_PAPER:
        msum = spec.field4[cc[0] - spec.lo[0], cc[1] - spec.lo[1]]
    st.nh[v] = msum + angle_term(spec.goal, fr.angle_coef, cc, T)
    if two:
        st.nh2[v] = shape_heuristic_of(spec.shape_k, fr, cc, sc.mvals, msum)


@kernel(inline=True)
def _accept(st, u, v, key, gn, mi, goal_key, weight, two):  # noqa: ANN001, ANN202
    """Make u the parent of child v at cost ``gn``: queued, or (closed, anytime mode) put in INCONS."""
    ctr, fv, nflag = st.ctr, st.fv, st.nflag
    ctr[C_GEN] += 1
    st.ng[v] = gn
    st.npar[v] = u
    st.nmove[v] = mi
    hv = st.nh[v]
    if hv < fv[V_BEST_H]:
        fv[V_BEST_H] = hv
    if key == goal_key:
        ctr[C_GOAL] = v
        fv[V_GOAL_G] = gn
    if nflag[v] & CLOSED:
        if not (nflag[v] & INCONS):
            nflag[v] |= INCONS
            st.incons[ctr[C_NINC]] = v
            ctr[C_NINC] += 1
        return
    heap_add(st.heap_f, st.heap_g, st.heap_n, ctr, C_HEAP, gn + weight * hv, gn, v)
    if two and st.nh2[v] < math.inf:
        # (a state the second queue's guidance cannot place stays in the first queue only: an infinite f at
        # the head of a queue would pass for "the goal is not worse than anything left")
        heap_add(st.heap2_f, st.heap2_g, st.heap2_n, ctr, C_HEAP2, gn + weight * st.nh2[v], gn, v)


@kernel(inline=True)
def _relax(st, spec, geo, w, sc, c, u, gu, xa, ya, anytime, lazy, need_sum, two, T):  # noqa: ANN001, ANN202
    """Child ``c`` of the expansion of u: its cost, h, step (now, or lazily when it leaves the queue), its g."""
    mi, key, v, slot = sc.c_mi[c], sc.c_key[c], sc.c_v[c], sc.c_slot[c]
    if v == BLOCKED:
        return
    cc, nflag = sc.cc, st.nflag
    for t in range(len(cc)):
        cc[t] = sc.comps[t] + spec.moves[mi, t]
    cc[2] = cc[2] % T
    if v >= 0 and (((nflag[v] & CHECKED) and not (nflag[v] & VALID)) or ((nflag[v] & CLOSED) and not anytime)):
        return
    gn = _child_cost(st, spec, geo, sc, v, slot, key, gu, mi, xa, ya)
    if gn == math.inf:
        return
    if v < 0:
        v = _new_node(st.htab, slot, key, st.nkey, st.ng, st.npar, st.nmove, nflag, st.ctr, 0)
    if not (nflag[v] & HAVE):
        _first_sight(st, spec, sc, v, key, need_sum, two, T)
    hv = st.nh[v]
    if hv == math.inf or gn + hv >= st.fv[V_PRUNE]:
        # (V_PRUNE: an incumbent's cost, set by the engine when h never overestimates the cost)
        return
    if lazy and not (nflag[v] & (EAGER | CLOSED)):
        # (a closed state improved in the anytime mode is checked at once: it is not popped again before a
        # path through it may be returned)
        nflag[v] |= UNVERIFIED
    elif spec.frame.reverse:
        # (from the child: it overwrites the parent's bounds in w, which only forward tests read)
        if not _edge_ok(st, spec, geo, w, sc, u, v, mi):
            return
    else:
        res = spec.frame.res
        for i in range(len(sc.dk)):
            sc.dk[i] = spec.moves[mi, 2 + i]
        st.ctr[C_STEP_TESTS] += 1
        if not step_clear(geo, w, xa, ya, sc.ma, sc.corners_a, sc.cen_a, xa + spec.moves[mi, 0] * res,
                          ya + spec.moves[mi, 1] * res, sc.dk):
            return
    _accept(st, u, v, key, gn, mi, spec.goal_key, st.fv[V_WEIGHT], two)


# -- the loop ---------------------------------------------------------------------------
@kernel
def run(st, spec, geo, w, sc, exp_limit, anytime, lazy_steps, work_limit, child_limit):  # noqa: ANN001, ANN201
    """Expand until solved, exhausted, ``exp_limit`` total expansions, ``work_limit`` state and step tests, or out
    of room; returns the reason.

    States are tested when they leave the queue; a state found invalid then
    is dropped.  With ``lazy_steps`` steps are checked lazily too (except a
    step that improves an already closed state, in the anytime mode; the
    engine passes ``lazy_steps`` only until the first solution): a child is
    queued on the strength of its state test, and the step that reached it
    is checked when it comes out of the queue (or, for the goal, before it
    is accepted); a node whose step is not free falls back to its best free
    step from an already closed state (:func:`_repair`).  So only the steps
    of expanded states are ever checked, and every path of parent pointers
    from a closed state (or an accepted goal) consists of checked steps.

    After ``child_limit`` children in this call (an expansion counts its
    children, a repair the moves it looks at) the loop stops before the next
    pop (CHUNK_DONE): so one call takes about as long as that many children,
    and with a large successor set it can end between repairs.  Wherever a
    call ends, the search is the same.
    """
    # views without owners: the stages, which take these tuples, then make no atomic reference count
    # updates (see drina.compiled.borrowed); Python holds the arrays meanwhile
    st = borrowed(st)
    spec = borrowed(spec)
    geo = borrowed(geo)
    w = borrowed(w)
    sc = borrowed(sc)
    ctr = st.ctr
    T = geo.ip[I_T]
    M = spec.moves.shape[0]
    # the module sum: for the module heuristic and the second queue (the paper's heuristic needs none)
    need_sum = spec.hkind == H_MODULES or ctr[C_QUEUES] > 1
    seen0 = ctr[C_SEEN]
    while True:
        if (ctr[C_EXP] >= exp_limit or ctr[C_STATE_TESTS] + ctr[C_STEP_TESTS] >= work_limit
                or ctr[C_SEEN] - seen0 >= child_limit):
            return CHUNK_DONE
        if short_of_room(ctr, len(st.nkey), len(st.heap_f), len(st.heap2_f), len(st.htab), M) != ROOM_OK:
            return NEED_ROOM
        code, u, gu = _pop(st, spec, geo, w, sc)
        if code == AGAIN:
            continue
        if code != EXPAND:
            return code
        if not _state_ok(st, spec, geo, sc, u):
            continue
        if (st.nflag[u] & UNVERIFIED) and not _step_ok_or_repaired(st, spec, geo, w, sc, u):
            continue
        xa, ya = _close(st, spec, geo, w, sc, u)
        two = ctr[C_QUEUES] > 1
        nc = _children(st, spec, sc, T)
        for c in range(nc):
            _relax(st, spec, geo, w, sc, c, u, gu, xa, ya, anytime, lazy_steps, need_sum, two, T)
        ctr[C_SEEN] += nc


# -- between the loop's calls -------------------------------------------------------------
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
            push(st, st.ng[u] + weight * st.nh[u], st.ng[u], u)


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
    for u in range(st.ctr[C_NODES]):
        if ((st.nflag[u] & CHECKED) and not (st.nflag[u] & VALID)) or st.nkey[u] == spec.goal_key:
            continue
        pose_of_key(geo, spec, st.nkey[u], comps, m, corners, hinges, cen)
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
