"""The child-process machinery: hard kill, honest peak memory, warm-up problems, rows of failed runs."""

from __future__ import annotations

import math
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from drina.bench.runner import (
    LOWER_BOUND_MAX_VERTICES,
    Outcome,
    Task,
    lower_bound_of,
    peak_rss_kb,
    row_of,
    vm_hwm_kb,
    wait_with_deadline,
    warmup_problem,
)
from drina.bench.specs import parse_spec
from drina.errors import InputError
from drina.planner import check_problem
from drina.scenario import load_scenario, shipped_scenarios

linux_only = pytest.mark.skipif(vm_hwm_kb() is None, reason="needs /proc/<pid>/status (Linux)")


def _spawn(code: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", code], start_new_session=True)


def test_hard_kill_at_the_deadline() -> None:
    t0 = time.perf_counter()
    proc = _spawn("import time; time.sleep(60)")
    code, killed, _peak = wait_with_deadline(proc, t0 + 0.5)
    took = time.perf_counter() - t0
    assert killed and code == -9
    assert 0.5 <= took < 10


def test_a_finishing_child_is_not_killed() -> None:
    proc = _spawn("import sys; sys.exit(3)")
    code, killed, _ = wait_with_deadline(proc, time.perf_counter() + 60)
    assert (code, killed) == (3, False)


@linux_only
def test_peak_memory_is_the_childs_own() -> None:
    ballast = bytearray(300 * 2**20)  # make this (the parent) big: a child must not inherit its peak
    ballast[:: 4096] = b"x" * len(ballast[:: 4096])
    assert peak_rss_kb() > 300 * 1024
    small = _spawn("import time; time.sleep(0.6)")
    _, _, small_kb = wait_with_deadline(small, time.perf_counter() + 30)
    big = _spawn("import time; b = bytearray(200 * 2**20); b[::4096] = b'x' * len(b[::4096]); time.sleep(0.6)")
    _, _, big_kb = wait_with_deadline(big, time.perf_counter() + 30)
    del ballast
    assert small_kb < 100 * 1024
    assert big_kb > 200 * 1024
    assert big_kb < 300 * 1024


def test_rows_of_killed_and_crashed_runs() -> None:
    spec = parse_spec("paper")
    task = Task("tiny", "paper", 0, 1, 5.0)
    row = row_of(task, spec, Outcome(-9, True, 12.3, 50_000, pre={"maxrss_kb": 40_000}), 20.0, "tiny")
    assert (row["status"], row["solved"], row["time_s"]) == ("killed", False, 12.3)
    assert row["peak_rss_mb"] == pytest.approx(50_000 / 1024, abs=0.01)
    assert row["plan_mem_mb"] == pytest.approx(10_000 / 1024, abs=0.01)
    row = row_of(task, spec, Outcome(1, False, 0.4, 10_000, stderr_tail="Boom"), 20.0, "tiny")
    assert row["status"] == "crash" and "Boom" in row["message"]


@pytest.mark.parametrize("name", shipped_scenarios())
def test_warmup_problem_is_valid_and_small(name: str) -> None:
    problem = load_scenario(name)
    small = warmup_problem(problem)
    check_problem(small)  # raises if the start or the goal is invalid or off the lattice
    res, robot = problem.world.resolution, problem.robot
    assert small.world.width == small.world.height  # a square just big enough for the robot's reach
    assert small.world.width <= 2 * (robot.modules * robot.side * 1.5 + problem.world.inflation + 2 * res) + 4 * res
    assert small.robot == problem.robot and small.angle_step == problem.angle_step
    assert not small.world.obstacles


def test_the_warm_up_runs_the_fast_engine_s_shortcutting() -> None:
    import drina

    plan = drina.plan(warmup_problem(load_scenario("narrow-gap")), engine="fast")
    assert plan.solved and len(plan) >= 4
    assert "shortcut" in plan.stats["segments"][0]


def test_a_plan_that_fails_validation_is_not_solved() -> None:
    spec = parse_spec("paper")
    task = Task("tiny", "paper", 0, 1, 5.0)
    result = {"status": "solved", "solved": True, "verified": False, "time_s": 1.0, "expansions": 10,
              "module_travel": 30.0, "message": "validator: state 3: modules 1 and 3 overlap"}
    row = row_of(task, spec, Outcome(0, False, 2.0, 50_000, result=result), 20.0, "tiny")
    assert (row["status"], row["solved"], row["travel_ratio"]) == ("invalid", False, "")
    assert "overlap" in row["message"]


def test_scenario_options_an_engine_does_not_take_are_left_out(tiny_scenario: Path) -> None:
    from drina.bench.runner import execute
    from drina.planner import ENGINES, accepted_options

    assert accepted_options(ENGINES["paper"]) == {"weight"}
    from drina.scenario import SCENARIO_PLANNER_FIELDS, planner_fields

    # the fast factory forwards **options: its accepted options are FastEngine's, and a scenario may set each of them
    assert planner_fields("fast") == (SCENARIO_PLANNER_FIELDS | accepted_options(ENGINES["fast"]), "fast")
    path = tiny_scenario.parent / "tiny-travel.yaml"
    res = execute(Task(str(path), "paper", 0, 1, 20.0, validate=True, warmup=False))
    assert res["status"] == "solved" and res["verified"] is True
    assert res["effective_options"] == {"weight": 2}
    assert "cost=travel not taken by engine paper" in res["message"]
    with pytest.raises(InputError, match="takes no option cost"):  # an option written in the spec must be one the engine takes
        execute(Task(str(path), "paper:cost=travel", 0, 1, 20.0, warmup=False))


def test_an_anytime_run_reports_the_weight_its_plan_came_from(tiny_scenario: Path) -> None:
    from drina.bench.runner import execute

    res = execute(Task(str(tiny_scenario), "fast:a=true,w=3", 0, 1, 5.0, validate=True, warmup=False))
    assert res["status"] == "solved" and res["verified"] is True
    # the tiny case runs to the end of the schedule well within 5 s
    assert res["weight_reached"] == 1.0
    res = execute(Task(str(tiny_scenario), "fast:w=3", 0, 1, 5.0, warmup=False))
    assert res["weight_reached"] == 3.0


@pytest.mark.parametrize("planner", ["paper", "fast", "fast:w=1,h=paper,c=paper"])
def test_both_engines_time_their_expansion_loop(tiny_scenario: Path, planner: str) -> None:
    """``loop_s`` lies within the plan's time, and the search-only cost per expansion is loop_s / expansions."""
    from drina.bench.runner import execute

    res = execute(Task(str(tiny_scenario), planner, 0, 1, 20.0, warmup=False))
    assert res["status"] == "solved" and res["expansions"] > 0
    assert 0.0 < res["loop_s"] <= res["time_s"]
    row = row_of(Task(str(tiny_scenario), planner, 0, 1, 20.0), parse_spec(planner),
                 Outcome(0, False, 2 * res["time_s"], 50_000, result=res), 20.0, "tiny")
    assert row["us_per_expansion_search"] == round(1e6 * res["loop_s"] / res["expansions"], 3)
    assert row["us_per_expansion_search"] <= row["us_per_expansion"]


def test_rows_without_loop_time_fall_back_to_the_plan_minus_its_parts() -> None:
    result = {"status": "solved", "solved": True, "time_s": 1.0, "prepare_s": 0.2, "shortcut_s": 0.3, "expansions": 100}
    row = row_of(Task("tiny", "fast", 0, 1, 5.0), parse_spec("fast"), Outcome(0, False, 2.0, 50_000, result=result),
                 20.0, "tiny")
    assert row["us_per_expansion_search"] == 5000.0 and row["us_per_expansion"] == 10000.0


def _running(pid: int) -> bool:
    """Whether process ``pid`` exists and is not a zombie."""
    try:
        with open(f"/proc/{pid}/status") as fh:
            return not any(line.startswith("State:") and "Z" in line.split()[1] for line in fh)
    except OSError:
        return False


_DYING_PARENT = """
import os, threading, time
from drina.bench.runner import Task, run_child
task = Task("paper-fig5c", "paper", 0, 1, 60.0, validate=False, warmup=False)
threading.Thread(target=run_child, args=(task,), daemon=True).start()
time.sleep(1.0)
me = str(os.getpid())
kids = [p for p in os.listdir("/proc") if p.isdigit() and open(f"/proc/{p}/stat").read().rsplit(")", 1)[1].split()[1] == me]
print(" ".join(kids), flush=True)
os._exit(0)  # gone like a killed Dask worker: nobody waits for the child, nobody will kill it
"""


@linux_only
def test_a_child_whose_parent_died_stops_planning(tmp_path: Path) -> None:
    # the paper engine would plan paper-fig5c for its whole minute otherwise
    env = {**os.environ, "TMPDIR": str(tmp_path)}
    out = subprocess.run([sys.executable, "-c", _DYING_PARENT], capture_output=True, text=True, timeout=60, env=env)
    pids = [int(p) for p in out.stdout.split()]
    assert len(pids) == 1, out.stderr
    try:
        deadline = time.perf_counter() + 30
        while _running(pids[0]) and time.perf_counter() < deadline:
            time.sleep(0.2)
        assert not _running(pids[0])
    finally:
        if _running(pids[0]):
            os.kill(pids[0], 9)


def test_a_generated_world_reports_its_family_expectation_and_witness(tmp_path: Path) -> None:
    from drina.bench.runner import run_child
    from drina.generator import generate

    (path,) = generate("tube", 1, 2, tmp_path)
    task = Task(str(path), "fast", 0, 1, 20.0)
    row = row_of(task, parse_spec("fast"), run_child(task), 100.0)
    assert (row["world_family"], row["expect"], row["status"], row["correct"]) == ("tube", "solved", "solved", True)
    assert row["witness_travel"] > 0 and row["witness_ratio"] == pytest.approx(row["module_travel"] / row["witness_travel"],
                                                                             rel=1e-5)
    # a killed run of a world that expects a plan is not correct
    killed = row_of(task, parse_spec("fast"), Outcome(-9, True, 30.0, 1, pre={"maxrss_kb": 1, "world_family": "tube",
                                                                            "expect": "solved"}), 100.0)
    assert (killed["world_family"], killed["correct"]) == ("tube", False)


def test_no_lower_bound_for_a_map_with_too_many_obstacle_vertices(tmp_path):
    boxes = [[[x, y], [x + 5, y], [x + 5, y + 5], [x, y + 5]] for x in range(20, 980, 15) for y in range(100, 160, 15)]
    assert 4 * len(boxes) > LOWER_BOUND_MAX_VERTICES
    scenario = {"format": "drina-scenario/1", "name": "many", "robot": {"modules": 2, "side": 10},
                "map": {"size": [1000, 400], "resolution": 5, "obstacles": boxes},
                "start": {"x": 50, "y": 50, "q": [0, 0]}, "goals": [{"x": 900, "y": 50, "q": [0, 0]}]}
    path = tmp_path / "many.yaml"
    path.write_text(yaml.safe_dump(scenario))
    lb, why = lower_bound_of(str(path))
    assert math.isnan(lb) and "obstacle vertices" in why
    path.write_text(yaml.safe_dump({**scenario, "map": {**scenario["map"], "obstacles": boxes[:10]}}))
    lb, why = lower_bound_of(str(path))
    assert lb > 0 and why == ""
