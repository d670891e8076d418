"""The fast engine: agreement with the paper engine, validity on confined cases, no_path, anytime, options."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from shapely.geometry import box

import drina
from drina.errors import InputError
from drina.problem import Limits, Pose, Problem
from drina.robot import Robot
from drina.search import fast_kernels as K
from drina.search.fast import FastEngine, _grow, _nbytes, admissible, next_weight
from drina.search.heuristics import module_travel_lower_bound
from drina.search.lattice import diagonal_moves, local_moves, paper_moves, single_joint_moves, successor_moves
from drina.validate import validate_plan
from drina.world.collision import CollisionChecker
from drina.world.map import Map

SCENARIOS = Path(__file__).parent / "scenarios"
#: generated worlds (drina generate), kept as files so that a change of shapely cannot change them
WORLDS = Path(__file__).parent / "worlds"


# -- agreement with the paper engine -------------------------------------------------
@st.composite
def small_problems(draw: st.DrawFn) -> Problem:
    n = draw(st.sampled_from([2, 3]))
    robot = Robot(n, 6.0)
    obstacles = []
    for _ in range(draw(st.integers(0, 3))):
        x0 = draw(st.integers(0, 30))
        y0 = draw(st.integers(0, 20))
        obstacles.append(box(x0, y0, x0 + draw(st.integers(2, 10)), y0 + draw(st.integers(2, 10))))
    world = Map(40.0, 30.0, tuple(obstacles), resolution=2.0, inflation=1.0)
    step = 90.0
    checker = CollisionChecker(robot, world)

    def pose() -> Pose:
        x = 2.0 * draw(st.integers(3, 17))
        y = 2.0 * draw(st.integers(3, 12))
        q1 = step * draw(st.integers(0, 3))
        rest = [step * draw(st.integers(int(lo // step), int(hi // step))) for lo, hi in robot.joint_limits]
        q = robot.normalise([q1, *rest])
        assume(bool(checker.states_valid(x, y, q)))
        return Pose(x, y, q)

    return Problem(robot, world, pose(), (pose(),), Limits(20.0, 20000), step, "small")


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(small_problems())
def test_both_engines_find_the_same_optimal_cost(problem: Problem) -> None:
    """Same cost model (eq. 6), weight 1, the consistent eq. (8) heuristic: equal optimal costs."""
    paper = drina.plan(problem, engine="paper", weight=1.0)
    fast = drina.plan(problem, engine="fast", weight=1.0, heuristic="paper", cost="paper", successors="paper")
    # agreement is only defined when both searches ran to the end (a loaded machine can stop either)
    assume(paper.status != "limit_reached" and fast.status != "limit_reached")
    assert fast.status == paper.status
    if paper.solved:
        assert validate_plan(paper, problem) == []
        assert validate_plan(fast, problem) == []
        assert math.isclose(fast.cost["paper_g"], paper.cost["paper_g"], rel_tol=1e-9, abs_tol=1e-9)
        seg = fast.stats["segments"][0]
        assert seg["optimal"] is True and seg["admissible"] is True
        assert math.isclose(seg["cost_value"], fast.cost["paper_g"], rel_tol=1e-9, abs_tol=1e-9)


def test_engines_agree_on_a_case_with_a_wall() -> None:
    robot = Robot(3, 6.0)
    world = Map(60.0, 30.0, (box(24, 0, 28, 18),), resolution=2.0, inflation=1.0)
    problem = Problem(robot, world, Pose(6.0, 10.0, (0.0, 0.0, 0.0)), (Pose(40.0, 10.0, (90.0, -90.0, 0.0)),),
                      Limits(60.0, 100000), 45.0, "wall")
    paper = drina.plan(problem, engine="paper", weight=1.0)
    fast = drina.plan(problem, engine="fast", weight=1.0, heuristic="paper", cost="paper")
    assert paper.solved and fast.solved
    assert validate_plan(fast, problem) == []
    assert math.isclose(fast.cost["paper_g"], paper.cost["paper_g"], rel_tol=1e-9)


# -- confined cases at 1 cm and 5 degrees ------------------------------------------------
@pytest.mark.parametrize("name", ["case1-like", "five-module", "eight-module"])
def test_confined_cases_are_solved_with_valid_plans(name: str) -> None:
    problem = drina.load_scenario(SCENARIOS / f"{name}.yaml")
    plan = drina.plan(problem)
    assert plan.solved, plan.message
    # (the validator samples each step; 2 mm apart keeps this test short, the compiled
    # step tests themselves are compared with the reference in tests/world/test_fast_geometry.py)
    assert validate_plan(plan, problem, sample_mm=2.0) == []
    lb = module_travel_lower_bound(problem)
    assert lb <= plan.cost["module_travel"] + 1e-6
    seg = plan.stats["segments"][0]
    assert seg["queues"] == 2 and seg["optimal"] is False


def test_shipped_narrow_gap_at_one_centimetre() -> None:
    from dataclasses import replace

    problem = drina.load_scenario("narrow-gap")
    problem = problem.with_settings(world=replace(problem.world, resolution=1.0), angle_step=5.0)
    plan = drina.plan(problem)
    assert plan.solved
    assert validate_plan(plan, problem, sample_mm=2.0) == []


def test_no_path_is_reported_at_once() -> None:
    problem = drina.load_scenario("no-path")
    plan = drina.plan(problem)
    assert plan.status == "no_path"
    assert plan.stats["expansions"] == 0
    assert "single module" in plan.message


def test_expansion_limit_and_progress_reports() -> None:
    problem = drina.load_scenario(SCENARIOS / "case1-like.yaml")
    problem = problem.with_settings(limits=Limits(60.0, 300))
    seen = []
    plan = drina.plan(problem, heuristic="paper", on_progress=seen.append, progress_every=0.0)
    assert plan.status == "limit_reached"
    assert plan.stats["expansions"] <= 300
    assert seen and seen[-1].expansions <= 300


# -- anytime -----------------------------------------------------------------------------
def test_anytime_with_an_admissible_heuristic_proves_its_bound() -> None:
    robot = Robot(3, 6.0)
    world = Map(60.0, 30.0, (box(24, 0, 28, 18),), resolution=2.0, inflation=1.0)
    problem = Problem(robot, world, Pose(6.0, 10.0, (0.0, 0.0, 0.0)), (Pose(40.0, 10.0, (90.0, -90.0, 0.0)),),
                      Limits(60.0, 10**6), 45.0, "wall")
    optimum = drina.plan(problem, engine="paper", weight=1.0).cost["paper_g"]
    plan = drina.plan(problem, heuristic="paper", cost="paper", weight=3.0, anytime=True)
    assert plan.solved and validate_plan(plan, problem) == []
    seg = plan.stats["segments"][0]
    imps = seg["improvements"]
    assert imps and all(b["cost"] < a["cost"] or b["bound"] < a["bound"] for a, b in zip(imps, imps[1:]))
    for imp in imps:
        assert 1.0 <= imp["bound"] <= imp["weight"] + 1e-9
        assert imp["cost"] <= imp["bound"] * optimum * (1 + 1e-9)
    assert seg["optimal"] is True
    assert math.isclose(plan.cost["paper_g"], optimum, rel_tol=1e-9)


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(small_problems(), st.sampled_from([1.5, 3.0]))
def test_anytime_ends_at_the_paper_engines_optimum(problem: Problem, weight: float) -> None:
    """With the consistent pair, the anytime mode's last iteration (weight 1, pruned by each incumbent) is optimal."""
    paper = drina.plan(problem, engine="paper", weight=1.0)
    fast = drina.plan(problem, engine="fast", weight=weight, heuristic="paper", cost="paper", successors="paper",
                      anytime=True)
    assume(paper.status != "limit_reached" and fast.status != "limit_reached")
    assert fast.status == paper.status
    if not paper.solved:
        return
    assert validate_plan(fast, problem) == []
    seg = fast.stats["segments"][0]
    assume(seg["optimal"])  # the schedule ran to its end (a loaded machine can stop it earlier)
    assert math.isclose(fast.cost["paper_g"], paper.cost["paper_g"], rel_tol=1e-9, abs_tol=1e-9)
    for imp in seg["improvements"]:
        assert imp["cost"] <= imp["bound"] * paper.cost["paper_g"] * (1 + 1e-9) + 1e-9


