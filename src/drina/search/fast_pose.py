"""A lattice state's pose and a step's module travel, compiled: the two things every stage of the loop needs."""

from __future__ import annotations

import math

from drina.compiled import kernel
from drina.search.fast_keys import decode
from drina.world.fast_geometry import cumulative, fk
from drina.world.fast_validity import centres_of


@kernel(inline=True)
def pose(geo, spec, comps, m, corners, hinges, cen):  # noqa: ANN001, ANN201
    """The pose of the state with lattice components ``comps``: its cumulative angles ``m``, module corners,
    hinges and centres (written into the arrays); returns its reference position (x, y)."""
    fr = spec.frame
    x = fr.x0 + (comps[0] - spec.lo[0]) * fr.res
    y = fr.y0 + (comps[1] - spec.lo[1]) * fr.res
    cumulative(geo, comps, m)
    fk(geo, x, y, m, corners, hinges)
    centres_of(corners, cen)
    return x, y


@kernel(inline=True)
def pose_of_key(geo, spec, key, comps, m, corners, hinges, cen):  # noqa: ANN001, ANN201
    """:func:`pose` of the state with ``key`` (its components decoded into ``comps``)."""
    decode(spec, key, comps)
    return pose(geo, spec, comps, m, corners, hinges, cen)


@kernel(inline=True)
def travel(cen_a, cen_b):  # noqa: ANN001, ANN201
    """The module travel of a step: the distance each module centre moves from ``cen_a`` to ``cen_b``, summed."""
    tr = 0.0
    for i in range(cen_a.shape[0]):
        ex = cen_b[i, 0] - cen_a[i, 0]
        ey = cen_b[i, 1] - cen_a[i, 1]
        tr += math.sqrt(ex * ex + ey * ey)
    return tr
