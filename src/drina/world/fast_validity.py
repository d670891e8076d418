"""Compiled validity tests of lattice states and steps for the fast engine (equal to the reference).

The state test (``state_clear``), the step test (``step_clear`` with its
parent bounds), the cheap blocked test on module centres, and batch entry
points for tools; :mod:`drina.world.fast_geometry` builds the tables they
read and states their guarantees.
"""

from __future__ import annotations

import math

from drina.compiled import kernel
from drina.world.collision import EPS
from drina.world.fast_geometry import (
    F_BSIZE,
    F_FCAP,
    F_H,
    F_HF,
    F_OBS_THR,
    F_RCIRC,
    F_RIN,
    F_SIDE,
    F_STEP,
    F_W,
    F_WALL_THR,
    I_BNX,
    I_BNY,
    I_N,
    I_NEDGE,
    I_T,
    fk,
)
from drina.world.fast_primitives import convex_hull, hull_meets_inset_square, poly_seg_dist, sat_penetration


# -- clearance --------------------------------------------------------------------
@kernel(inline=True)
def _field_near(field, hf, px, py):  # noqa: ANN001, ANN202
    """(field value at the nearest field point, distance to that point); ``hf``: the field's spacing.

    (The field, not the Geo tuple: an inlined function that takes a tuple
    still updates the reference count of every array in it, on every call.)
    """
    i = int(round(px / hf))
    j = int(round(py / hf))
    nx = field.shape[0]
    ny = field.shape[1]
    if i < 0:
        i = 0
    elif i >= nx:
        i = nx - 1
    if j < 0:
        j = 0
    elif j >= ny:
        j = ny - 1
    dx = px - i * hf
    dy = py - j * hf
    return field[i, j], math.sqrt(dx * dx + dy * dy)


@kernel
def _points_clear_of_edge(pts, k, ax, ay, bx, by, thr):  # noqa: ANN001, ANN201
    """Sufficient: all points lie on one side of the edge's line, or beyond one of its ends, by thr."""
    ex = bx - ax
    ey = by - ay
    ln = math.sqrt(ex * ex + ey * ey)
    if ln == 0.0:
        return False
    ux = ex / ln
    uy = ey / ln
    smin = math.inf
    smax = -math.inf
    tmin = math.inf
    tmax = -math.inf
    for i in range(k):
        vx = pts[i, 0] - ax
        vy = pts[i, 1] - ay
        sv = ux * vy - uy * vx
        tv = ux * vx + uy * vy
        smin = min(smin, sv)
        smax = max(smax, sv)
        tmin = min(tmin, tv)
        tmax = max(tmax, tv)
    return smin >= thr or smax <= -thr or tmin >= ln + thr or tmax <= -thr


@kernel
def _poly_obstacles_clear(geo, poly, k, is_hull, hull):  # noqa: ANN001, ANN201
    """Exact: every obstacle edge keeps the clearance from the convex hull of poly[:k].

    With ``is_hull`` the points already are a convex ccw polygon; otherwise
    their hull is built into ``hull`` only if some edge is not trivially clear.
    """
    thr = geo.fp[F_OBS_THR]
    if geo.ip[I_NEDGE] == 0:
        return True
    x0 = poly[0, 0]
    x1 = x0
    y0 = poly[0, 1]
    y1 = y0
    for i in range(1, k):
        x0 = min(x0, poly[i, 0])
        x1 = max(x1, poly[i, 0])
        y0 = min(y0, poly[i, 1])
        y1 = max(y1, poly[i, 1])
    x0 -= thr
    y0 -= thr
    x1 += thr
    y1 += thr
    bs = geo.fp[F_BSIZE]
    bnx = geo.ip[I_BNX]
    bny = geo.ip[I_BNY]
    i0 = max(int(math.floor(x0 / bs)), 0)
    i1 = min(int(math.floor(x1 / bs)), bnx - 1)
    j0 = max(int(math.floor(y0 / bs)), 0)
    j1 = min(int(math.floor(y1 / bs)), bny - 1)
    stamp = geo.stamp
    ne = geo.ip[I_NEDGE]
    stamp[ne] += 1
    q = stamp[ne]
    edges = geo.edges
    for i in range(i0, i1 + 1):
        for j in range(j0, j1 + 1):
            b = i * bny + j
            for t in range(geo.bstart[b], geo.bstart[b + 1]):
                e = geo.bitems[t]
                if stamp[e] == q:
                    continue
                stamp[e] = q
                ax, ay, bx, by = edges[e, 0], edges[e, 1], edges[e, 2], edges[e, 3]
                if max(ax, bx) < x0 or min(ax, bx) > x1 or max(ay, by) < y0 or min(ay, by) > y1:
                    continue
                if _points_clear_of_edge(poly, k, ax, ay, bx, by, thr):
                    continue
                if not is_hull:
                    k = convex_hull(poly, k, hull)
                    poly = hull
                    is_hull = True
                if poly_seg_dist(poly, k, ax, ay, bx, by) < thr:
                    return False
    return True


