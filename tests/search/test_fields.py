"""The distance fields made in turns are grid_dijkstra's, and a deadline stops them."""

import time

import numpy as np
import pytest

from drina.search import fast_kernels as K
from drina.search import fields
from drina.search.fields import FieldTimeout, distance_field


@pytest.mark.parametrize("neighbourhood", [4, 8, 16])
def test_the_same_distances_as_grid_dijkstra(monkeypatch, neighbourhood):
    monkeypatch.setattr(fields, "POPS_PER_TURN", 7)  # many turns, queue growth between them
    rng = np.random.default_rng(neighbourhood)
    for _ in range(5):
        free = rng.random((40, 30)) < 0.75
        si, sj = rng.integers(0, 40, 3), rng.integers(0, 30, 3)
        sd = rng.random(3)
        want = K.grid_dijkstra(free, si, sj, sd, 0.5, neighbourhood)
        got = distance_field(free, si, sj, sd, 0.5, neighbourhood)
        assert np.array_equal(want, got)


def test_a_passed_deadline_stops_the_field():
    free = np.ones((300, 300), dtype=bool)
    with pytest.raises(FieldTimeout):
        distance_field(free, np.array([0]), np.array([0]), np.array([0.0]), 1.0, 16, deadline=time.perf_counter())
