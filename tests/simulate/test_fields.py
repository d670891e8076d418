"""Reading map.unknown_obstacles, map.moving_obstacles and sensor: what is kept, and what is refused (one line)."""

from __future__ import annotations

import pytest

from drina.errors import InputError
from drina.scenario import load_scenario
from tests.simulate.conftest import scenario, write

BOX = [[60, 30], [70, 30], [70, 50], [60, 50]]


def test_the_fields_are_read(load):
    p = load(unknown_obstacles=[BOX], moving_obstacles=[{"polygon": BOX, "velocity": [0, 2]},
                                                        {"polygon": BOX, "path": [[65, 40, 0], [65, 60, 10]]}],
             sensor={"range": 25, "horizon": 4})
    s = p.surroundings
    assert len(s.unknown) == 1 and len(s.moving) == 2
    assert s.sensor.range == 25 and s.sensor.horizon == 4
    assert p.world.obstacles == ()  # unknown to the planner: not in the map it plans on
    assert s.moving[0].velocity == (0, 2) and s.moving[1].path[-1] == (65, 60, 10)


def test_a_scenario_without_them_has_no_surroundings(tmp_path):
    data = scenario()
    del data["sensor"]
    assert load_scenario(write(tmp_path, data)).surroundings is None


@pytest.mark.parametrize("changes,field,words", [
    ({"moving_obstacles": [{"polygon": BOX}]}, "map.moving_obstacles[0]", "either a velocity"),
    ({"moving_obstacles": [{"polygon": BOX, "velocity": [1, 0], "path": [[0, 0, 0]]}]}, "map.moving_obstacles[0]",
     "got both"),
    ({"moving_obstacles": [{"polygon": BOX, "path": [[65, 40, 5], [65, 50, 5]]}]}, "map.moving_obstacles[0].path[1][2]",
     "increase"),
    ({"moving_obstacles": [{"polygon": BOX, "velocity": [1]}]}, "map.moving_obstacles[0].velocity", "[vx, vy]"),
    ({"sensor": {"range": -1}}, "sensor.range", ">= 0"),
    ({"sensor": {"range": 10, "reach": 3}}, "sensor.reach", "unknown field"),
    ({"unknown_obstacles": [[[25, 35], [35, 35], [35, 45], [25, 45]]]}, "map.unknown_obstacles[0]", "overlaps the start"),
    ({"unknown_obstacles": [[[41.5, 30], [50, 30], [50, 50], [41.5, 50]]]}, "map.unknown_obstacles[0]",
     "overlaps the start"),  # 1.5 cm from the robot's side: inside the inflation of 2
    ({"moving_obstacles": [{"polygon": [[25, 35], [35, 35], [35, 45]], "velocity": [5, 0]}]},
     "map.moving_obstacles[0]", "overlaps the start at t = 0"),
    ({"unknown_obstacles": [[[0, 0], [1, 1]]]}, "map.unknown_obstacles[0]", "at least 3"),
])
def test_bad_fields_name_the_file_and_the_field(tmp_path, changes, field, words):
    path = write(tmp_path, scenario(**changes))
    with pytest.raises(InputError) as err:
        load_scenario(path)
    assert err.value.file == str(path) and err.value.field == field
    assert words in err.value.problem


def test_an_unknown_obstacle_just_clear_of_the_start_is_accepted(load):
    # the robot's O spans x 25..45: 2 cm (the inflation) away is allowed
    assert load(unknown_obstacles=[[[47, 30], [50, 30], [50, 50], [47, 50]]]).surroundings.unknown