def test_anytime_keeps_a_valid_plan_until_the_time_limit() -> None:
    problem = drina.load_scenario(SCENARIOS / "case1-like.yaml").with_settings(limits=Limits(5.0, 10**8))
    plan = drina.plan(problem, anytime=True)
    assert plan.solved and validate_plan(plan, problem, sample_mm=2.0) == []
    seg = plan.stats["segments"][0]
    assert seg["improvements"][0]["bound"] is None  # the modules heuristic proves no bound
    costs = [i["cost"] for i in seg["improvements"]]
    assert costs == sorted(costs, reverse=True)
    # the last improvement is the path that was shortcut into the plan
    assert math.isclose(seg["shortcut"]["cost_before"], costs[-1], rel_tol=1e-6)
    assert math.isclose(seg["shortcut"]["cost_after"], plan.cost["module_travel"], rel_tol=1e-6)
    assert plan.cost["module_travel"] <= costs[-1] + 1e-9


def test_anytime_says_which_limit_ended_its_improvements() -> None:
    problem = drina.load_scenario(SCENARIOS / "case1-like.yaml").with_settings(limits=Limits(60.0, 10**8))
    plan = drina.plan(problem, anytime=True, max_memory_gb=0.05)
    assert plan.solved and validate_plan(plan, problem, sample_mm=2.0) == []
    seg = plan.stats["segments"][0]
    assert seg["stopped"] == "memory limit" and seg["memory_mb"] <= 50.0


