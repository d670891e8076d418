"""``drina reproduce``: the paper's test cases with DRiNA* and the baseline, and a report like its Table I.

Every shipped scenario whose name starts with ``paper-`` is planned by every
method (DRiNA* with the library's default engine and the scenario's planner
settings, and each variant of :mod:`drina.baseline`).  Each plan is checked
by the independent :func:`~drina.validate.validate_plan` and written to
``DIR/plans``; figures go to ``DIR/figures``; ``DIR/results.csv`` holds one
row per case and method and ``DIR/report.md`` the report
(:mod:`drina.reproduce_report`).  Cases run in parallel processes, one job
per case and DRiNA* or per case and the baseline variants (which share their
footprint grids when they run in one process).
"""

from __future__ import annotations

import argparse
import csv
import multiprocessing
import os
import pickle
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from drina.baseline import plan_baseline  # importing it registers the engines (drina plan --engine baseline)
from drina.cli import register_command
from drina.errors import InputError

#: The methods, in report order: DRiNA*, then the baseline's variants.
METHODS = ("drina", "baseline", "baseline-energy")
#: Methods whose plans get a figure (the energy variant's looks like the baseline's).
FIGURE_METHODS = ("drina", "baseline")
#: The quick subset (for the test suite): quick cases where the baseline fails (3, 6) and where it succeeds (n2).
QUICK_CASES = ("paper-case3", "paper-case6", "paper-fig6-n2")
#: Columns of results.csv, in order (the first six are the documented minimum).
CSV_COLUMNS = (
    "case", "method", "solved", "module_travel", "time_s", "expansions", "status", "paper_g", "states",
    "valid", "validation", "ref_path", "engine", "wall_s", "message", "plan", "figure", "worker",
)


def paper_cases() -> list[str]:
    """The shipped paper scenarios, in the paper's order (Table I cases, then Fig. 5, then Fig. 6)."""
    from drina.scenario import shipped_scenarios

    return [name for name in shipped_scenarios() if name.startswith("paper-")]


@dataclass
class Result:
    """One row of results.csv: how one method did on one case.

    ``ref_path`` is the length of module 1's path (the linear moves only):
    the measure of a detour.  ``time_s`` is the planner's own time,
    ``wall_s`` the wall time of the call.
    """

    case: str
    method: str
    solved: bool
    module_travel: float | None
    time_s: float
    expansions: int
    status: str
    paper_g: float | None = None
    states: int = 0
    valid: bool | None = None
    validation: str = ""
    engine: str = ""
    wall_s: float = 0.0
    message: str = ""
    plan: str = ""
    figure: str = ""
    ref_path: float | None = None
    #: the Dask worker that planned it ("" for a local run)
    worker: str = ""
    stats: dict[str, Any] = field(default_factory=dict, repr=False)

    def csv_row(self) -> dict[str, Any]:
        row = asdict(self)
        row.pop("stats")
        row["solved"] = "true" if self.solved else "false"
        row["valid"] = "" if self.valid is None else ("true" if self.valid else "false")
        for k in ("module_travel", "paper_g", "ref_path"):
            row[k] = "" if row[k] is None else f"{row[k]:.3f}"
        row["time_s"] = f"{self.time_s:.3f}"
        row["wall_s"] = f"{self.wall_s:.3f}"
        return row


_WARM = False


def warm_up() -> None:
    """Plan a small shipped scenario once per process, untimed, so that the engine's compiled kernels are loaded.

    (The fast engine compiles its kernels on first use, or loads them from
    numba's cache; without this the first case in each worker would be
    charged for it.)
    """
    global _WARM
    if _WARM:
        return
    from drina.planner import plan as drina_plan
    from drina.scenario import load_scenario

    drina_plan(load_scenario("open-space"))
    _WARM = True


