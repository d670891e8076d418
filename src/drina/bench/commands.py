"""``drina bench``: scenarios x planners x repetitions -> CSV, Markdown and OMPL benchmark logs."""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import shlex
import socket
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from drina.bench.report import markdown_report, summarize, write_csv, write_ompl_logs
from drina.bench.runner import BenchPlan, cpu_times, known_engines, run_bench, steal_share
from drina.bench.specs import DEFAULT_DRINA, DEFAULT_OMPL, PlannerSpec, parse_spec, parse_specs
from drina.cli import EXIT_BAD_INPUT, positive_float, positive_int, register_command
from drina.errors import InputError
from drina.io_safety import make_output_folder, write_text_atomic

QUICK_PLANNERS = ("fast", "paper", "ompl:RRTConnect")
QUICK_TIME_LIMIT = 10.0
DEFAULT_TIME_LIMIT = 30.0
DEFAULT_OUT = Path("bench-results")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenarios", nargs="*", help="scenario files or shipped scenario names (default: every shipped scenario)")
    p.add_argument(
        "-p", "--planners", nargs="+", action="extend", metavar="SPEC",
        help="planner specs such as fast fast:w=2,h=modules paper ompl:RRTConnect (default: fast at a few settings, "
        "paper, and OMPL's RRTConnect, RRT*, BIT*, PRM* when ompl is installed); put scenarios before this option",
    )
    p.add_argument("--reps", type=positive_int, help="repetitions per scenario and planner (default 3; 1 with --quick)")
    p.add_argument("--ompl-reps", type=positive_int, help="repetitions for OMPL planners (default: --reps)")
    p.add_argument("--time-limit", type=positive_float,
                   help=f"seconds per run, the same for every planner (default {DEFAULT_TIME_LIMIT:g}; "
                   f"{QUICK_TIME_LIMIT:g} with --quick)")
    p.add_argument("--seed", type=int, default=1, help="random seed of the first repetition (then seed+1, ...) for OMPL")
    p.add_argument("-o", "--out", type=Path, default=DEFAULT_OUT, help=f"output directory (default {DEFAULT_OUT})")
    p.add_argument("--quick", action="store_true",
                   help=f"a smoke run: 1 repetition, {QUICK_TIME_LIMIT:g} s, planners {' '.join(QUICK_PLANNERS)}")
    p.add_argument("--no-validate", action="store_true", help="skip the independent validation of drina's plans")
    p.add_argument("--no-warmup", action="store_true",
                   help="time drina's engines cold (by default each run first plans a tiny problem to load compiled code)")
    p.add_argument("--note", action="append", default=[], metavar="TEXT", help="a line for the report's notes (repeatable)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress lines")
    add_dask_argument(p)


def add_dask_argument(p: argparse.ArgumentParser) -> None:
    """``--dask ADDRESS`` (default ``$DRINA_DASK``): run on a Dask scheduler (docs/cluster.md)."""
    p.add_argument("--dask", metavar="ADDRESS",
                   help="run on the Dask scheduler at ADDRESS, e.g. tcp://10.0.0.5:8786 (default: $DRINA_DASK; "
                   "needs pip install 'drina[dask]'; see docs/cluster.md)")


def ompl_importable(python: str | None = None) -> bool:
    """Whether ``import ompl`` works in a fresh interpreter (checked in a child, as the runs are)."""
    try:
        r = subprocess.run(
            [python or sys.executable, "-c", "import ompl.base, ompl.geometric, os; os._exit(0)"],
            capture_output=True, timeout=120,
        )
    except (OSError, subprocess.TimeoutExpired):
        return False
    return r.returncode == 0


def _check_options(spec: PlannerSpec) -> None:
    """Fail before any run when a drina spec names an option its engine does not take."""
    from drina.planner import check_options

    try:
        check_options(spec.name, spec.options)
    except InputError as exc:
        raise InputError(f"planner spec {spec.text!r}: {exc.problem}", field="planners") from None


def ompl_planners_missing(names: list[str], python: str | None = None) -> list[str]:
    """Which of the OMPL planners ``names`` this interpreter's OMPL bindings lack (checked in a child)."""
    code = "import sys, ompl.geometric as og; print(' '.join(n for n in sys.argv[1:] if not hasattr(og, n)))"
    try:
        r = subprocess.run([python or sys.executable, "-c", code, *names], capture_output=True, text=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired):
        return []
    return r.stdout.split() if r.returncode == 0 else []