@kernel
def _wall_clear(geo, pts, k):  # noqa: ANN001, ANN201
    thr = geo.fp[F_WALL_THR]
    W = geo.fp[F_W]
    H = geo.fp[F_H]
    for i in range(k):
        x = pts[i, 0]
        y = pts[i, 1]
        if x < thr or W - x < thr or y < thr or H - y < thr:
            return False
    return True


@kernel
def square_clear(geo, sq, cx, cy):  # noqa: ANN001, ANN201
    """A module square (4 ccw corners, centre cx, cy) keeps its clearance from walls and obstacles."""
    field = geo.field
    hf = geo.fp[F_HF]
    if not _wall_clear(geo, sq, 4):
        return False
    thr = geo.fp[F_OBS_THR]
    fv, d = _field_near(field, hf, cx, cy)
    if fv - d - geo.fp[F_RCIRC] >= thr:
        return True
    if fv < geo.fp[F_FCAP]:
        ub = fv + d - geo.fp[F_RIN]
        if ub < 0.0:
            ub = 0.0
        if ub < thr:
            return False
    return _poly_obstacles_clear(geo, sq, 4, True, sq)


@kernel
def hull_clear(geo, pts, k, hull):  # noqa: ANN001, ANN201
    """The convex hull of pts[:k] keeps its clearance (it must contain a valid square: see the module doc)."""
    field = geo.field
    hf = geo.fp[F_HF]
    if not _wall_clear(geo, pts, k):
        return False
    cx = 0.0
    cy = 0.0
    for i in range(k):
        cx += pts[i, 0]
        cy += pts[i, 1]
    cx /= k
    cy /= k
    r2 = 0.0
    for i in range(k):
        dx = pts[i, 0] - cx
        dy = pts[i, 1] - cy
        r2 = max(r2, dx * dx + dy * dy)
    fv, d = _field_near(field, hf, cx, cy)
    if fv - d - math.sqrt(r2) >= geo.fp[F_OBS_THR]:
        return True
    return _poly_obstacles_clear(geo, pts, k, False, hull)


# -- states and steps -------------------------------------------------------------
@kernel
def centres_of(corners, cen):  # noqa: ANN001, ANN201
    n = corners.shape[0]
    for i in range(n):
        cen[i, 0] = 0.25 * (corners[i, 0, 0] + corners[i, 1, 0] + corners[i, 2, 0] + corners[i, 3, 0])
        cen[i, 1] = 0.25 * (corners[i, 0, 1] + corners[i, 1, 1] + corners[i, 2, 1] + corners[i, 3, 1])


