"""Time the motion check of an older commit against today's, on one OMPL run's recorded motions.

    python benchmarks/motion_ab.py SCENARIO PLANNER RANGE [--time-limit 4] [--against 4f3795d] [--repeat 5]

Records every motion check of one OMPL run (as ``benchmarks/motion_cost.py``
does), loads ``world/compiled_checker.py`` as it was at ``--against`` (from
git, into a temporary directory) beside today's, checks that both give every
recorded motion the same verdict, and times both on the same motions in
compiled loops (best of ``--repeat``, twice interleaved): all motions, the
valid ones and the invalid ones, at most 40,000 of each.  Prints one line per
kind.  Needs git and the ``ompl`` extra.
"""

from __future__ import annotations

import argparse
import importlib.util
import subprocess
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

import numpy as np
from numba import njit

from drina.compiled import borrowed
from drina.world import compiled_checker as new

sys.path.insert(0, str(Path(__file__).parent))
from motion_cost import _best, record  # noqa: E402

#: Motions of each kind timed at most.
MOST = 40_000


def _old_module(rev: str, folder: Path) -> ModuleType:
    root = Path(__file__).resolve().parents[1]
    text = subprocess.run(["git", "show", f"{rev}:src/drina/world/compiled_checker.py"], cwd=root, check=True,
                          capture_output=True, text=True).stdout
    path = folder / "old_compiled_checker.py"
    path.write_text(text)
    spec = importlib.util.spec_from_file_location("old_compiled_checker", path)
    module = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
    spec.loader.exec_module(module)  # type: ignore[union-attr]
    return module


def _loops(old: ModuleType) -> tuple[Callable, Callable]:
    spans = "span" in old._CTX_FIELDS
    old_ok, new_ok = old._motion_ok, new._motion_ok

    @njit
    def loop_new(c, a, b):  # noqa: ANN001, ANN202
        geo, w, sp = borrowed(c.geo), borrowed(c.work), borrowed(c.span)
        out = np.zeros(a.shape[0], dtype=np.bool_)
        for r in range(a.shape[0]):
            out[r] = new_ok(geo, w, sp, c.lo, c.hi, a[r], b[r], c.max_step, c.m0, c.dk, c.corners, c.hinges, c.cen,
                            c.qcur, c.qa, c.qb, c.motion_tests)
        return out

    if spans:
        return loop_new, loop_new

    @njit
    def loop_old(c, a, b):  # noqa: ANN001, ANN202
        geo, w = borrowed(c.geo), borrowed(c.work)
        out = np.zeros(a.shape[0], dtype=np.bool_)
        for r in range(a.shape[0]):
            out[r] = old_ok(geo, w, c.lo, c.hi, a[r], b[r], c.max_step, c.m0, c.dk, c.corners, c.hinges, c.cen,
                            c.qcur, c.qa, c.qb, c.motion_tests)
        return out

    return loop_old, loop_new


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario")
    p.add_argument("planner")
    p.add_argument("range", type=float)
    p.add_argument("--time-limit", type=float, default=4.0)
    p.add_argument("--against", default="4f3795d")
    p.add_argument("--repeat", type=int, default=5)
    args = p.parse_args(argv)
    problem, res, motions = record(args.scenario, args.planner, args.range, args.time_limit, 1)
    d = 2 + problem.robot.modules
    a, b = np.ascontiguousarray(motions[:, :d]), np.ascontiguousarray(motions[:, d:2 * d])
    valid = motions[:, -1] > 0
    lattice = (float(problem.world.resolution), min(float(problem.angle_step), new.MAX_ANGLE_STEP))
    with tempfile.TemporaryDirectory() as tmp:
        old = _old_module(args.against, Path(tmp))
        loop_old, loop_new = _loops(old)
        c_old = old.CompiledChecker(problem.robot, problem.world, *lattice)
        c_new = new.CompiledChecker(problem.robot, problem.world, *lattice)
        v_old, v_new = loop_old(c_old._ctx, a, b), loop_new(c_new._ctx, a, b)
        print(f"{Path(args.scenario).stem}, {args.planner} range {args.range:g}: {len(a):,} motions "
              f"({valid.mean():.0%} valid), verdicts equal: {bool(np.array_equal(v_old, v_new))} "
              f"({int((v_old != v_new).sum())} differ)")
        for name, sel in (("all", np.ones(len(a), dtype=bool)), ("valid", valid), ("invalid", ~valid)):
            if not sel.any():
                continue
            x, y = a[sel][:MOST], b[sel][:MOST]
            pairs = [(_best(lambda x=x, y=y: loop_old(c_old._ctx, x, y), args.repeat),
                      _best(lambda x=x, y=y: loop_new(c_new._ctx, x, y), args.repeat)) for _ in range(2)]
            t_old, t_new = min(t for t, _ in pairs), min(t for _, t in pairs)
            print(f"  {name}: {len(x):,} motions, {args.against} {1e6 * t_old / len(x):.2f} µs, "
                  f"now {1e6 * t_new / len(x):.2f} µs, ratio {t_new / t_old:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
