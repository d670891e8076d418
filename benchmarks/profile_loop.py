"""Plan one scenario over and over, for ``perf record``, with the compiled kernels' names visible to perf.

Usage (from the repository root):

    perf record -o loop.data python benchmarks/profile_loop.py paper-fig6-n3 --seconds 20 \
        --set weight=1 --set heuristic=paper --set cost=paper
    perf report -i loop.data --no-children --sort sym

numba compiles the kernels in memory (or loads them from its cache), so perf
sees anonymous code and reports bare addresses.  After the warm-up this
script writes ``/tmp/perf-<pid>.map`` (perf's map of JIT symbols: start,
size, name) from numba's JIT engine, so that ``perf report`` names the
search loop, each collision test and numba's ``NRT_incref``/``NRT_decref``
(the reference count updates).  Each symbol's size runs to the next symbol.
It prints the plans made and the search loop's median time per expansion.
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import time

import drina
from drina.cli import option_value
from drina.search import fast, fast_kernels


def write_perf_map(path: str | None = None) -> int:
    """Write perf's map of numba's JIT symbols; returns how many symbols it holds."""
    sig = next(iter(fast_kernels.run.overloads))
    engine = fast_kernels.run.overloads[sig].library.codegen._engine  # the process's one JIT engine
    symbols = []
    for name in list(engine._defined_symbols):
        address = engine.get_function_address(name)
        if address:
            symbols.append((address, name))
    symbols.sort()
    with open(path or f"/tmp/perf-{os.getpid()}.map", "w") as out:
        for i, (address, name) in enumerate(symbols):
            size = symbols[i + 1][0] - address if i + 1 < len(symbols) else 4096
            # drop the module path of drina's kernels: "_ZN5drina6search12fast_kernels3runB3v..." -> "run..."
            short = re.sub(r"_ZN\d+drina\d+(search|world)\d+\w+?\d+(?=[a-z_])", "", name, count=1)
            out.write(f"{address:x} {min(size, 1 << 20):x} {short[:80]}\n")
    return len(symbols)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario")
    parser.add_argument("--seconds", type=float, default=20.0, help="plan for this long (default 20)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="an engine option")
    args = parser.parse_args()
    options = {}
    for item in args.set:
        key, _, value = item.partition("=")
        options[key] = option_value(value)
    fast.warm_up()
    print("perf map:", write_perf_map(), "symbols")
    problem = drina.load_scenario(args.scenario)
    drina.plan(problem, **options)  # the first plan of a process also loads the problem's kernels
    per_expansion = []
    started = time.perf_counter()
    while time.perf_counter() - started < args.seconds:
        segment = drina.plan(problem, **options).stats["segments"][0]
        if segment["expansions"]:
            per_expansion.append(segment["loop_s"] / segment["expansions"] * 1e6)
    print(f"{len(per_expansion)} plans, search loop {statistics.median(per_expansion):.1f} us per expansion (median)")


if __name__ == "__main__":
    main()