@kernel
def state_clear(geo, corners, cen):  # noqa: ANN001, ANN201
    """A state (its corners and module centres) is free of collisions with the world and itself.

    Cheap tests first, for every module, so that a state one of them rejects
    runs no exact test at all: the walls (corners); the clearance field's
    bounds (free: the circumscribed disc keeps the clearance, or the four
    discs about the square's quarters do; blocked: the inscribed disc or a
    corner comes too close); two non-adjacent centres closer than a side.
    Then the exact square tests of the undecided modules, and the exact
    self-collision test of close pairs.  (Written out with indices and the
    parameters read once: in the compiled loop this is several times faster
    than calling a helper per module.)
    """
    field = geo.field
    hf = geo.fp[F_HF]
    n = geo.ip[I_N]
    if n > 62:
        return _state_clear_plain(geo, corners, cen)
    fp = geo.fp
    wthr = fp[F_WALL_THR]
    W = fp[F_W]
    H = fp[F_H]
    thr = fp[F_OBS_THR]
    cap = fp[F_FCAP]
    rc = fp[F_RCIRC]
    rin = fp[F_RIN]
    pending = 0
    for i in range(n):
        for v in range(4):
            x = corners[i, v, 0]
            y = corners[i, v, 1]
            if x < wthr or W - x < wthr or y < wthr or H - y < wthr:
                return False
        cx = cen[i, 0]
        cy = cen[i, 1]
        fv, d = _field_near(field, hf, cx, cy)
        if fv - d - rc >= thr:
            continue
        if fv < cap and max(fv + d - rin, 0.0) < thr:
            return False
        free = True
        for v in range(4):
            x = corners[i, v, 0]
            y = corners[i, v, 1]
            fv, d = _field_near(field, hf, x, y)
            if fv < cap and fv + d < thr:
                return False
            if free:
                fv, d = _field_near(field, hf, 0.5 * (x + cx), 0.5 * (y + cy))
                if fv - d - 0.5 * rc < thr:
                    free = False
        if not free:
            pending |= 1 << i
    L = fp[F_SIDE]
    far2 = 2.0 * L * L
    near2 = (L - 2 * EPS) * (L - 2 * EPS)
    close = False
    for a in range(n):
        for b in range(a + 2, n):
            dx = cen[a, 0] - cen[b, 0]
            dy = cen[a, 1] - cen[b, 1]
            d2 = dx * dx + dy * dy
            if d2 < near2:
                return False
            if d2 < far2:
                close = True
    if pending:
        for i in range(n):
            if (pending >> i) & 1 and not _poly_obstacles_clear(geo, corners[i], 4, True, corners[i]):
                return False
    if close:
        for a in range(n):
            for b in range(a + 2, n):
                dx = cen[a, 0] - cen[b, 0]
                dy = cen[a, 1] - cen[b, 1]
                if dx * dx + dy * dy < far2 and sat_penetration(corners[a], corners[b]) > EPS:
                    return False
    return True


@kernel(inline=True)
def centres_blocked(field, fp, cen):  # noqa: ANN001, ANN201
    """Whether the module centres alone show a state blocked: :func:`state_clear`'s rejections that need no corners.

    A module's inscribed disc reaches past the wall threshold (then so does
    one of its corners) or, by the clearance field, into an obstacle; or two
    non-adjacent centres are closer than a side.  Every state this rejects,
    :func:`state_clear` rejects too, so the search can drop such a state
    when it first meets it instead of queueing it (most of the states a
    search in a confined map pops are blocked).  (The field and parameters,
    not the Geo tuple: the search loop calls this for every new state.)
    """
    hf = fp[F_HF]
    wthr = fp[F_WALL_THR]
    W = fp[F_W]
    H = fp[F_H]
    thr = fp[F_OBS_THR]
    cap = fp[F_FCAP]
    rin = fp[F_RIN]
    n = cen.shape[0]
    for i in range(n):
        cx = cen[i, 0]
        cy = cen[i, 1]
        if cx - rin < wthr or W - cx - rin < wthr or cy - rin < wthr or H - cy - rin < wthr:
            return True
        fv, d = _field_near(field, hf, cx, cy)
        if fv < cap and max(fv + d - rin, 0.0) < thr:
            return True
    L = fp[F_SIDE]
    near2 = (L - 2 * EPS) * (L - 2 * EPS)
    for a in range(n):
        for b in range(a + 2, n):
            dx = cen[a, 0] - cen[b, 0]
            dy = cen[a, 1] - cen[b, 1]
            if dx * dx + dy * dy < near2:
                return True
    return False