def run_case(case: str, methods: Sequence[str], out: str, time_limit: float | None = None,
             figures: bool = True) -> list[Result]:
    """Plan one case with each method in turn, validate, and write plan files and figures (one worker's job)."""
    from drina.planner import plan as drina_plan
    from drina.problem import Limits
    from drina.scenario import load_scenario
    from drina.validate import validate_plan

    if "drina" in methods:
        warm_up()
    out_dir = Path(out)
    problem = load_scenario(case)
    if time_limit is not None:
        problem = problem.with_settings(limits=Limits(time_limit, problem.limits.max_expansions))
    results = []
    for method in methods:
        t0 = time.perf_counter()
        if method == "drina":
            plan = drina_plan(problem)
        else:
            plan = plan_baseline(problem, method)
        wall = time.perf_counter() - t0
        problems = validate_plan(plan, problem) if plan.solved else []
        plan_file = out_dir / "plans" / f"{case}--{method}.json"
        plan.save(plan_file)
        fig = ""
        if figures and method in FIGURE_METHODS:
            fig_file = out_dir / "figures" / f"{case}--{method}.png"
            plan.plot(fig_file, problem)
            fig = str(fig_file.relative_to(out_dir))
        cost = plan.cost
        results.append(Result(
            case=case,
            method=method,
            solved=plan.solved,
            module_travel=cost["module_travel"] if plan.solved else None,
            paper_g=cost["paper_g"] if plan.solved else None,
            time_s=float(plan.stats.get("time_s", wall)),
            expansions=int(plan.stats.get("expansions", 0)),
            status=plan.status,
            states=len(plan),
            valid=(not problems) if plan.solved else None,
            validation="; ".join(problems[:3]),
            engine=str(plan.stats.get("engine", "")),
            wall_s=wall,
            message=plan.message,
            plan=str(plan_file.relative_to(out_dir)),
            figure=fig,
            ref_path=float(abs(np.diff(plan.xs)).sum() + abs(np.diff(plan.ys)).sum()) if plan.solved else None,
            stats=dict(plan.stats),
        ))
    return results


def jobs_for(cases: Sequence[str], methods: Sequence[str]) -> list[tuple[str, tuple[str, ...]]]:
    """One job for DRiNA* and one for the baseline variants of each case (they share footprint grids).

    The biggest missions (map area times goals) come first, so that the
    parallel workers do not end with one long job each.
    """
    from drina.scenario import load_scenario

    def size(case: str) -> float:
        p = load_scenario(case)
        return -p.world.width * p.world.height * len(p.goals)

    jobs = []
    for case in sorted(cases, key=size):
        if "drina" in methods:
            jobs.append((case, ("drina",)))
        rest = tuple(m for m in methods if m != "drina")
        if rest:
            jobs.append((case, rest))
    return jobs


def run_all(
    cases: Sequence[str],
    out: Path,
    *,
    methods: Sequence[str] = METHODS,
    jobs: int = 1,
    time_limit: float | None = None,
    figures: bool = True,
    log: TextIO | None = None,
    on_result: Callable[[Result], None] | None = None,
    client: Any = None,
) -> list[Result]:
    """Run every case with every method, ``jobs`` processes at a time; results in case and method order.

    With ``client`` (a ``distributed.Client``), the jobs go to its Dask cluster instead, each in a process of
    its own on a worker (:func:`run_job_isolated`), and ``jobs`` is not used.
    """
    out = Path(out)
    (out / "plans").mkdir(parents=True, exist_ok=True)
    if figures:
        (out / "figures").mkdir(parents=True, exist_ok=True)
    todo = jobs_for(cases, methods)
    total = sum(len(m) for _, m in todo)
    done: list[Result] = []
    t0 = time.perf_counter()

    def report(r: Result) -> None:
        done.append(r)
        if log is not None:
            what = f"{r.status}"
            if r.solved:
                what += f", module_travel {r.module_travel:.1f}" + ("" if r.valid else ", INVALID")
            elif r.message:
                what += f" ({r.message})"
            where = f" on {r.worker}" if r.worker else ""
            log.write(f"[{len(done)}/{total} {time.perf_counter() - t0:6.1f} s] {r.case} {r.method}: {what}, "
                      f"{r.expansions} expansions, {r.time_s:.2f} s{where}\n")
            log.flush()
        if on_result is not None:
            on_result(r)

    if log is not None:
        where = f"{min(jobs, len(todo))} in parallel" if client is None else f"on the Dask scheduler {client.scheduler.address}"
        log.write(f"drina reproduce: {len(cases)} cases x {len(methods)} methods, {where}\n")
        log.flush()
    if client is not None:
        for r in run_on_cluster(client, todo, out, time_limit, figures):
            report(r)
    elif jobs <= 1 or len(todo) <= 1:
        for case, ms in todo:
            for r in run_case(case, ms, str(out), time_limit, figures):
                report(r)
    else:
        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=jobs, mp_context=ctx) as pool:
            pending: dict[Future, tuple[str, tuple[str, ...]]] = {
                pool.submit(run_case, case, ms, str(out), time_limit, figures): (case, ms) for case, ms in todo
            }
            while pending:
                finished, _ = wait(pending, return_when=FIRST_COMPLETED)
                for fut in finished:
                    pending.pop(fut)
                    for r in fut.result():
                        report(r)
    order = {(c, m): i for i, (c, m) in enumerate((c, m) for c in cases for m in methods)}
    return sorted(done, key=lambda r: order[(r.case, r.method)])


