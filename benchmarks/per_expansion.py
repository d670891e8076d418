"""The default search's loop time per expansion, in one process: the minimum and median over repetitions.

    PYTHONPATH=/path/to/checkout/src python benchmarks/per_expansion.py 7 paper-fig6-n2 paper-fig5c ...

Prints one JSON object: scenario -> [minimum us, median us, expansions].  On
a shared machine the minimum over repetitions is the steadiest figure; to
compare two checkouts, run them in turns (before, after, before, ...) and
compare the medians of their minimums (docs/benchmarks.md).
"""

from __future__ import annotations

import json
import statistics
import sys

import drina
from drina.search.fast import warm_up


def main(argv: list[str]) -> int:
    reps, names = int(argv[0]), argv[1:]
    warm_up()
    out = {}
    for name in names:
        problem = drina.load_scenario(name)
        us = []
        for _ in range(reps):
            plan = drina.plan(problem)
            loop = sum(s.get("loop_s", 0.0) for s in plan.stats["segments"])
            us.append(1e6 * loop / max(1, plan.stats["expansions"]))
        out[name] = [round(min(us), 2), round(statistics.median(us), 2), plan.stats["expansions"]]
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