@kernel
def _state_clear_plain(geo, corners, cen):  # noqa: ANN001, ANN202
    """:func:`state_clear` module by module (for chains too long for its bit mask)."""
    n = geo.ip[I_N]
    for i in range(n):
        if not square_clear(geo, corners[i], cen[i, 0], cen[i, 1]):
            return False
    L = geo.fp[F_SIDE]
    far2 = 2.0 * L * L
    for a in range(n):
        for b in range(a + 2, n):
            dx = cen[a, 0] - cen[b, 0]
            dy = cen[a, 1] - cen[b, 1]
            d2 = dx * dx + dy * dy
            if d2 >= far2:
                continue
            if d2 < (L - 2 * EPS) * (L - 2 * EPS):
                return False
            if sat_penetration(corners[a], corners[b]) > EPS:
                return False
    return True


@kernel
def parent_bounds(geo, w, corners_a, cen_a, hinges_a):  # noqa: ANN001, ANN201
    """Per-state data for the cheap whole-step test of :func:`step_clear` (call once per expanded state).

    ``w.lb[i]``: a lower bound on module i's clearance from the obstacles;
    ``w.wall[i]``: its corners' distance to the wall; ``w.rad[i, j]``: the
    largest distance from rotation centre j (module 1's centre for j = 0,
    else hinge P_j) to a corner of module i, for j <= i.
    """
    field = geo.field
    hf = geo.fp[F_HF]
    n = geo.ip[I_N]
    W = geo.fp[F_W]
    H = geo.fp[F_H]
    rc = geo.fp[F_RCIRC]
    for i in range(n):
        fv, d = _field_near(field, hf, cen_a[i, 0], cen_a[i, 1])
        w.lb[i] = fv - d - rc
        wl = math.inf
        for v in range(4):
            x = corners_a[i, v, 0]
            y = corners_a[i, v, 1]
            wl = min(wl, x, W - x, y, H - y)
        w.wall[i] = wl
        for j in range(i + 1):
            if j == 0:
                cx = cen_a[0, 0]
                cy = cen_a[0, 1]
            else:
                cx = hinges_a[j, 0]
                cy = hinges_a[j, 1]
            r2 = 0.0
            for v in range(4):
                ex = corners_a[i, v, 0] - cx
                ey = corners_a[i, v, 1] - cy
                r2 = max(r2, ex * ex + ey * ey)
            w.rad[i, j] = math.sqrt(r2)


@kernel(inline=True)
def _bounds_show_free(geo, rad, rhos, lb, wall, safe, cen_a, dk, dx, dy):  # noqa: ANN001, ANN202
    """The cheap whole-step bound: every point of module i stays within rho_i of where it starts (translation
    length plus arc lengths), and so do all the reference's hull points; a module is safe when its start
    clearance exceeds rho_i (see parent_bounds).  Sets ``rhos`` and ``safe`` (``w.rho``, ``w.safe``; ``rad``,
    ``lb`` and ``wall`` are ``w``'s too: the step test's phases take arrays, not the tuples, whose every array
    would have its reference count updated where the phase is inlined); True when the whole step is free by
    the bounds alone (every module safe, no two modules that could meet)."""
    n = geo.ip[I_N]
    thr = geo.fp[F_OBS_THR]
    wthr = geo.fp[F_WALL_THR]
    rc = geo.fp[F_RCIRC]
    step = geo.fp[F_STEP]
    tr = math.sqrt(dx * dx + dy * dy)
    all_safe = True
    for i in range(n):
        rho = tr
        for j in range(i + 1):
            if dk[j] != 0:
                rho += abs(dk[j]) * step * rad[i, j]
        rhos[i] = rho
        ok = lb[i] - rho >= thr and wall[i] - rho >= wthr
        safe[i] = ok
        if not ok:
            all_safe = False
    if not all_safe:
        return False
    for j in range(1, n):
        if dk[j] == 0:
            continue
        for a in range(j):
            for b in range(max(j, a + 2), n):
                ex = cen_a[a, 0] - cen_a[b, 0]
                ey = cen_a[a, 1] - cen_a[b, 1]
                lim = 2.0 * rc + rhos[a] + rhos[b]
                if ex * ex + ey * ey < lim * lim:
                    return False
    return True


