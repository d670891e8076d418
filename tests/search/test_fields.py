"""The distance fields made in turns are grid_dijkstra's, and a deadline stops them."""

import time

import numpy as np
import pytest

from drina.search import fields
from drina.search.fields import FieldTimeout, distance_field

from .reference_dijkstra import grid_dijkstra


@pytest.mark.parametrize("neighbourhood", [4, 8, 16])
def test_the_same_distances_as_grid_dijkstra(monkeypatch, neighbourhood):
    monkeypatch.setattr(fields, "POPS_PER_TURN", 7)  # many turns, queue growth between them
    rng = np.random.default_rng(neighbourhood)
    for _ in range(5):
        free = rng.random((40, 30)) < 0.75
        si, sj = rng.integers(0, 40, 3), rng.integers(0, 30, 3)
        sd = rng.random(3)
        want = grid_dijkstra(free, si, sj, sd, 0.5, neighbourhood)
        got, exact_to = distance_field(free, si, sj, sd, 0.5, neighbourhood)
        assert np.array_equal(want, got) and exact_to == np.inf


def test_a_probed_field_is_exact_near_and_a_lower_bound_beyond(monkeypatch):
    monkeypatch.setattr(fields, "POPS_PER_TURN", 100)  # the probe is looked at between turns
    free = np.ones((200, 200), dtype=bool)
    free[100, 20:180] = False
    want = grid_dijkstra(free, np.array([10]), np.array([10]), np.array([0.0]), 1.0, 16)
    got, exact_to = distance_field(free, np.array([10]), np.array([10]), np.array([0.0]), 1.0, 16,
                                   probe=(30, 40), reach=(1.5, 10.0))
    assert exact_to == pytest.approx(1.5 * want[30, 40] + 10.0)
    near = want <= exact_to
    assert np.array_equal(got[near], want[near]) and near.sum() < free.sum()
    assert np.all(got[~near & free] == exact_to) and np.all(got[~near & free] <= want[~near & free])
    assert np.all(np.isinf(got[~free]))


def test_a_passed_deadline_stops_the_field():
    free = np.ones((300, 300), dtype=bool)
    with pytest.raises(FieldTimeout):
        distance_field(free, np.array([0]), np.array([0]), np.array([0.0]), 1.0, 16, deadline=time.perf_counter())



def test_slow_cells_make_the_field_go_round_them_and_lose_no_cell():
    free = np.ones((60, 60), dtype=bool)
    free[30, :] = False
    free[30, 10] = True  # a short way through the wall, which will be slow ...
    free[30, 58] = True  # ... and a long one
    slow = np.zeros_like(free)
    slow[30, 10] = True
    seed = (np.array([20]), np.array([10]), np.array([0.0]))
    plain, _ = distance_field(free, *seed, 1.0, 8)
    got, _ = distance_field(free, *seed, 1.0, 8, slow=slow, slow_factor=100.0)
    assert plain[40, 10] < 25 < got[40, 10]  # through the slow cell at its length, then round it
    assert np.array_equal(np.isfinite(got), np.isfinite(plain))  # every cell still reached
    assert np.array_equal(distance_field(free, *seed, 1.0, 8, slow=slow, slow_factor=1.0)[0], plain)
    assert np.all(got >= plain)
