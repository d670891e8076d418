"""Moving obstacles: where they are when, and the regions they sweep (checked by sampling, independently)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon, box

from drina.simulate.obstacles import MovingObstacle

coord = st.floats(-50, 50, allow_nan=False)
speed = st.floats(-20, 20, allow_nan=False)
times = st.floats(0, 30, allow_nan=False)
shapes = st.sampled_from([box(0, 0, 10, 10), Polygon([(0, 0), (12, 0), (12, 3), (3, 3), (3, 12), (0, 12)])])


@st.composite
def obstacles(draw) -> MovingObstacle:
    shape = draw(shapes)
    if draw(st.booleans()):
        return MovingObstacle(shape, velocity=(draw(speed), draw(speed)))
    k = draw(st.integers(1, 5))
    ts = np.cumsum([draw(st.floats(0.5, 8)) for _ in range(k)]) - 2.0
    return MovingObstacle(shape, path=tuple((draw(coord), draw(coord), float(t)) for t in ts))


@settings(max_examples=60, deadline=None)
@given(obstacles(), times, st.floats(0, 10))
def test_a_sweep_holds_every_place_in_its_interval(ob, t0, span):
    t1 = t0 + span
    sweep = ob.sweep(t0, t1).buffer(1e-6)
    for t in np.linspace(t0, t1, 41):
        assert sweep.covers(ob.at(float(t)))
    # and the batch form agrees with the single one
    many = ob.sweeps(np.array([t0, t1]), np.array([t1, t1 + 1.0]))
    assert many[0].symmetric_difference(ob.sweep(t0, t1)).area < 1e-6


@settings(max_examples=40, deadline=None)
@given(obstacles(), st.lists(times, min_size=1, max_size=5))
def test_places_are_the_polygon_moved(ob, ts):
    for t, place in zip(ts, ob.places(np.array(ts)), strict=True):
        assert place.symmetric_difference(ob.at(t)).area < 1e-6
        assert abs(place.area - ob.shape.area) < 1e-6


def test_a_velocity_moves_the_polygon_as_written_from_t_0():
    ob = MovingObstacle(box(0, 0, 10, 10), velocity=(2.0, -1.0))
    assert ob.at(0).equals(box(0, 0, 10, 10))
    assert ob.at(5).equals(box(10, -5, 20, 5))
    assert ob.moves_after(1e6)


def test_a_path_moves_the_centroid_and_waits_at_its_ends():
    ob = MovingObstacle(box(0, 0, 10, 10), path=((50, 50, 2.0), (70, 50, 4.0)))
    assert ob.at(0).equals(box(45, 45, 55, 55))  # before the first time: at the first point
    assert ob.at(3).equals(box(55, 45, 65, 55))
    assert ob.at(100).equals(box(65, 45, 75, 55))
    assert ob.moves_after(3.9) and not ob.moves_after(4.0)
    # a sweep across a bend holds the corner it turns at
    bent = MovingObstacle(box(0, 0, 2, 2), path=((0, 0, 0.0), (10, 0, 1.0), (10, 10, 2.0)))
    assert bent.sweep(0.5, 1.5).covers(bent.at(1.0))
