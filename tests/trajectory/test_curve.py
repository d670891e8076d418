"""The C1 curve through the smoothed points: through every stop, velocity continuous, close to the polyline."""

from __future__ import annotations

import numpy as np

from drina.trajectory.curve import GRID, checked_stops, grid_configs, regions

RNG = np.random.default_rng(3)
POINTS = np.cumsum(RNG.uniform(-0.5, 0.5, size=(30, 4)), axis=0)
STOPS = np.zeros(30, dtype=bool)
STOPS[[0, 11, 12, 29]] = True


def test_the_curve_passes_every_stop_and_ends_where_the_points_do() -> None:
    g = grid_configs(POINTS, STOPS)
    assert len(g) == GRID * (len(POINTS) - 1) + 1
    np.testing.assert_allclose(g[np.flatnonzero(STOPS) * GRID], POINTS[STOPS], atol=1e-12)


def test_the_velocity_is_continuous_but_at_stops() -> None:
    reg = regions(POINTS, STOPS)
    j = np.arange(len(reg.vertex) - 1)
    sigma = (j + 1) / GRID  # where interval j ends and j + 1 begins
    _, end, _ = reg.at(j, sigma)
    _, start, _ = reg.at(j + 1, sigma)
    at_stop = np.isin(sigma, np.flatnonzero(STOPS))
    np.testing.assert_allclose(end[~at_stop], start[~at_stop], atol=1e-12)
    assert np.abs(end[at_stop] - start[at_stop]).max() > 0.1  # a corner where the robot rests


def test_the_curve_stays_within_an_eighth_of_the_turn_at_each_point() -> None:
    g = grid_configs(POINTS, STOPS)
    k = np.arange(1, len(POINTS) - 1)
    k = k[~STOPS[k]]
    turn = np.linalg.norm(POINTS[k + 1] - 2 * POINTS[k] + POINTS[k - 1], axis=1)
    np.testing.assert_allclose(np.linalg.norm(g[k * GRID] - POINTS[k], axis=1), turn / 8, rtol=1e-9)


class _Pillar:
    """A checker that rejects the states in a small box (only the ends of a step are looked at)."""

    def __init__(self, x: tuple[float, float], y: tuple[float, float]) -> None:
        self.x, self.y = x, y

    def states_valid(self, x, y, q):  # noqa: ANN001, ANN201
        x, y = np.asarray(x), np.asarray(y)
        return ~((self.x[0] < x) & (x < self.x[1]) & (self.y[0] < y) & (y < self.y[1]))

    def steps_valid(self, x0, y0, q0, x1, y1, q1):  # noqa: ANN001, ANN201
        return self.states_valid(x0, y0, q0) & self.states_valid(x1, y1, q1)


def test_a_point_where_the_curve_would_collide_becomes_a_stop() -> None:
    # a sharp bend at (1, 0.5): the curve cuts inside it, to (0.75, 0.5), where the polyline does not go
    pts = np.array([[0, 0, 0, 0], [1, 0.5, 0, 0], [0, 1, 0, 0], [0, 2, 0, 0]], dtype=float)
    stops = np.array([True, False, False, True])
    np.testing.assert_allclose(grid_configs(pts, stops)[GRID, :2], [0.75, 0.5])
    assert not checked_stops(_Pillar((0.7, 0.8), (0.6, 0.7)), pts, stops)[1:3].any()  # nothing in the way
    out = checked_stops(_Pillar((0.7, 0.8), (0.48, 0.52)), pts, stops)
    assert out[1] and not out[2]  # the curve goes through point 1 now, and misses the pillar
    assert _Pillar((0.7, 0.8), (0.48, 0.52)).states_valid(*grid_configs(pts, out)[:, :2].T, None).all()
