"""The fast engine's compiled hash table (keys beside their nodes in the slots), against a dict."""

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
