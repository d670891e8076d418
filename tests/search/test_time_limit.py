"""A time limit on a large map holds during preparation too (checked with a generous margin, not a speed)."""

import time

import drina
from drina.problem import Limits, Pose
from drina.robot import Robot
from drina.world.map import Map


def big_floor(time_limit: float) -> drina.Problem:
    """50 m x 50 m at 1 cm with boxes, corner to corner: the whole floor's preparation alone takes seconds."""
    boxes = [[[x, y], [x + 60, y], [x + 60, y + 40], [x, y + 40]] for x in range(100, 4900, 400)
             for y in range(100, 4900, 500)]
    robot = Robot(4, 10)
    start = Pose(50.0, 50.0, robot.shape("O"))
    goal = Pose(4950.0, 4950.0, robot.shape("O"))
    return drina.Problem(robot, Map.from_polygons(5000, 5000, boxes), start, (goal,),
                         Limits(time_limit, 10**7), angle_step=45.0, name="big-floor")


def test_a_time_limit_on_a_large_map_is_honoured():
    drina.plan(drina.load_scenario("narrow-gap"))  # the engine's compiled code loaded
    limit = 1.0
    t0 = time.perf_counter()
    plan = drina.plan(big_floor(limit))
    took = time.perf_counter() - t0
    assert plan.status == "limit_reached" and "time limit" in plan.message, plan.message
    assert plan.stats["time_s"] < limit + 1.0  # the limit is checked within preparation, with a generous margin
    assert took < limit + 5.0


def test_time_spent_before_the_call_counts():
    plan = drina.plan(drina.load_scenario("narrow-gap"), spent=120.0)
    assert plan.status == "limit_reached" and plan.stats["read_s"] == 120.0
