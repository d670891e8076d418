"""The fast engine's open lists, compiled: binary heaps of (f, g, node), least f first, then greatest g."""

from __future__ import annotations

from drina.compiled import kernel
from drina.search.fast_layout import C_HEAP, C_HEAP2, C_QUEUES, CLOSED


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


@kernel(inline=True)
def heap_add(hf, hg, hn, ctr, slot, f, g, node):  # noqa: ANN001, ANN201
    """Push onto the heap whose size is ``ctr[slot]``."""
    ctr[slot] = heap_push(hf, hg, hn, ctr[slot], f, g, node)


@kernel
def push(st, f, g, node):  # noqa: ANN001, ANN201
    """Push a node onto the search's first open list."""
    heap_add(st.heap_f, st.heap_g, st.heap_n, st.ctr, C_HEAP, f, g, node)


@kernel
def push2(st, f, g, node):  # noqa: ANN001, ANN201
    """Push a node onto the search's second open list (the straight queue)."""
    heap_add(st.heap2_f, st.heap2_g, st.heap2_n, st.ctr, C_HEAP2, f, g, node)


@kernel
def compact_queues(st):  # noqa: ANN001, ANN201
    """Drop the open lists' stale entries (closed nodes, and nodes queued again since with a lower g) in place.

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