def run_on_cluster(client: Any, todo: Sequence[tuple[str, tuple[str, ...]]], out: Path, time_limit: float | None,
                   figures: bool, job: Callable[..., Any] | None = None) -> Iterator[Result]:
    """The jobs on the Dask cluster of ``client``: their results as they finish, their files written into ``out``.

    ``job`` (default :func:`run_job_isolated`) runs one job on a worker.
    """
    from drina.bench.cluster import stream

    calls = [(case, ms, time_limit, figures) for case, ms in todo]
    for fin in stream(client, job or run_job_isolated, calls):
        case, ms = todo[fin.index]
        if fin.ok:
            results, files = fin.value
            for rel, data in files.items():
                (out / rel).parent.mkdir(parents=True, exist_ok=True)
                (out / rel).write_bytes(data)
        else:
            results = [Result(case, m, False, None, 0.0, 0, "crash" if fin.crashed else "error", message=fin.error)
                       for m in ms]
        for r in results:
            r.worker = fin.worker
            note = fin.retry_note()
            r.message = "; ".join(m for m in (r.message, note) if m)
            yield r


def run_job_isolated(case: str, methods: Sequence[str], time_limit: float | None,
                     figures: bool) -> tuple[list[Result], dict[str, bytes]]:
    """One job (:func:`run_case`) in a fresh process, into a temporary folder: its results and files (on a worker).

    The files are the plans and figures, keyed by their paths relative to the report folder.
    """
    from drina.bench.runner import PARENT_ENV

    with tempfile.TemporaryDirectory(prefix="drina-reproduce-") as tmp:
        folder = Path(tmp)
        job, answer = folder / "job.pickle", folder / "results.pickle"
        job.write_bytes(pickle.dumps((case, tuple(methods), time_limit, figures)))
        code = "import sys; from drina.reproduce import job_main; sys.exit(job_main(sys.argv[1:]))"
        proc = subprocess.run([sys.executable, "-c", code, str(job), str(answer), str(folder / "out")],
                              stdin=subprocess.DEVNULL, capture_output=True, text=True,
                              env={**os.environ, PARENT_ENV: str(os.getpid())})
        if proc.returncode != 0 or not answer.is_file():
            tail = " | ".join(ln for ln in proc.stderr.splitlines()[-3:] if ln.strip())
            raise RuntimeError(f"the job's process exited with code {proc.returncode}: {tail}"[:400])
        results = pickle.loads(answer.read_bytes())
        files = {str(f.relative_to(folder / "out")): f.read_bytes()
                 for f in sorted((folder / "out").rglob("*")) if f.is_file()}
    return results, files


def job_main(argv: Sequence[str]) -> int:
    """Entry point of :func:`run_job_isolated`'s process: ``JOB_PICKLE RESULTS_PICKLE OUT_DIR``."""
    from drina.bench.runner import exit_with_parent

    exit_with_parent()  # a worker that died takes its job's process with it
    case, methods, time_limit, figures = pickle.loads(Path(argv[0]).read_bytes())
    out = Path(argv[2])
    (out / "plans").mkdir(parents=True, exist_ok=True)
    if figures:
        (out / "figures").mkdir(parents=True, exist_ok=True)
    results = run_case(case, methods, str(out), time_limit, figures)
    Path(argv[1]).write_bytes(pickle.dumps(results))
    return 0


