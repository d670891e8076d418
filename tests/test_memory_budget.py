"""Memory estimates and the cap."""

import pytest

from drina.errors import InputError
from drina.memory_budget import check, grid_bytes, human, max_memory_gb


def test_check_names_the_field_and_the_estimate():
    check(1.4e9, what="x", field="f")
    with pytest.raises(InputError, match=r"^s.yaml: map.resolution: a grid would need about 2.0 GB of memory, "
                                         r"more than max_memory_gb = 1.5 allows$"):
        check(2e9, what="a grid", field="map.resolution", file="s.yaml")
    with pytest.raises(InputError, match="about inf"):
        check(float("inf"), what="a grid", field="f")


def test_estimates_and_limits():
    assert grid_bytes(10, 10, 4) == 100 * (22 + 160)
    assert [human(v) for v in (5e3, 3e8, 1.8e9, 1.8e11, 1.8e18)] == ["5 kB", "300 MB", "1.8 GB", "180 GB", "1.8e+09 GB"]
    assert max_memory_gb(None) == 1.5 and max_memory_gb(4) == 4.0
    for bad in (0, -1, "2", True, 1e9, float("nan")):
        with pytest.raises(InputError, match="must be a number from 0.01 to 1024"):
            max_memory_gb(bad)
