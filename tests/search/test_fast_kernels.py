"""The fast engine's compiled hash table (against a dict) and open list (against sorting)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from drina.search import fast_kernels as K


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(0, 2**62 - 1), unique=True, max_size=200), st.lists(st.integers(0, 2**62 - 1), max_size=50))
def test_hash_table_finds_what_was_put_and_nothing_else(keys: list[int], probes: list[int]) -> None:
    htab = np.full((512, 2), -1, dtype=np.int64)
    nkey = np.zeros(len(keys), dtype=np.int64)
    for node, key in enumerate(keys):
        found, slot = K.hash_find(htab, key)
        assert found == -1
        K.hash_put(htab, slot, key, node)
        nkey[node] = key
    expect = {k: i for i, k in enumerate(keys)}
    for key in keys + probes:
        assert K.hash_find(htab, key)[0] == expect.get(key, -1)
    # a larger table rebuilt from the node keys answers the same
    big = np.full((1024, 2), -1, dtype=np.int64)
    K.rehash(big, nkey, len(keys))
    for key in keys + probes:
        assert K.hash_find(big, key)[0] == expect.get(key, -1)


# f and g from a few values, so that ties in f (broken by the larger g) and in both are common
_entry = st.tuples(st.sampled_from([0.0, 0.5, 1.0, 2.5, 7.0, float("inf")]), st.sampled_from([0.0, 1.0, 3.0]))


@settings(max_examples=80, deadline=None)
@given(st.lists(st.lists(_entry, max_size=40), min_size=1, max_size=6), st.lists(st.integers(0, 30), min_size=6, max_size=6))
def test_open_list_pops_least_f_then_largest_g(batches: list[list[tuple[float, float]]], pops: list[int]) -> None:
    size = sum(len(b) for b in batches)
    hf, hg, hn = np.zeros(max(size, 1)), np.zeros(max(size, 1)), np.zeros(max(size, 1), dtype=np.int64)
    n, node, live = 0, 0, []
    # pushes and pops interleaved, as in the search
    for batch, k in zip(batches, pops, strict=False):
        for f, g in batch:
            n = K.heap_push(hf, hg, hn, n, f, g, node)
            live.append((f, -g, node))
            node += 1
        for _ in range(min(k, n)):
            top = (hf[0], -hg[0])
            best = min((f, mg) for f, mg, _ in live)
            assert top == best
            # the node popped is one of those with that (f, g), and it is removed
            match = [e for e in live if (e[0], e[1]) == top and e[2] == hn[0]]
            assert match
            live.remove(match[0])
            n = K.heap_pop(hf, hg, hn, n)
    assert n == len(live)
    assert sorted(live) == sorted((hf[i], -hg[i], hn[i]) for i in range(n))