@kernel(inline=True)
def _translation_clear(geo, pts, c0, safe, hull, corners_a, cen_a, dx, dy):  # noqa: ANN001, ANN202
    """The linear move: each module not safe by the bounds sweeps the hull of its corners before and after.
    Leaves the corners after it in ``c0`` (``pts``, ``c0``, ``safe`` and ``hull`` are ``w``'s)."""
    n = geo.ip[I_N]
    for i in range(n):
        for v in range(4):
            c0[i, v, 0] = corners_a[i, v, 0] + dx
            c0[i, v, 1] = corners_a[i, v, 1] + dy
    if dx == 0.0 and dy == 0.0:
        return True
    for i in range(n):
        if safe[i]:
            continue
        for v in range(4):
            pts[v, 0] = corners_a[i, v, 0]
            pts[v, 1] = corners_a[i, v, 1]
            pts[4 + v, 0] = c0[i, v, 0]
            pts[4 + v, 1] = c0[i, v, 1]
        if not _wall_clear(geo, pts, 8):
            return False
        fv, d = _field_near(geo.field, geo.fp[F_HF], cen_a[i, 0] + 0.5 * dx, cen_a[i, 1] + 0.5 * dy)
        if fv - d - geo.fp[F_RCIRC] - 0.5 * math.sqrt(dx * dx + dy * dy) >= geo.fp[F_OBS_THR]:
            continue
        if not _poly_obstacles_clear(geo, pts, 8, False, hull):
            return False
    return True


@kernel(inline=True)
def _turn_points(pts, c0, c1, i, ccx, ccy, scale):  # noqa: ANN001, ANN202
    """The 12 points whose hull module i sweeps in one hinge's turn: its corners before and after, and the
    apex points of their arcs about the centre (ccx, ccy)."""
    for v in range(4):
        pts[v, 0] = c0[i, v, 0]
        pts[v, 1] = c0[i, v, 1]
        pts[4 + v, 0] = c1[i, v, 0]
        pts[4 + v, 1] = c1[i, v, 1]
        pts[8 + v, 0] = ccx + (0.5 * (c0[i, v, 0] + c1[i, v, 0]) - ccx) * scale
        pts[8 + v, 1] = ccy + (0.5 * (c0[i, v, 1] + c1[i, v, 1]) - ccy) * scale


@kernel(inline=True)
def _disc(pts, k):  # noqa: ANN001, ANN202
    """The centre and radius of a disc that holds the first k points (their mean; the farthest one's distance)."""
    bx = 0.0
    by = 0.0
    for v in range(k):
        bx += pts[v, 0]
        by += pts[v, 1]
    bx /= k
    by /= k
    r2 = 0.0
    for v in range(k):
        ex = pts[v, 0] - bx
        ey = pts[v, 1] - by
        r2 = max(r2, ex * ex + ey * ey)
    return bx, by, math.sqrt(r2)