def test_growth_keeps_every_node_and_respects_the_cap() -> None:
    state = K.new_state(8, 16, 32, 2.0, queues=2, modules=3)
    keys = np.array([3, 17, 4096, 99, 5, 123456, 7], dtype=np.int64)
    for v, key in enumerate(keys):
        _, slot = K.hash_find(state.htab, key)
        K.hash_put(state.htab, slot, key, v)
        state.nkey[v], state.ng[v], state.ncen[v] = key, 10.0 * v, v
    state.ctr[K.C_NODES] = len(keys)
    before = _nbytes(state)
    assert _grow(state, cap=before, room=2) is None  # no room for two more nodes: refused, and nothing changed
    assert _nbytes(state) == before and len(state.nkey) == 8
    grown = _grow(state, cap=3 * before)
    assert grown is not None and len(grown.nkey) == 16 and len(grown.htab) == 64
    assert len(grown.heap_f) == len(grown.heap2_f) == 16  # the queues were nearly empty: not grown
    assert _nbytes(grown) <= 3 * before
    for v, key in enumerate(keys):
        assert K.hash_find(grown.htab, key)[0] == v  # rehashed
        assert grown.nkey[v] == key and grown.ng[v] == 10.0 * v and (grown.ncen[v] == v).all()
    assert K.hash_find(grown.htab, 8)[0] == -1


def test_a_hash_table_full_of_blocked_states_forgets_them_instead_of_growing() -> None:
    state = K.new_state(16, 16, 64, 1.0)
    for v, key in enumerate(range(100, 104)):
        _, slot = K.hash_find(state.htab, key)
        K.hash_put(state.htab, slot, key, v)
        state.nkey[v] = key
    state.ctr[K.C_NODES] = 4
    for key in range(200, 226):  # states found blocked by their centres: hash entries, no nodes
        _, slot = K.hash_find(state.htab, key)
        K.hash_put(state.htab, slot, key, K.BLOCKED)
    state.ctr[K.C_BLOCKED] = 26
    assert K.hash_find(state.htab, 210)[0] == K.BLOCKED
    before = _nbytes(state)
    assert _grow(state, room=4) is state and _nbytes(state) == before  # nothing grew
    assert state.ctr[K.C_BLOCKED] == 0 and K.hash_find(state.htab, 210)[0] == -1
    assert [K.hash_find(state.htab, key)[0] for key in range(100, 104)] == [0, 1, 2, 3]


def test_the_loop_asks_for_room_for_the_array_an_expansion_could_overflow() -> None:
    state = K.new_state(16, 16, 64, 1.0, queues=2)

    def short(m: int) -> int:
        return int(K.short_of_room(state.ctr, len(state.nkey), len(state.heap_f), len(state.heap2_f),
                                   len(state.htab), m))

    assert short(16) == K.ROOM_OK and short(17) == K.ROOM_NODES
    state.ctr[K.C_NODES], state.ctr[K.C_BLOCKED] = 4, 20  # the hash table: 2 * (4 + 20 + m) slots at most 64
    assert short(8) == K.ROOM_OK and short(9) == K.ROOM_HASH
    state.ctr[K.C_HEAP2] = 12  # the second queue counts too
    assert short(4) == K.ROOM_OK and short(5) == K.ROOM_QUEUE
    state.ctr[K.C_QUEUES] = 1  # unless there is one queue
    assert short(8) == K.ROOM_OK


