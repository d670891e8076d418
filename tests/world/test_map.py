"""The Python map builders: plain lists of polygons, and occupancy arrays."""

import numpy as np
import pytest

import drina
from drina.errors import InputError


def test_from_polygons_takes_plain_lists():
    world = drina.Map.from_polygons(200, 120, [[[80, 0], [120, 0], [120, 45], [80, 45]]], inflation=3)
    assert [o.bounds for o in world.obstacles] == [(80.0, 0.0, 120.0, 45.0)]
    assert (world.width, world.height, world.resolution, world.inflation) == (200.0, 120.0, 1.0, 3.0)
    assert drina.Map(10, 10, [[[1, 1], [2, 1], [2, 2]]]).obstacles[0].area == 0.5
    with pytest.raises(InputError, match=r"map.obstacles\[1\]: must be a list of at least 3"):
        drina.Map.from_polygons(10, 10, [[[1, 1], [2, 1], [2, 2]], [[0, 0], [1, 1]]])
    with pytest.raises(InputError, match="map.obstacles: must be a list of polygons"):
        drina.Map.from_polygons(10, 10, "square")


def test_from_array_row_zero_is_the_bottom():
    occ = np.zeros((4, 6), dtype=np.int8)
    occ[0, 1] = 100  # bottom row, second column
    occ[3, 5] = -1  # unknown, top right: an obstacle too
    world = drina.Map.from_array(occ, 10, (5, 0))
    assert (world.width, world.height, world.resolution) == (65.0, 40.0, 10.0)
    assert sorted(o.bounds for o in world.obstacles) == [(15.0, 0.0, 25.0, 10.0), (55.0, 30.0, 65.0, 40.0)]
    assert world.raster_occupied == pytest.approx(2 / 24)
    assert drina.Map.from_array(occ, 10, size=(100, 50), grid=1).resolution == 1.0
    with pytest.raises(InputError, match="occupancy: must be a 2-D array"):
        drina.Map.from_array(np.zeros(5), 1)
