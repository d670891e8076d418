"""Where an OMPL motion check's time goes: record one OMPL run's motion checks, then time their parts.

    python benchmarks/motion_cost.py SCENARIO PLANNER RANGE [--time-limit 5] [--seed 1] [--repeat 7]

Runs ``PLANNER`` (an OMPL planner name, e.g. ``KPIECE1``, with its ``range``)
on the scenario with drina's compiled checker as ``drina bench`` does,
recording every motion check (both states and the verdict).  Then, for the
valid and the invalid motions apart (at most 20,000 of each), the best of
``--repeat`` timings of:

* ``check_motion`` called from Python as OMPL's callback calls it (the two
  states copied into the checker's buffer first);
* the same motions in one compiled loop (no Python per motion);
* every sub-step end state test alone, and every sub-step (swept) test alone
  by the phases, in compiled loops: what a motion would run without the
  span bounds;
* an empty compiled call with the checker's record (the call's overhead).

Also the share of the sub-step ends that the motion test state-tests, and of
the sub-steps that the span bounds (``_span_free``) hold.  Prints one Markdown table.  A timing on a
shared machine is noisy: compare the rows of one run.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from numba import njit

from drina.bench.ompl_peer import DrinaValidity, solve_with_ompl
from drina.compiled import borrowed
from drina.scenario import load_scenario
from drina.world import compiled_checker as cc

#: Motions of each kind timed at most.
MOST = 20_000


def record(scenario: str, planner: str, extension_range: float, time_limit: float, seed: int) -> tuple[Any, dict, np.ndarray]:
    """One OMPL run with every motion check recorded: (problem, its result, rows ``a | b | verdict``)."""
    rows: list[list[float]] = []
    original = DrinaValidity.indexed_motion_valid

    def recording(self: DrinaValidity, s1: Any, s2: Any) -> bool:
        ok = original(self, s1, s2)
        rows.append([s1[i] for i in self._coords] + [s2[i] for i in self._coords] + [float(ok)])
        return ok

    problem = load_scenario(scenario)
    DrinaValidity.indexed_motion_valid = recording  # type: ignore[method-assign]
    try:
        res = solve_with_ompl(problem, planner, time_limit=time_limit, seed=seed, extension_range=extension_range)
    finally:
        DrinaValidity.indexed_motion_valid = original  # type: ignore[method-assign]
    return problem, res, np.array(rows).reshape(-1, 2 * (2 + problem.robot.modules) + 1)


@njit
def _parts(c, a_rows, b_rows, which):  # noqa: ANN001, ANN202
    """Over the motions (rows): 0 the whole motion test, 1 every sub-step end state, 2 every sub-step by the phases;
    returns how many passed."""
    geo = borrowed(c.geo)
    w = borrowed(c.work)
    count = 0
    for r in range(a_rows.shape[0]):
        a = a_rows[r]
        b = b_rows[r]
        if which == 0:
            count += cc._motion_ok(geo, w, borrowed(c.span), c.lo, c.hi, a, b, c.max_step, c.m0, c.dk, c.corners,
                                   c.hinges, c.cen, c.qcur, c.qa, c.qb, c.motion_tests)
            continue
        steps = cc._substep_count(a, b, c.max_step)
        for t in range(1, steps + 1):
            x, y = cc._point(a, b, t, steps, c.qb)
            if which == 1:
                count += cc._state_ok(geo, c.lo, c.hi, x, y, c.qb, c.m0, c.corners, c.hinges, c.cen)
            else:
                xa, ya = cc._point(a, b, t - 1, steps, c.qa)
                count += cc._step_ok(geo, w, c.lo, c.hi, xa, ya, c.qa, x, y, c.qb, c.m0, c.dk, c.corners, c.hinges,
                                     c.cen, c.qcur, False)
    return count


@njit
def _empty(c):  # noqa: ANN001, ANN202
    return c.lo[0] > 0.0


def _best(f: Callable[[], Any], repeat: int) -> float:
    f()
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t0)
    return best


def table(problem: Any, motions: np.ndarray, repeat: int) -> str:
    """The Markdown table of the parts' costs, microseconds per motion (and per test)."""
    v = DrinaValidity(problem)
    chk, d = v.compiled, v.dim
    ctx = chk._ctx
    lines = ["| motions | count | sub-steps per motion | from Python, µs | compiled loop, µs | all end states, µs "
             "(per test) | all sub-steps, µs (per test) | ends state-tested | sub-steps the spans hold |",
             "|---|---|---|---|---|---|---|---|---|"]
    for name, sel in (("valid", motions[:, -1] > 0), ("invalid", motions[:, -1] <= 0)):
        a = np.ascontiguousarray(motions[sel][:MOST, :d])
        b = np.ascontiguousarray(motions[sel][:MOST, d:2 * d])
        n = len(a)
        if n == 0:
            continue
        k = sum(chk.substeps(x, y) for x, y in zip(a, b, strict=True))

        def from_python(a: np.ndarray = a, b: np.ndarray = b) -> None:
            buf, check = chk.motion_in, chk.check_motion
            for i in range(len(a)):
                buf[0] = a[i]
                buf[1] = b[i]
                check()

        t_py = _best(from_python, repeat)
        t_loop, t_states, t_steps = (_best(lambda w=w, a=a, b=b: _parts(ctx, a, b, w), repeat) for w in (0, 1, 2))
        before = chk.motion_tests.copy()
        _parts(ctx, a, b, 0)
        done = chk.motion_tests - before
        states, decided = done[0] / k, done[2] / k
        lines.append(f"| {name} | {n:,} | {k / n:.1f} | {1e6 * t_py / n:.1f} | {1e6 * t_loop / n:.1f} | "
                     f"{1e6 * t_states / n:.1f} ({1e9 * t_states / k:.0f} ns) | "
                     f"{1e6 * t_steps / n:.1f} ({1e9 * t_steps / k:.0f} ns) | {100 * states:.0f} % | "
                     f"{100 * decided:.0f} % |")
    empty = cc._entry(_empty, ctx)  # the compiled entry point, as the checker calls its tests
    t_call = _best(lambda: [empty(ctx) for _ in range(20_000)], repeat) / 20_000
    lines.append("")
    lines.append(f"An empty compiled call with the checker's record, from Python: {1e6 * t_call:.2f} µs.")
    return "\n".join(lines)


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario")
    p.add_argument("planner")
    p.add_argument("range", type=float)
    p.add_argument("--time-limit", type=float, default=5.0)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--repeat", type=int, default=7)
    args = p.parse_args(argv)
    problem, res, motions = record(args.scenario, args.planner, args.range, args.time_limit, args.seed)
    valid = motions[:, -1] > 0
    print(f"{args.scenario}, {args.planner} range {args.range:g}, {args.time_limit:g} s, seed {args.seed}: "
          f"{res['status']}, {res['motion_checks']:,} motion checks ({100 * valid.mean():.0f} % valid), "
          f"{res['checks_per_s']:,.0f} checks/s while recording")
    print()
    print(table(problem, motions, args.repeat))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
