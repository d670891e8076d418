"""Plan files are checked field by field before any array is built."""

import numpy as np
import pytest

from drina.errors import InputError
from drina.plan import Plan
from drina.plan_file import plan_fields
from drina.robot import Robot


def good() -> dict:
    q = np.array([[90.0, 0.0, -135.0, -135.0]] * 2)
    return Plan("s", "solved", Robot(4, 10.0), np.array([30.0, 31.0]), np.array([40.0, 40.0]), q, [(0, 0, 1)]).to_dict()


def test_a_good_plan_round_trips(tmp_path):
    p = Plan.from_dict(good())
    assert len(p) == 2 and p.segments == [(0, 0, 1)] and p.robot.modules == 4
    f = tmp_path / "p.plan.json"
    p.save(f)
    assert Plan.load(f).to_dict() == p.to_dict()


@pytest.mark.parametrize("change,field,problem", [
    (lambda d: d.update(stats=[1]), "stats", "must be a mapping"),
    (lambda d: d.update(message=["x"]), "message", "must be text"),
    (lambda d: d["robot"].update(modules=4.0), "robot.modules", "must be an integer"),
    (lambda d: d["robot"].update(side=-1), "robot.side", "must be positive"),
    (lambda d: d["states"][1].update(q=[1, 2, 3]), "states[1].q", "4 angles"),
    (lambda d: d["states"][0].update(x=1e300), "states[0].x", "must be in"),
    (lambda d: d["states"][0].pop("y"), "states[0].y", "missing"),
    (lambda d: d["segments"][0].update(first_state=2), "segments[0].first_state", "from 0 to 1"),
    (lambda d: d["segments"][0].update(last_state=-1), "segments[0].last_state", "from 0 to 1"),
    (lambda d: d.update(states=[], segments=[{"goal": 0, "first_state": 0, "last_state": 0}]), "segments[0]", "no segments"),
    (lambda d: d.update(format="drina-plan/9"), "format", "expected format"),
])
def test_bad_fields(change, field, problem):
    d = good()
    change(d)
    with pytest.raises(InputError, match=problem) as err:
        Plan.from_dict(d, file="p.json")
    assert err.value.field == field and err.value.file == "p.json"


def test_states_times_modules_are_estimated_first():
    d = good()
    d["states"] = d["states"] * 20_000
    with pytest.raises(InputError, match=r"40000 states of 4 modules would need about 64 MB.*max_memory_gb = 0.01"):
        plan_fields(d, max_memory_gb=0.01)