def _check_ompl_planners(specs: list[PlannerSpec]) -> None:
    """Fail before any run when a requested OMPL planner is not in the installed bindings."""
    wanted = sorted({s.name for s in specs if s.is_ompl})
    missing = set(ompl_planners_missing(wanted))
    for s in specs:
        if s.is_ompl and s.name in missing:
            from drina.bench.ompl_peer import ompl_version

            raise InputError(f"planner spec {s.text!r}: the installed OMPL ({ompl_version() or 'unknown version'}) has "
                             f"no Python binding for {s.name}", field="planners")


def choose_specs(requested: list[str] | None, quick: bool, notes: list[str],
                 ompl_check: Callable[[], bool] | None = None) -> list[PlannerSpec]:
    """The planner specs to run: the requested ones (checked), or the defaults that are installed.

    ``ompl_check`` tells whether OMPL imports where the runs will run (default: :func:`ompl_importable` here).
    """
    engines = set(known_engines())
    have_ompl = None
    if requested:
        specs = parse_specs(requested)
        for s in specs:
            if s.family == "drina" and s.name not in engines:
                known = ", ".join(sorted(engines))
                raise InputError(f"unknown drina engine {s.name!r} in planner spec {s.text!r} (known: {known})", field="planners")
            if s.family == "drina":
                _check_options(s)
    else:
        specs = [parse_spec(t) for t in (QUICK_PLANNERS if quick else DEFAULT_DRINA + DEFAULT_OMPL)]
        missing = sorted({s.name for s in specs if s.family == "drina" and s.name not in engines})
        if missing:
            notes.append(f"drina engine(s) {', '.join(missing)} not installed: their default specs were skipped")
        specs = [s for s in specs if s.family != "drina" or s.name in engines]
    if any(s.is_ompl for s in specs):
        have_ompl = ompl_check() if ompl_check is not None else ompl_importable()
        if not have_ompl and requested:
            first = next(s.text for s in specs if s.is_ompl)
            raise InputError(f"planner spec {first!r} needs OMPL, which does not import here: pip install 'drina[ompl]'",
                             field="planners")
        if not have_ompl:
            skipped = " ".join(s.text for s in specs if s.is_ompl)
            notes.append(f"OMPL planners skipped ({skipped}): the ompl package does not import; pip install 'drina[ompl]'")
            specs = [s for s in specs if not s.is_ompl]
        elif requested and ompl_check is None:
            _check_ompl_planners(specs)
    if not specs:
        raise InputError("no planner left to run", field="planners")
    return specs


def machine_info() -> dict[str, Any]:
    """The machine and software a benchmark ran on."""
    import numpy

    from drina import __version__
    from drina.bench.ompl_peer import ompl_version

    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        mem_gb = round(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30, 1)
    except (ValueError, OSError, AttributeError):
        mem_gb = "?"
    git = ""
    try:
        r = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, timeout=10,
                           cwd=Path(__file__).resolve().parent)
        git = r.stdout.strip() if r.returncode == 0 else ""
    except (OSError, subprocess.TimeoutExpired):
        pass
    return {
        "hostname": socket.gethostname() or "UNKNOWN",
        "cpu": cpu,
        "cores": os.cpu_count(),
        "memory_gb": mem_gb,
        "platform": platform.platform(),
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "drina": __version__,
        "git": git,
        "ompl": ompl_version(),
    }


def command_line(args: argparse.Namespace, scenarios: list[str], specs: list[PlannerSpec], reps: int,
                 ompl_reps: int | None, time_limit: float, client: Any = None) -> str:
    """The explicit command that reproduces this run (every default spelled out)."""
    parts = ["drina", "bench", *scenarios, "--reps", str(reps)]
    if client is not None:
        parts += ["--dask", client.scheduler.address]
    if ompl_reps is not None and ompl_reps != reps:
        parts += ["--ompl-reps", str(ompl_reps)]
    parts += ["--time-limit", f"{time_limit:g}", "--seed", str(args.seed), "--out", str(args.out)]
    if args.no_validate:
        parts.append("--no-validate")
    if args.no_warmup:
        parts.append("--no-warmup")
    parts += ["--planners", *[s.text for s in specs]]
    return shlex.join(parts)


def run(args: argparse.Namespace) -> int:
    from drina.bench.cluster import open_cluster

    with open_cluster(args.dask) as client:  # an unreachable scheduler is exit code 2, before any run
        return run_with(args, client)


