"""The compiled passes: the closed-form interval of u against brute force, and the passes' guarantees."""

from __future__ import annotations

import numpy as np

from drina.trajectory.topp import _range, passes

RNG = np.random.default_rng(7)


def _brute(a: np.ndarray, b: np.ndarray, lim: np.ndarray, x: float) -> np.ndarray:
    """The u of a fine grid that keep every |a u + b x| <= lim."""
    u = np.linspace(-50, 50, 200001)
    norms = np.linalg.norm(a[None] * u[:, None, None] + b[None] * x, axis=-1)
    return u[(norms <= lim[None]).all(axis=1)]


def test_the_interval_of_u_is_that_of_the_bounds() -> None:
    for _ in range(30):
        a, b = RNG.normal(size=(3, 2)), RNG.normal(size=(3, 2))
        lim, x = RNG.uniform(1, 5, size=3), float(RNG.uniform(0, 3))
        lo, hi = _range(a, b, lim, x)
        if max(abs(lo), abs(hi)) > 45 and lo <= hi:  # beyond the brute force's grid
            continue
        ok = _brute(a, b, lim, x)
        if len(ok) == 0:
            assert lo > hi - 1e-3
        else:
            assert abs(ok.min() - lo) < 1e-3 and abs(ok.max() - hi) < 1e-3


def test_passes_rest_at_the_caps_and_keep_every_bound() -> None:
    count, delta = 200, 0.25
    a = RNG.normal(size=(count, 4, 2))
    b = RNG.normal(scale=0.3, size=(count, 4, 2))
    lim = np.full(4, 2.0)
    cap = np.full(count + 1, 4.0)
    cap[[0, 80, count]] = 0.0
    x = passes(a, b, lim, cap, delta)
    assert x[0] == x[80] == x[count] == 0 and (x <= cap + 1e-12).all() and x.max() > 0
    u = np.diff(x) / (2 * delta)
    norms = np.linalg.norm(a * u[:, None, None] + b * x[:-1, None, None], axis=-1)
    assert (norms <= lim + 1e-6).all()
