"""The fast engine's open-addressing hash table of states and its binary heap (min f, then max g), compiled."""

from __future__ import annotations

from drina.compiled import kernel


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