def run_with(args: argparse.Namespace, client: Any) -> int:
    """The benchmark, locally (``client`` None) or on the Dask cluster of ``client``."""
    from drina.bench.cluster import describe, run_bench_dask
    from drina.scenario import load_scenario, shipped_scenarios

    notes: list[str] = list(args.note)
    scenarios = list(args.scenarios) or shipped_scenarios()
    labels: dict[str, str] = {}
    props: dict[str, dict[str, float]] = {}
    for sc in scenarios:
        problem = load_scenario(sc)  # an InputError here is exit code 2
        label = problem.name if problem.name not in labels.values() else sc
        labels[sc] = label
        props[label] = {
            "modules": problem.robot.modules, "goals": len(problem.goals),
            "resolution": float(problem.world.resolution), "angle_step": float(problem.angle_step),
        }
    on_workers = None if client is None else (lambda: all(client.run(ompl_importable).values()))
    specs = choose_specs(args.planners, args.quick, notes, ompl_check=on_workers)
    reps = args.reps or (1 if args.quick else 3)
    time_limit = args.time_limit or (QUICK_TIME_LIMIT if args.quick else DEFAULT_TIME_LIMIT)
    ompl_reps = args.ompl_reps
    bench = BenchPlan(scenarios, specs, reps=reps, ompl_reps=ompl_reps, time_limit=time_limit, seed=args.seed,
                      validate=not args.no_validate, warmup=not args.no_warmup, notes=notes, labels=labels)
    if ompl_reps is not None and ompl_reps != reps and any(s.is_ompl for s in specs):
        notes.append(f"OMPL planners ran {ompl_reps} repetition(s), drina's engines {reps}")
    out: Path = make_output_folder(args.out)
    meta = machine_info()
    meta.update(
        command=command_line(args, scenarios, specs, reps, ompl_reps, time_limit, client),
        started=datetime.datetime.now().replace(microsecond=0).isoformat(),
        time_limit=time_limit, seed=args.seed, reps=reps, ompl_reps=ompl_reps if ompl_reps is not None else reps,
        reps_text=f"{reps}" + (f" (OMPL {ompl_reps})" if ompl_reps is not None and ompl_reps != reps else ""),
    )
    if client is not None:
        meta["dask"] = cluster = describe(client)
        notes.append(f"ran on the Dask scheduler {cluster['scheduler']} ({cluster['workers']} worker(s), "
                     f"{cluster['threads']} thread(s) at the start): runs ran in parallel, see the worker column")

    def progress(i: int, total: int, row: dict[str, Any]) -> None:
        if args.quiet:
            return
        extra = f", {row['expansions']} expansions" if row.get("expansions") not in ("", None) else ""
        t = row.get("time_s")
        t_text = f"{float(t):.2f} s" if t not in ("", None) else "?"
        where = f" on {row['worker']}" if row.get("worker") else ""
        print(f"[{i}/{total}] {row['scenario']} {row['planner']} rep {row['rep']}: {row['status']} in {t_text}{extra}{where}",
              file=sys.stderr, flush=True)

    t0 = time.perf_counter()
    meta["load_start"] = _load()
    cpu0 = cpu_times()
    rows = run_bench(bench, on_run=progress) if client is None else run_bench_dask(bench, client, on_run=progress)
    meta["total_s"] = round(time.perf_counter() - t0, 3)
    meta["load_end"] = _load()
    meta["cpu_steal"] = steal_share(cpu0, cpu_times())
    meta["runs"] = len(rows)
    csv_path = write_csv(rows, out / "results.csv")
    md = markdown_report(rows, meta, bench.notes)
    md_path = out / "results.md"
    write_text_atomic(md_path, md)
    logs = write_ompl_logs(rows, specs, meta, out / "ompl", properties=props)
    write_text_atomic(out / "meta.json", json.dumps({**meta, "notes": bench.notes,
                                                     "summary": _jsonable(summarize(rows))}, indent=2) + "\n")
    if not args.quiet:
        print(md)
        print(f"wrote {csv_path}, {md_path}, {len(logs)} OMPL log(s) in {out / 'ompl'}", file=sys.stderr)
    return 0


def _load() -> str:
    """The 1, 5 and 15 minute load averages (other work on the machine skews timings)."""
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "?"


def _jsonable(v: Any) -> Any:
    if isinstance(v, dict):
        return {str(k): _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, float) and v != v:
        return None
    return v


def _run_checked(args: argparse.Namespace) -> int:
    try:
        return run(args)
    except InputError:
        raise
    except OSError as exc:
        print(f"drina bench: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT


register_command("bench", "benchmark planners on scenarios: CSV, Markdown table, OMPL benchmark logs", add_arguments, _run_checked)