@kernel(inline=True)
def _turn_misses_fixed(pts, hull, rho, rc, side, cen_a, c0, c1, i, j, ccx, ccy, scale, bx, by, rb):  # noqa: ANN001, ANN202
    """Whether module i's sweep in hinge j's turn (its 12 points in ``pts``, within the disc (bx, by, rb))
    misses every fixed module a < j.

    It takes ``w``'s arrays and ``geo``'s numbers, not the tuples: inlined in
    the loop over modules, a tuple argument would update the reference count
    of each of its arrays there."""
    hk = -1
    for a in range(0, j):
        if i <= a + 1:
            continue
        ex = cen_a[a, 0] - cen_a[i, 0]
        ey = cen_a[a, 1] - cen_a[i, 1]
        lim = 2.0 * rc + rho[a] + rho[i]
        if ex * ex + ey * ey >= lim * lim:
            continue
        ax = 0.25 * (c0[a, 0, 0] + c0[a, 1, 0] + c0[a, 2, 0] + c0[a, 3, 0])
        ay = 0.25 * (c0[a, 0, 1] + c0[a, 1, 1] + c0[a, 2, 1] + c0[a, 3, 1])
        ex = ax - bx
        ey = ay - by
        if ex * ex + ey * ey >= (rc + rb) * (rc + rb):
            continue
        if hk < 0:
            # rebuild the 12 points (hull_clear may have sorted them) and their hull
            _turn_points(pts, c0, c1, i, ccx, ccy, scale)
            hk = convex_hull(pts, 12, hull)
        if hull_meets_inset_square(hull, hk, c0[a], side):
            return False
    return True


@kernel
def step_clear(geo, w, xa, ya, ma, corners_a, cen_a, xb, yb, dk):  # noqa: ANN001, ANN201
    """The step from state a (with its corners and centres) to b = a + move is free along its motion.

    ``ma`` are a's cumulative angle indices, ``dk`` the move's hinge steps
    (k_1 .. k_n); b's position is (xb, yb).  Follows
    :meth:`drina.world.collision.CollisionChecker.steps_valid`: the cheap
    bounds first, then the linear move, then each changed hinge in chain
    order (the modules it carries sweep their corners' hull with the arcs'
    apex points; against the obstacles and the fixed modules).
    """
    n = geo.ip[I_N]
    T = geo.ip[I_T]
    dx = xb - xa
    dy = yb - ya
    m, pts, hull, safe, rho = w.m, w.pts, w.hull, w.safe, w.rho
    c0, c1, h0, h1 = w.c0, w.c1, w.h0, w.h1
    if _bounds_show_free(geo, w.rad, rho, w.lb, w.wall, safe, cen_a, dk, dx, dy):
        return True
    if not _translation_clear(geo, pts, c0, safe, hull, corners_a, cen_a, dx, dy):
        return False
    rc, side = geo.fp[F_RCIRC], geo.fp[F_SIDE]
    for i in range(n):
        m[i] = ma[i]
    have_h0 = False
    for j in range(n):
        s = dk[j]
        if s == 0:
            continue
        if j > 0 and not have_h0:
            fk(geo, xb, yb, m, c1, h0)  # hinge points of the current configuration
            have_h0 = True
        ccx = xb if j == 0 else h0[j, 0]
        ccy = yb if j == 0 else h0[j, 1]
        for i in range(j, n):
            m[i] = (m[i] + s) % T
        fk(geo, xb, yb, m, c1, h1)
        scale = geo.apex_scale[abs(s)]
        for i in range(j, n):
            _turn_points(pts, c0, c1, i, ccx, ccy, scale)
            bx, by, rb = _disc(pts, 12)  # (before hull_clear reorders the points)
            if not safe[i] and not hull_clear(geo, pts, 12, hull):
                return False
            if not _turn_misses_fixed(pts, hull, rho, rc, side, cen_a, c0, c1, i, j, ccx, ccy, scale, bx, by, rb):
                return False
        # the configuration after this phase becomes the next phase's start
        for i in range(n):
            for v in range(4):
                c0[i, v, 0] = c1[i, v, 0]
                c0[i, v, 1] = c1[i, v, 1]
            h0[i, 0] = h1[i, 0]
            h0[i, 1] = h1[i, 1]
        have_h0 = True
    return True