def write_csv(results: Sequence[Result], path: Path) -> Path:
    """results.csv: one row per case and method."""
    from drina.io_safety import atomic_path

    with atomic_path(path) as tmp, open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(CSV_COLUMNS))
        w.writeheader()
        for r in results:
            w.writerow(r.csv_row())
    return path


def reproduce(
    out: str | Path,
    *,
    cases: Sequence[str] | None = None,
    quick: bool = False,
    methods: Sequence[str] = METHODS,
    jobs: int | None = None,
    time_limit: float | None = None,
    figures: bool = True,
    log: TextIO | None = None,
    client: Any = None,
) -> list[Result]:
    """Run the reproduction and write ``out``/report.md, results.csv, plans/ and figures/ (on ``client``'s cluster if given)."""
    from drina.reproduce_report import write_report

    known = paper_cases()
    if cases is None:
        cases = [c for c in QUICK_CASES if c in known] if quick else known
    unknown = [c for c in cases if c not in known]
    if unknown:
        raise InputError(f"unknown case(s) {', '.join(unknown)} (known: {', '.join(known)})", field="--cases")
    bad = [m for m in methods if m not in METHODS]
    if bad:
        raise InputError(f"unknown method(s) {', '.join(bad)} (known: {', '.join(METHODS)})", field="--methods")
    from drina.io_safety import make_output_folder

    out = make_output_folder(out)
    jobs = jobs or os.cpu_count() or 1
    t0 = time.perf_counter()
    results = run_all(cases, out, methods=methods, jobs=jobs, time_limit=time_limit, figures=figures, log=log,
                      client=client)
    elapsed = time.perf_counter() - t0
    write_csv(results, out / "results.csv")
    write_report(results, out / "report.md", elapsed=elapsed, jobs=jobs, quick=quick, time_limit=time_limit)
    if log is not None:
        log.write(f"wrote {out / 'report.md'} and {out / 'results.csv'} in {elapsed:.1f} s\n")
    return results


# -- the command line ------------------------------------------------------------
def _arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", type=Path, required=True, help="report folder to write (report.md, results.csv, plans/, figures/)")
    p.add_argument("--quick", action="store_true", help=f"only the quick subset ({', '.join(QUICK_CASES)})")
    p.add_argument("--cases", help="comma-separated scenario names (default: every shipped paper-* scenario)")
    p.add_argument("--methods", help=f"comma-separated methods (default: {','.join(METHODS)})")
    p.add_argument("--jobs", type=int, help="parallel processes (default: the number of cores)")
    p.add_argument("--time-limit", type=float, help="seconds per plan (default: each scenario's planner.time_limit)")
    p.add_argument("--no-figures", action="store_true", help="skip the figures")
    p.add_argument("--dask", metavar="ADDRESS",
                   help="run the jobs on the Dask scheduler at ADDRESS, e.g. tcp://10.0.0.5:8786 (default: $DRINA_DASK; "
                   "needs pip install 'drina[dask]'; --jobs is then not used; see docs/cluster.md)")


def _run(args: argparse.Namespace) -> int:
    if args.jobs is not None and args.jobs < 1:
        raise InputError(f"must be at least 1, got {args.jobs}", field="--jobs")
    if args.time_limit is not None and not args.time_limit > 0:
        raise InputError(f"must be a positive number, got {args.time_limit}", field="--time-limit")
    cases = [c.strip() for c in args.cases.split(",") if c.strip()] if args.cases else None
    methods = [m.strip() for m in args.methods.split(",") if m.strip()] if args.methods else METHODS
    from drina.bench.cluster import describe, open_cluster

    with open_cluster(args.dask) as client:  # an unreachable scheduler is exit code 2, before any run
        jobs = args.jobs if client is None else describe(client)["threads"]
        results = reproduce(args.out, cases=cases, quick=args.quick, methods=methods, jobs=jobs,
                            time_limit=args.time_limit, figures=not args.no_figures, log=sys.stderr, client=client)
    invalid = [r for r in results if r.valid is False]
    return 1 if invalid else 0


register_command("reproduce", "run the paper's cases with DRiNA* and the baseline; write a report like Table I",
                 _arguments, _run)
