"""Lattice states as single int64 keys (mixed radix over ix, iy, k1..kn), and the tube test, compiled."""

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



@kernel
def decode_many(spec, keys):  # noqa: ANN001, ANN201
    d = len(spec.lo)
    out = np.zeros((len(keys), d), dtype=np.int64)
    comps = np.zeros(d, dtype=np.int64)
    for t in range(len(keys)):
        decode(spec, keys[t], comps)
        out[t] = comps
    return out