def test_a_full_queue_is_compacted_when_nothing_more_fits() -> None:
    state = K.new_state(64, 16, 256, 1.0)
    state.ctr[K.C_NODES] = 16
    state.ng[:16] = np.arange(16.0)
    for v in range(16):
        # f = g + 1; every other node closed since it was queued, node 4 queued with a g it no longer has
        state.ctr[K.C_HEAP] = K.heap_push(state.heap_f, state.heap_g, state.heap_n, state.ctr[K.C_HEAP],
                                          v + 1.0, v + (0.5 if v == 4 else 0.0), v)
        if v % 2:
            state.nflag[v] |= K.CLOSED
    before = _nbytes(state)
    assert _grow(state, cap=before, room=4) is state  # nothing could grow, but half the queue was stale
    assert _nbytes(state) == before and state.ctr[K.C_HEAP] == 7
    popped = []
    while state.ctr[K.C_HEAP]:
        popped.append(int(state.heap_n[0]))
        state.ctr[K.C_HEAP] = K.heap_pop(state.heap_f, state.heap_g, state.heap_n, state.ctr[K.C_HEAP])
    assert popped == [0, 2, 6, 8, 10, 12, 14]  # the live entries, in order


# -- options, successor sets, lower bound ----------------------------------------------------
def test_options_are_checked() -> None:
    for bad in ({"heuristic": "nope"}, {"cost": "nope"}, {"successors": "nope"}, {"weight": 0}, {"anytime": "yes"}):
        with pytest.raises(InputError):
            FastEngine(**bad)
    assert admissible("paper", "paper") and not admissible("modules", "travel")
    assert next_weight(5.0) == 3.0 and next_weight(1.15) == 1.0


@pytest.mark.parametrize("n", [2, 4, 5, 8])
def test_successor_sets(n: int) -> None:
    for moves, size in ((paper_moves(n), 5 * 3**n - 1), (single_joint_moves(n), 4 + 10 * n), (local_moves(n), 30 * n - 16)):
        assert moves.shape == (size, n + 2)
        assert len(np.unique(moves, axis=0)) == size
        assert not np.any(np.all(moves == 0, axis=1))
        assert np.all(np.abs(moves[:, :2]).sum(axis=1) <= 1)
    diag = diagonal_moves(n)
    assert diag.shape == (9 * 3**n - 1, n + 2) and len(np.unique(diag, axis=0)) == len(diag)
    assert not np.any(np.all(diag == 0, axis=1)) and np.abs(diag).max() == 1
    # the paper's moves and the diagonal linear moves with every hinge move
    assert {tuple(r) for r in paper_moves(n)} < {tuple(r) for r in diag}
    assert len(successor_moves("local", n)) == 30 * n - 16
    with pytest.raises(InputError):
        successor_moves("nope", n)


def test_diagonal_moves_cut_the_staircase_and_stay_valid() -> None:
    """Open space, a diagonal displacement: the paper's moves pay |dx| + |dy| per module, the diagonal set about
    the straight line (its shortcut makes the run straight), and the plan passes the independent check."""
    robot = Robot(3, 6.0)
    world = Map(80.0, 60.0, (box(38, 0, 42, 12),), resolution=2.0, inflation=1.0)
    q = (0.0, 0.0, 0.0)
    problem = Problem(robot, world, Pose(10.0, 14.0, q), (Pose(50.0, 44.0, q),), Limits(30.0, 10**6), 45.0, "diag")
    paper = drina.plan(problem, successors="paper")
    diag = drina.plan(problem, successors="diagonal")
    assert paper.solved and diag.solved
    assert validate_plan(diag, problem) == []
    states = diag.to_dict()["states"]
    assert any(abs(b["x"] - a["x"]) > 0 and abs(b["y"] - a["y"]) > 0 for a, b in zip(states, states[1:]))
    straight = 3 * math.hypot(40.0, 30.0)
    assert paper.cost["module_travel"] >= 3 * 70.0 - 1e-6  # a staircase: |dx| + |dy| for each module
    assert diag.cost["module_travel"] <= 1.1 * straight


def test_lower_bound_is_the_straight_line_in_open_space() -> None:
    robot = Robot(2, 10.0)
    world = Map(100.0, 60.0, (), resolution=1.0, inflation=2.0)
    problem = Problem(robot, world, Pose(20.0, 30.0, (0.0, 0.0)), (Pose(60.0, 30.0, (0.0, 0.0)), Pose(60.0, 40.0, (0.0, 0.0))))
    assert math.isclose(module_travel_lower_bound(problem), 2 * 40.0 + 2 * 10.0, rel_tol=1e-9)


