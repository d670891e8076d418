#!/bin/sh
# Benchmark the shipped scenarios on a fixed commit of drina: the tables of README.md and docs/bench.md.
#
#   benchmarks/run_shipped.sh [COMMIT [engines|peers|all]]
#
# Two `drina bench` runs, one after the other (never in parallel), on every shipped scenario:
#
#   engines/  drina's configurations and the paper engine, 3 repetitions, 10 s per run: times,
#             cost per expansion (paper engine / fast engine, in the same run), module travel
#             against the lower bound (with the anytime mode too, on the paper's and on the
#             diagonal successor set);
#   peers/    drina's default against OMPL's RRTConnect, RRT*, BIT* and PRM*, 30 s per run
#             (the issue's budget), 3 repetitions for drina and 1 for each OMPL planner.
#
# The commit (default HEAD) is exported with `git archive` into a temporary directory and run
# from there (PYTHONPATH), so edits in the working tree during the run cannot change the code
# being measured.  Needs the ompl extra for the OMPL planners (pip install 'drina[ompl]').
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
commit=${1:-HEAD}
which=${2:-all}
case $which in engines|peers|all) ;; *) echo "usage: $0 [COMMIT [engines|peers|all]]" >&2; exit 2 ;; esac
sha=$(git -C "$here" rev-parse --short "$commit")
snap=$(mktemp -d "${TMPDIR:-/tmp}/drina-bench-src.XXXXXX")
trap 'rm -rf "$snap"' EXIT
git -C "$here" archive "$sha" | tar -x -C "$snap"
export PYTHONPATH="$snap/src${PYTHONPATH:+:$PYTHONPATH}"
note="code: drina commit $sha, exported with git archive and run from the export"
# compile the fast engine once (numba caches it next to the snapshot's sources)
python -c "from drina.bench.runner import warmup_problem; from drina.scenario import load_scenario; import drina; \
drina.plan(warmup_problem(load_scenario('narrow-gap')), engine='fast')"
out="$here/benchmarks/shipped"
if [ "$which" != peers ]; then
    rm -rf "$out/engines"
    drina bench --reps 3 --time-limit 10 --out "$out/engines" --note "$note" \
        --planners fast fast:w=2 fast:h=paper fast:w=1,h=paper,c=paper fast:a=true fast:a=true,s=diagonal paper
fi
if [ "$which" != engines ]; then
    rm -rf "$out/peers"
    drina bench --reps 3 --ompl-reps 1 --time-limit 30 --out "$out/peers" --note "$note" \
        --planners fast ompl:RRTConnect ompl:RRTstar ompl:BITstar ompl:PRMstar
fi
