#!/bin/sh
# Benchmark the shipped scenarios on a fixed commit of drina, the way docs/bench.md reports it.
#
#   benchmarks/run_shipped.sh [COMMIT] [extra drina bench options...]
#
# The commit (default HEAD) is exported with `git archive` into a temporary
# directory and run from there (PYTHONPATH), so edits in the working tree
# during the hour-long run cannot change the code being measured.  Needs the
# ompl extra for the OMPL planners (pip install 'drina[ompl]').
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
commit=${1:-HEAD}
[ $# -gt 0 ] && shift
sha=$(git -C "$here" rev-parse --short "$commit")
snap=$(mktemp -d "${TMPDIR:-/tmp}/drina-bench-src.XXXXXX")
trap 'rm -rf "$snap"' EXIT
git -C "$here" archive "$sha" | tar -x -C "$snap"
export PYTHONPATH="$snap/src${PYTHONPATH:+:$PYTHONPATH}"
# compile the fast engine once (numba caches it next to the snapshot's sources)
python -c "from drina.bench.runner import warmup_problem; from drina.scenario import load_scenario; import drina; \
drina.plan(warmup_problem(load_scenario('narrow-gap')), engine='fast')"
drina bench --reps 5 --ompl-reps 3 --time-limit 30 --out "$here/benchmarks/shipped" \
    --note "code: drina commit $sha, exported with git archive and run from the export" "$@"