def test_lower_bound_goes_round_a_wall_and_is_infinite_when_blocked() -> None:
    robot = Robot(2, 10.0)
    world = Map(100.0, 60.0, (box(45, 0, 55, 40),), resolution=1.0, inflation=2.0)
    problem = Problem(robot, world, Pose(20.0, 20.0, (0.0, 0.0)), (Pose(70.0, 20.0, (0.0, 0.0)),))
    lb = module_travel_lower_bound(problem)
    c = 7.0  # inflation + L / 2
    # each centre climbs over the wall's corner region (at least to y = 40 + c - tiny)
    assert lb > 2 * (2 * math.hypot(25.0 - c, 40.0 - 20.0) * 0.99)
    blocked = Problem(robot, Map(100.0, 60.0, (box(45, 0, 55, 60),)), problem.start, problem.goals)
    assert module_travel_lower_bound(blocked) == math.inf


def test_loading_the_compiled_kernels_does_not_count_against_the_time_limit() -> None:
    """A fresh process spends a second or more loading (or, after installing, compiling) the kernels:
    the engine does that when it is created, before the mission's clock starts."""
    import subprocess
    import sys

    code = (
        "import drina\n"
        "from drina.problem import Limits\n"
        "p = drina.load_scenario('narrow-gap').with_settings(limits=Limits(0.5, 10**6))\n"
        "r = drina.plan(p)\n"
        "print(r.status, r.stats['time_s'])\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600, check=True)
    status, took = out.stdout.split()
    assert status == "solved"
    assert float(took) < 0.5


# -- the searches of a segment: from the start and from the goal, interleaved -------------------
@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(small_problems())
def test_the_search_from_the_goal_finds_the_forward_optimum(problem: Problem) -> None:
    """Moves are reversible and both cost models symmetric: from the goal, the same optimal cost, a valid path."""
    from drina.planner import check_problem
    from drina.search.base import Budget
    from drina.search.fast import _resume, _reversed

    paper = drina.plan(problem, engine="paper", weight=1.0)
    assume(paper.status != "limit_reached")
    engine = FastEngine(weight=1.0, heuristic="paper", cost="paper", successors="paper")
    _, lattice, goals = check_problem(problem)
    start = lattice.key_of(problem.start, field="start")
    rev = _reversed(_resume(engine._search(lattice, goals[0], start, Budget.of(30.0, 10**6), reverse=True)))
    assume(rev.status != "limit_reached")
    assert rev.status == paper.status
    if not paper.solved:
        return
    assert tuple(rev.path[0]) == start and tuple(rev.path[-1]) == goals[0]
    assert rev.stats["optimal"] is True
    both = drina.plan(problem, weight=1.0, heuristic="paper", cost="paper", successors="paper")
    assert validate_plan(both, problem) == []
    assert math.isclose(both.cost["paper_g"], paper.cost["paper_g"], rel_tol=1e-9, abs_tol=1e-9)
    assert both.stats["segments"][0]["optimal"] is True


def test_a_goal_formed_in_a_dead_end_is_found_from_the_goal_and_all_work_counts() -> None:
    """A nook world (generated): the goal's shape must be formed in a pocket at a tunnel's end."""
    problem = drina.load_scenario(WORLDS / "nook-goal.yaml").with_settings(limits=Limits(20.0, 10**8))
    plan = drina.plan(problem)
    assert plan.solved and validate_plan(plan, problem, sample_mm=2.0) == []
    seg = plan.stats["segments"][0]
    assert seg["search"] == "reverse" and seg["searches"]["reverse"]["won"]
    assert (plan.xs[0], plan.ys[0]) == (problem.start.x, problem.start.y)
    # the search from the start ran too, and its expansions count
    assert seg["expansions"] == sum(s["expansions"] for s in seg["searches"].values())
    assert plan.stats["expansions"] == seg["expansions"]


@pytest.mark.parametrize("anytime", [False, True])
def test_the_searches_together_respect_the_expansion_limit(anytime: bool) -> None:
    problem = drina.load_scenario(WORLDS / "nook-goal.yaml")
    first = drina.plan(problem)
    assert first.solved
    for limit in (first.stats["expansions"] // 2, first.stats["expansions"] + 50):
        plan = drina.plan(problem.with_settings(limits=Limits(30.0, limit)), anytime=anytime)
        assert plan.stats["expansions"] <= limit
        if plan.solved:
            assert validate_plan(plan, problem, sample_mm=2.0) == []


def test_direction_is_no_option_any_more() -> None:
    """Both directions always run: the option that chose one is gone, and naming it is an error."""
    problem = drina.load_scenario(SCENARIOS / "case1-like.yaml")
    with pytest.raises(InputError) as err:
        drina.plan(problem, direction="reverse")
    assert "direction" in str(err.value)


# -- the diagonal set in the anytime mode ---------------------------------------------------------
def test_a_diagonal_anytime_search_improves_its_own_first_path_within_the_limits() -> None:
    problem = drina.load_scenario(SCENARIOS / "case1-like.yaml")
    first = drina.plan(problem, successors="diagonal")
    assert first.solved and validate_plan(first, problem, sample_mm=2.0) == []
    limit = first.stats["expansions"] + 400
    plan = drina.plan(problem.with_settings(limits=Limits(4.0, limit)), successors="diagonal", anytime=True)
    assert plan.solved and plan.stats["expansions"] <= limit
    assert validate_plan(plan, problem, sample_mm=2.0) == []
    seg = plan.stats["segments"][0]
    costs = [imp["cost"] for imp in seg["improvements"]]
    assert costs == sorted(costs, reverse=True) and "seed" not in seg


@pytest.mark.parametrize("removed", ["paper_seed", "refine", "split", "lazy_steps", "straight_queue",
                                     "straight_weight", "align_weight", "angle_weight", "direction"])
def test_removed_options_are_refused_with_the_options_there_are(removed: str) -> None:
    with pytest.raises(InputError) as err:
        FastEngine(**{removed: True})
    assert err.value.field == f"planner.{removed}" and "weight, heuristic, cost" in str(err.value)


@pytest.mark.parametrize("weight", [1e308, 10**400, float("nan"), 0.0, -1.0])
def test_a_weight_out_of_range_is_refused_with_its_range(weight: float) -> None:
    with pytest.raises(InputError) as err:
        FastEngine(weight=weight)
    assert err.value.field == "planner.weight" and "1e+06" in str(err.value)
    assert len(str(err.value)) < 200


@pytest.mark.parametrize("options", [{"successors": "paper"}, {"successors": "diagonal", "anytime": True}])
def test_a_large_successor_set_keeps_to_the_time_limit(options: dict) -> None:
    """The deadline is looked at between the loop's calls: an 8-module robot's paper set (32,804 children an
    expansion, each repair looking at as many moves) overran a 2 s limit by 35 s with 64-expansion chunks, and
    by 2-14 s with chunks of one expansion (the repairs between them); its calls now end after so many
    children and repairs' moves (about 0.1 s a call, or one expansion)."""
    problem = drina.load_scenario(SCENARIOS / "eight-module.yaml").with_settings(limits=Limits(1.0, 10**9))
    plan = drina.plan(problem, **options)
    assert plan.stats["time_s"] < 1.0 + 1.0  # generous: the margin is a few calls of the loop


@pytest.mark.parametrize(("name", "options"), [("narrow-gap", {}), ("nook-goal", {}),
                                               ("paper-case1", {"successors": "paper"})])
def test_calls_that_stop_at_any_pop_make_the_same_search(monkeypatch: pytest.MonkeyPatch, name: str,
                                                                 options: dict) -> None:
    """The loop called for one expansion or one repair at a time (a budget of one child) makes the very search
    of the default calls: the same path, expansions, children and tests."""
    from drina.search import fast

    path = Path(__file__).parent / "worlds" / f"{name}.yaml"
    problem = drina.load_scenario(path if path.exists() else name).with_settings(limits=Limits(600.0, 10**8))

    def course(plan: drina.Plan) -> tuple:
        segs = [(s["status"], s["expansions"], s["nodes"], s["state_tests"], s["step_tests"], s.get("search"))
                for s in plan.stats["segments"]]
        return plan.status, plan.stats["expansions"], plan.stats.get("cost_value"), segs, np.column_stack(
            [plan.xs, plan.ys, plan.qs.reshape(len(plan.xs), -1)])

    ref = course(drina.plan(problem, **options))
    monkeypatch.setattr(fast, "FIRST_CHUNK_MOVES", 0)  # every set counts as large: its calls count children
    monkeypatch.setattr(fast, "FIRST_CHILDREN", 1)
    monkeypatch.setattr(fast, "MIN_CHILDREN", 1)
    monkeypatch.setattr(fast, "CALL_S", 0.0)  # and every call is sized to the least: one pop
    cut = course(drina.plan(problem, **options))
    assert cut[:4] == ref[:4]
    assert np.array_equal(cut[4], ref[4])
