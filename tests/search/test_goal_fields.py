"""Each goal's fields made once, bounded by the mission on a big lattice, and reused only where they reach."""

import numpy as np

import drina
from drina.planner import check_problem
from drina.search import fast, fields, goal_fields
from drina.search.base import Budget
from drina.search.goal_fields import FieldCache
from drina.validate import validate_plan


def test_bounded_fields_on_a_big_lattice_plan_validly_and_are_reused_only_where_they_reach(monkeypatch):
    monkeypatch.setattr(goal_fields, "BOUNDED_FIELD_CELLS", 1000)  # narrow-gap at 2 cm: 81 x 41 positions
    monkeypatch.setattr(goal_fields, "FIELD_REACH", (1.0, 1.0))
    monkeypatch.setattr(fields, "POPS_PER_TURN", 50)
    problem = drina.load_scenario("narrow-gap")
    problem = problem.with_settings(world=problem.world.__class__(160, 80, problem.world.obstacles, 2.0, 2.0))
    plan = drina.plan(problem)
    assert plan.solved and validate_plan(plan, problem) == []
    engine = fast.FastEngine()
    _, lattice, (goal,) = check_problem(problem)
    start = lattice.key_of(problem.start, field="start")
    prep = engine._prepare(lattice)
    made = engine._fields(lattice, prep, goal, True, Budget.of(60, 10**6), 0, start)
    assert np.isfinite(made.exact_to).all() and np.isinf(made.mfields).sum() < made.mfields.size
    near = tuple(int(v) for v in (goal[0] - 5, *goal[1:]))
    assert FieldCache.covers(lattice, made, FieldCache.probes(lattice, near))
    assert not FieldCache.covers(lattice, made, FieldCache.probes(lattice, (-10, -15, *start[2:])))  # (10, 10): far


def test_a_goal_s_fields_are_made_once_and_two_goals_are_kept():
    problem = drina.load_scenario("narrow-gap")
    _, lattice, (goal,) = check_problem(problem)
    start = lattice.key_of(problem.start, field="start")
    engine = fast.FastEngine()
    prep = engine._prepare(lattice)
    to_goal = engine._fields(lattice, prep, goal, True)
    to_start = engine._fields(lattice, prep, start, True)
    assert engine._fields(lattice, prep, goal, True) is to_goal and engine._fields(lattice, prep, start, True) is to_start
    other = tuple(int(v) for v in (goal[0] - 1, *goal[1:]))
    engine._fields(lattice, prep, other, True)  # a third goal: the least recently used (the goal's) is dropped
    assert engine._fields(lattice, prep, start, True) is to_start
    assert engine._fields(lattice, prep, goal, True) is not to_goal
