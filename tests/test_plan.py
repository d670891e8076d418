"""The plan file: the fields of drina-plan/1, costs recomputed from states, round trip."""

import json

import numpy as np
import pytest

import drina
from drina.costs import module_travel, paper_g
from drina.errors import InputError
from drina.plan import Plan
from drina.robot import Robot


def tiny_plan() -> Plan:
    robot = Robot(4, 10.0)
    o = np.array(robot.shape("O"))
    qs = np.array([o, o + [5, 0, 0, 0], o + [5, 0, 0, 0], o + [5, 0, 5, 0]])
    return Plan("tiny", "solved", robot, np.array([20.0, 20.0, 21.0, 21.0]), np.array([30.0, 30.0, 30.0, 30.0]), qs,
                [(0, 0, 3)], stats={"planner": "drina", "expansions": 3, "generated": 9, "time_s": 0.1})


def test_fields_of_the_format():
    d = json.loads(tiny_plan().to_json())
    for key in ("format", "scenario", "status", "message", "robot", "cost", "stats", "segments", "states"):
        assert key in d
    assert d["format"] == "drina-plan/1"
    assert d["robot"] == {"modules": 4, "side": 10.0, "hinges": ["adjacent", "adjacent", "diagonal"]}
    assert d["segments"] == [{"goal": 0, "first_state": 0, "last_state": 3}]
    s = d["states"][0]
    assert set(s) >= {"x", "y", "q", "modules"}
    assert np.asarray(s["modules"]).shape == (4, 4, 2)
    for k in ("planner", "expansions", "generated", "time_s"):
        assert k in d["stats"]


def test_costs_by_hand():
    p = tiny_plan()
    # step 1: the whole O turns 5 degrees about module 1's centre;
    # step 2: translation by 1: every module moves 1;
    # step 3: hinge 3 turns 5 degrees: modules 3 and 4 move.
    c = p.cost
    assert c["paper_g"] == pytest.approx(10 * np.radians(5) + 1 + 10 * np.radians(5))
    assert c["module_travel"] == pytest.approx(module_travel(p.robot, p.xs, p.ys, p.qs))
    step2 = 4.0
    assert c["module_travel"] > step2
    # the turn of the whole O: module 1 stays, the others move on arcs' chords
    r = np.linalg.norm([[10, 0], [10, 10], [0, 10]], axis=1)
    chord = 2 * r * np.sin(np.radians(2.5))
    assert module_travel(p.robot, p.xs[:2], p.ys[:2], p.qs[:2]) == pytest.approx(chord.sum())
    assert paper_g(p.robot, p.xs[:1], p.ys[:1], p.qs[:1]) == 0.0


def test_round_trip(tmp_path):
    p = tiny_plan()
    path = p.save(tmp_path / "p.json")
    back = Plan.load(path)
    assert back.status == "solved" and back.segments == p.segments
    assert np.allclose(back.qs, p.qs) and np.allclose(back.xs, p.xs)
    assert back.cost == pytest.approx(p.cost)


def test_unsolved_plans_have_no_states(tmp_path):
    problem = drina.load_scenario("no-path")
    plan = drina.plan(problem)
    d = plan.to_dict()
    assert d["status"] == "no_path" and d["states"] == [] and d["segments"] == []
    assert d["cost"] == {"module_travel": 0.0, "paper_g": 0.0}


def test_bad_plan_files(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(InputError, match="not valid JSON"):
        Plan.load(bad)
    bad.write_text(json.dumps({"format": "something-else"}))
    with pytest.raises(InputError, match="format"):
        Plan.load(bad)
    with pytest.raises(InputError, match="cannot read"):
        Plan.load(tmp_path / "missing.json")
