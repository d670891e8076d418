"""The fast engine's hash table of states, compiled: open addressing, linear probing, key and node side by side."""

from __future__ import annotations

from drina.compiled import kernel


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
