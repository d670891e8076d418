"""Lattice states as single int64 keys (mixed radix over ix, iy, k1..kn), compiled."""

from __future__ import annotations

import numpy as np

from drina.compiled import kernel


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


@kernel
def decode_many(spec, keys):  # noqa: ANN001, ANN201
    d = len(spec.lo)
    out = np.zeros((len(keys), d), dtype=np.int64)
    comps = np.zeros(d, dtype=np.int64)
    for t in range(len(keys)):
        decode(spec, keys[t], comps)
        out[t] = comps
    return out
