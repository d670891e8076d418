"""Running a benchmark: scenarios x planners x repetitions, each run in a fresh process.

Every run is a child process (``python -m drina.bench.runner TASK RESULT``):
it isolates crashes, gives each run the same cold start, and lets the
parent measure the child's peak memory honestly (``ru_maxrss`` of that child
alone, from ``wait4``) and enforce the time budget with a hard kill
(``KILL_FACTOR`` times the budget plus ``STARTUP_MARGIN`` seconds for imports).

Memory is the resident-set high-water mark of the child's own address space
(``VmHWM`` in ``/proc/<pid>/status``; Linux).  ``ru_maxrss`` is not used on
Linux because it carries the parent's peak over ``fork``/``exec``.  The child
reads ``VmHWM`` just before planning and just after it (before it validates
the plan), so ``peak_rss_mb`` is the process's peak up to the end of planning
(interpreter, imports and the scenario included) and ``plan_mem_mb`` the growth
that planning caused.  The parent polls the child's ``VmHWM`` while it waits,
so a killed run still reports its peak.  Elsewhere ``ru_maxrss`` is the
fallback.  Times are the planner call's wall-clock time measured in the child
(``time.perf_counter`` around :func:`drina.plan` or OMPL's ``solve`` plus
simplification); process start and imports are not counted.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from drina.bench.specs import PlannerSpec, parse_spec

#: The hard kill comes at ``KILL_FACTOR * time_limit + STARTUP_MARGIN`` seconds (OMPL's benchmark allows 25 % more).
KILL_FACTOR = 1.25
STARTUP_MARGIN = 60.0
#: The environment variable that gives a run's child the pid of the process that waits for it.
PARENT_ENV = "DRINA_BENCH_PARENT"

#: The columns of one run, in CSV order (see docs/bench.md for their meaning).
RUN_FIELDS = (
    "scenario", "planner", "family", "name", "options", "rep", "seed", "time_limit",
    "status", "solved", "time_s", "solve_s", "simplify_s", "prepare_s", "shortcut_s", "loop_s", "wall_s", "cpu_steal",
    "warmup_s", "expansions", "generated", "us_per_expansion", "us_per_expansion_search",
    "peak_rss_mb", "plan_mem_mb",
    "module_travel", "module_travel_raw", "lower_bound", "travel_ratio", "paper_g", "solution_length",
    "path_states", "graph_states", "state_checks", "motion_checks", "checks_per_s", "verified", "ompl_status", "message",
    "weight_reached", "world_family", "expect", "correct", "witness_travel", "witness_ratio",
    "worker", "motion_state_tests", "motion_step_tests", "tests_per_s",
)


@dataclass(frozen=True)
class Task:
    """One run: a scenario, a planner spec, a repetition index and its seed, under a time budget."""

    scenario: str
    planner: str
    rep: int
    seed: int
    time_limit: float
    validate: bool = True
    warmup: bool = True

    def to_json(self) -> str:
        return json.dumps(self.__dict__)


@dataclass
class Outcome:
    """How the child process ended, as the parent saw it."""

    returncode: int | None
    killed: bool
    wall_s: float
    maxrss_kb: int
    stderr_tail: str = ""
    result: dict[str, Any] | None = None
    pre: dict[str, Any] | None = None
    #: the machine's CPU steal share while the child ran (see :func:`steal_share`)
    steal: float | None = None


# ------------------------------------------------------------------ the parent side
def vm_hwm_kb(pid: int | str = "self") -> int | None:
    """Peak resident set size (``VmHWM``, kB) of a process's current address space, or None if unknown."""
    try:
        with open(f"/proc/{pid}/status", "rb") as f:
            for line in f:
                if line.startswith(b"VmHWM:"):
                    return int(line.split()[1])
    except (OSError, ValueError, IndexError):
        pass
    return None


def peak_rss_kb() -> int:
    """This process's peak resident set size in kB (VmHWM, else ru_maxrss)."""
    hwm = vm_hwm_kb()
    if hwm is not None:
        return hwm
    import resource

    return int(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)


def wait_with_deadline(proc: subprocess.Popen, deadline: float, poll: float = 0.02) -> tuple[int, bool, int]:
    """Wait for ``proc``; kill its process group at ``deadline`` (perf_counter time).

    Returns ``(returncode, killed, peak_kb)``: the child's peak resident set
    size, from polling its ``VmHWM`` (the last value read before it exited or
    was killed), else from ``wait4``'s ``ru_maxrss``.
    """
    killed = False
    hwm: int | None = None
    while True:
        pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
        if pid == proc.pid:
            break
        hwm = vm_hwm_kb(proc.pid) or hwm
        if time.perf_counter() >= deadline:
            killed = True
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            pid, status, usage = os.wait4(proc.pid, 0)
            break
        time.sleep(poll)
    code = os.waitstatus_to_exitcode(status)
    proc.returncode = code  # tell Popen the child has been reaped
    return code, killed, int(hwm if hwm is not None else usage.ru_maxrss)


def cpu_times() -> list[int] | None:
    """The machine's cumulative CPU times (``/proc/stat``'s ``cpu`` line, in clock ticks), or None off Linux."""
    try:
        with open("/proc/stat") as fh:
            head = fh.readline().split()
    except OSError:
        return None
    if not head or head[0] != "cpu":
        return None
    return [int(v) for v in head[1:]]


def steal_share(before: list[int] | None, after: list[int] | None) -> float | None:
    """The share of all CPU time that the hypervisor gave to other guests between two :func:`cpu_times`.

    On a virtual machine, "steal" time slows every timed run without showing
    in the load average: 0.4 means that 40 % of the cores' time went
    elsewhere.  None when unknown (not Linux, or no steal column).
    """
    if before is None or after is None or len(before) < 8 or len(after) < 8:
        return None
    # user nice system idle iowait irq softirq steal (guest time is already in user)
    delta = [b - a for a, b in zip(before[:8], after[:8], strict=True)]
    total = sum(delta)
    return round(delta[7] / total, 3) if total > 0 else None


def run_child(task: Task, *, kill_after: float | None = None, python: str | None = None) -> Outcome:
    """Run ``task`` in a fresh interpreter and collect what it reported."""
    limit = kill_after if kill_after is not None else KILL_FACTOR * task.time_limit + STARTUP_MARGIN
    with tempfile.TemporaryDirectory(prefix="drina-bench-") as tmp:
        tdir = Path(tmp)
        task_file, result_file = tdir / "task.json", tdir / "result.json"
        task_file.write_text(task.to_json())
        with open(tdir / "stdout", "wb") as out, open(tdir / "stderr", "wb") as err:
            cpu0 = cpu_times()
            t0 = time.perf_counter()
            proc = subprocess.Popen(
                [python or sys.executable, "-m", "drina.bench.runner", str(task_file), str(result_file)],
                stdout=out, stderr=err, stdin=subprocess.DEVNULL, start_new_session=True,
                env={**os.environ, PARENT_ENV: str(os.getpid())},
            )
            code, killed, maxrss = wait_with_deadline(proc, t0 + limit)
            wall = time.perf_counter() - t0
            steal = steal_share(cpu0, cpu_times())
        stderr = (tdir / "stderr").read_text(errors="replace")
        tail = _stderr_tail(stderr)
        result = _read_json(result_file)
        pre = _read_json(Path(str(result_file) + ".pre"))
    return Outcome(code, killed, wall, maxrss, tail, result, pre, steal)


def _stderr_tail(text: str, lines: int = 3) -> str:
    keep = [ln for ln in text.splitlines() if ln.strip() and "leaked" not in ln and "nanobind" not in ln]
    return " | ".join(keep[-lines:])[-400:]


def _read_json(path: Path) -> dict[str, Any] | None:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def row_of(task: Task, spec: PlannerSpec, outcome: Outcome, lower_bound: float, label: str = "") -> dict[str, Any]:
    """One CSV row (all of :data:`RUN_FIELDS`) from a task and how its child ended."""
    row: dict[str, Any] = {k: "" for k in RUN_FIELDS}
    row.update(
        scenario=label or task.scenario, planner=spec.label, family=spec.family, name=spec.name,
        options=";".join(f"{k}={v}" for k, v in sorted(spec.options.items())),
        rep=task.rep, seed=task.seed, time_limit=task.time_limit, wall_s=round(outcome.wall_s, 4),
        lower_bound=lower_bound, cpu_steal="" if outcome.steal is None else outcome.steal,
    )
    res = outcome.result
    if res is None:
        if outcome.killed:
            row.update(status="killed", message=f"killed after {outcome.wall_s:.1f} s (no answer within the hard limit)")
        else:
            row.update(status="crash", message=f"exit code {outcome.returncode}: {outcome.stderr_tail}")
        row.update(solved=False, time_s=round(outcome.wall_s, 6), peak_rss_mb=round(outcome.maxrss_kb / 1024.0, 2))
        if outcome.pre:
            row.update({k: outcome.pre[k] for k in ("world_family", "expect") if k in outcome.pre})
            if row.get("expect"):
                row["correct"] = False
        if outcome.pre and outcome.pre.get("maxrss_kb"):
            row["plan_mem_mb"] = round((outcome.maxrss_kb - outcome.pre["maxrss_kb"]) / 1024.0, 2)
        return row
    for k in RUN_FIELDS:
        if k in res and k not in ("scenario", "planner", "rep", "seed", "time_limit"):
            row[k] = res[k]
    if spec.family == "drina" and res.get("effective_options"):
        row["options"] = ";".join(f"{k}={v}" for k, v in sorted(res["effective_options"].items()))
    before, after = res.get("maxrss_before_kb"), res.get("maxrss_after_kb")
    peak_kb = after if after else outcome.maxrss_kb
    row["peak_rss_mb"] = round(peak_kb / 1024.0, 2)
    if before and after:
        row["plan_mem_mb"] = round((after - before) / 1024.0, 2)
    exp = res.get("expansions")
    if isinstance(exp, int) and exp > 0 and res.get("time_s"):
        total = float(res["time_s"])
        row["us_per_expansion"] = round(1e6 * total / exp, 3)
        if isinstance(res.get("loop_s"), (int, float)):
            search = float(res["loop_s"])  # the expansion loop's own time, as the engine measured it
        else:
            search = total
            for part in ("prepare_s", "shortcut_s"):
                if isinstance(res.get(part), (int, float)):
                    search -= float(res[part])
        row["us_per_expansion_search"] = round(1e6 * max(search, 0.0) / exp, 3)
    gen = res.get("generated")
    if spec.family == "drina" and isinstance(gen, int) and gen > 0 and res.get("time_s"):
        # children that passed the compiled tests, per second of planning: a lower bound of drina's checks
        row["checks_per_s"] = round(gen / float(res["time_s"]), 1)
    if row["solved"] and row.get("verified") is False:  # a plan the checks reject does not count as solved
        row.update(status="invalid", solved=False)
    mt = res.get("module_travel")
    if row["solved"] and isinstance(mt, (int, float)) and lower_bound and math.isfinite(lower_bound) and lower_bound > 0:
        row["travel_ratio"] = round(float(mt) / lower_bound, 6)
    wt = res.get("witness_travel")
    if row["solved"] and isinstance(mt, (int, float)) and isinstance(wt, (int, float)) and wt > 0:
        row["witness_ratio"] = round(float(mt) / wt, 6)
    if row.get("expect"):
        row["correct"] = row["status"] == row["expect"]
    return row


# ------------------------------------------------------------------ the child side
def execute(task: Task, pre_file: Path | None = None) -> dict[str, Any]:
    """Run one task in this process and return its result (used by the child process)."""
    from drina.problem import Limits
    from drina.scenario import load_scenario

    spec = parse_spec(task.planner)
    problem = load_scenario(task.scenario)
    problem = problem.with_settings(limits=Limits(task.time_limit, problem.limits.max_expansions))
    out: dict[str, Any] = {"scenario_name": problem.name, **world_facts(problem)}
    if spec.family == "drina":
        import drina.planner as planner_mod

        _ensure_engine(spec.name)
        accepted = planner_mod.accepted_options(planner_mod.ENGINES.get(spec.name))
        inherited = {k: v for k, v in problem.options.items() if k != "engine" and k not in spec.options}
        dropped = {k: v for k, v in inherited.items() if accepted is not None and k not in accepted}
        if dropped:
            problem = problem.with_settings(options={k: v for k, v in problem.options.items() if k not in dropped})
            what = ",".join(f"{k}={v}" for k, v in sorted(dropped.items()))
            out["options_note"] = f"scenario option(s) {what} not taken by engine {spec.name}: ignored"
        opts = {k: v for k, v in problem.options.items() if k != "engine"}
        opts.update(spec.options)
        out["effective_options"] = opts
        if task.warmup:
            out.update(_warm_up(problem, spec))
        before = peak_rss_kb()
        _write_pre(pre_file, before, out)
        t0 = time.perf_counter()
        plan = planner_mod.plan(problem, engine=spec.name, **spec.options)
        elapsed = time.perf_counter() - t0
        after = peak_rss_kb()
        cost = plan.cost
        stats = plan.stats
        out.update(
            status=plan.status, solved=plan.solved, time_s=round(elapsed, 6), solve_s=round(elapsed, 6), simplify_s=0.0,
            expansions=int(stats.get("expansions", 0)), generated=int(stats.get("generated", 0)),
            maxrss_before_kb=before, maxrss_after_kb=after, message=plan.message,
        )
        notes = (out["message"], out.get("options_note", ""), out.get("warmup_note", ""))
        out["message"] = "; ".join(m for m in notes if m)
        all_segs = [seg for seg in stats.get("segments", []) if isinstance(seg, dict)]
        if all_segs and all("loop_s" in seg or not seg.get("expansions") for seg in all_segs):
            out["loop_s"] = round(sum(float(seg.get("loop_s", 0.0)) for seg in all_segs), 6)
        segs = [seg for seg in all_segs if "prepare_s" in seg]
        if segs:
            out["prepare_s"] = round(sum(float(seg["prepare_s"]) for seg in segs), 6)
            out["shortcut_s"] = round(sum(float(seg.get("shortcut", {}).get("time_s", 0.0)) for seg in segs), 6)
            # the lowest weight whose iteration finished (the anytime mode: how far down its schedule it came)
            weights = [min(seg.get("weights_completed") or [seg.get("final_weight", math.nan)]) for seg in segs]
            if weights and all(isinstance(w, (int, float)) and math.isfinite(w) for w in weights):
                out["weight_reached"] = float(max(weights))
        if plan.solved:
            out.update(
                module_travel=round(cost["module_travel"], 6), paper_g=round(cost["paper_g"], 6),
                path_states=len(plan), solution_length=round(_solution_length(plan), 6),
            )
            if task.validate:
                from drina.validate import validate_plan

                problems = validate_plan(plan, problem)
                out["verified"] = not problems
                if problems:
                    out["message"] = f"validator: {problems[0]}"
        return out
    from drina.bench.ompl_peer import solve_with_ompl

    before = peak_rss_kb()
    _write_pre(pre_file, before, out)
    res = solve_with_ompl(
        problem, spec.name, time_limit=task.time_limit, seed=task.seed,
        run=str(spec.options.get("run", "first")), simplify=bool(spec.options.get("simplify", 1)),
        extension_range=spec.options.get("range"),
    )
    after = peak_rss_kb()
    res.pop("states", None)
    res["solved"] = res["status"] == "solved"
    res["maxrss_before_kb"], res["maxrss_after_kb"] = before, after
    for k in ("time_s", "solve_s", "simplify_s", "module_travel", "module_travel_raw", "paper_g", "solution_length"):
        if isinstance(res.get(k), float):
            res[k] = round(res[k], 6)
    out.update(res)
    return out


def world_facts(problem: Any) -> dict[str, Any]:
    """A scenario's world family ("shipped" for the shipped ones), its expected answer and its witness's travel."""
    from drina.scenario import shipped_scenarios

    source = Path(problem.source) if problem.source else None
    shipped = source is not None and source.parent.name == "scenarios" and source.stem in shipped_scenarios() \
        and source.parent.parent.name == "drina"
    out: dict[str, Any] = {"world_family": problem.world_family or ("shipped" if shipped else ""),
                           "expect": problem.expect}
    witness = source.with_name(source.stem + ".witness.plan.json") if source is not None else None
    if witness is not None and witness.is_file():
        from drina.plan import Plan

        try:
            out["witness_travel"] = round(Plan.load(witness).cost["module_travel"], 6)
        except Exception:  # noqa: BLE001 - a witness we cannot read leaves the column empty
            pass
    return out


def warmup_problem(problem: Any) -> Any:
    """A tiny problem with ``problem``'s robot, shape, lattice and options: three grid steps on an empty map.

    Running an engine on it first loads its compiled code (numba's disk cache)
    without touching anything of the benchmarked map, so the timed run
    measures planning, not loading.  Three steps, so that the fast engine's
    path has inner states and its shortcutting (loaded separately, about
    0.06 s) runs too.
    """
    from drina.problem import Limits, Pose
    from drina.world.map import Map

    world, robot = problem.world, problem.robot
    res = float(world.resolution)
    half = robot.modules * robot.side * 1.5 + world.inflation + 2 * res
    cells = int(math.ceil(half / res))
    size = 2 * cells * res + 2 * res
    small = Map(size, size, (), res, world.inflation)
    q = tuple(problem.start.q)
    start = Pose(cells * res, cells * res, q)
    goal = Pose(cells * res + 3 * res, cells * res, q)
    return problem.with_settings(world=small, start=start, goals=(goal,), limits=Limits(10.0, 100_000), name="warm-up")


def _warm_up(problem: Any, spec: PlannerSpec) -> dict[str, Any]:
    import drina.planner as planner_mod

    t0 = time.perf_counter()
    note = ""
    try:
        planner_mod.plan(warmup_problem(problem), engine=spec.name, **spec.options)
    except Exception as exc:  # a failed warm-up is reported, the timed run still happens
        note = f"warm-up failed: {exc}"[:200]
    out: dict[str, Any] = {"warmup_s": round(time.perf_counter() - t0, 6)}
    if note:
        out["warmup_note"] = note
    return out


def _write_pre(path: Path | None, maxrss_kb: int, facts: dict[str, Any]) -> None:
    """What the parent needs of a run that may not finish: memory before planning, the world's facts."""
    if path is not None:
        path.write_text(json.dumps({"maxrss_kb": maxrss_kb, **{k: facts[k] for k in ("world_family", "expect")
                                                                if k in facts}}))


def _solution_length(plan: Any) -> float:
    """Euclidean length of the plan in the (x, y, q1..qn) space, q1 the short way round (OMPL's 'solution length')."""
    import numpy as np

    from drina.costs import angle_deltas

    if len(plan) < 2:
        return 0.0
    d = np.concatenate((np.diff(plan.xs)[:, None], np.diff(plan.ys)[:, None], angle_deltas(plan.qs)), axis=1)
    return float(np.linalg.norm(d, axis=1).sum())


#: Modules that register further engines when imported.
ENGINE_MODULES = ("drina.baseline",)


def _ensure_engine(name: str) -> None:
    """Make sure engine ``name`` is registered (importing the modules that register engines)."""
    import importlib

    import drina.planner as planner_mod

    for mod in (f"drina.search.{name}", *ENGINE_MODULES):
        if name in planner_mod.ENGINES:
            return
        try:
            importlib.import_module(mod)
        except ImportError:
            pass


def known_engines() -> list[str]:
    """drina engines available to the benchmark (importing ``drina.search.fast`` if it is not registered yet)."""
    import drina.planner as planner_mod

    _ensure_engine("fast")
    _ensure_engine("baseline")
    return sorted(planner_mod.ENGINES)


def exit_with_parent(period: float = 1.0) -> None:
    """End this process (exit code 3) soon after the process that started it is gone.

    The parent (named by ``$DRINA_BENCH_PARENT``, which :func:`run_child` sets, in case
    it died before this process got here) enforces the hard time limit; when it dies (a
    Dask worker lost mid-run, a local ``drina bench`` interrupted), the child
    would otherwise go on planning with nobody to kill it or read its result.
    A daemon thread checks the parent once per ``period`` seconds, whenever
    the interpreter lets it run (not inside a compiled call that holds the GIL).
    """
    parent = int(os.environ.get(PARENT_ENV) or os.getppid())

    def watch() -> None:
        while True:
            time.sleep(period)
            if os.getppid() != parent:
                os._exit(3)

    threading.Thread(target=watch, name="drina-exit-with-parent", daemon=True).start()


def child_main(argv: list[str]) -> int:
    """Entry point of a run's child process: ``python -m drina.bench.runner TASK_JSON RESULT_JSON``."""
    task_file, result_file = Path(argv[0]), Path(argv[1])
    task = Task(**json.loads(task_file.read_text()))
    exit_with_parent()
    try:
        result = execute(task, pre_file=Path(str(result_file) + ".pre"))
    except Exception as exc:  # report, do not crash: the parent records it as an error run
        from drina.errors import InputError

        kind = "input error" if isinstance(exc, InputError) else type(exc).__name__
        result = {"status": "error", "solved": False, "message": f"{kind}: {exc}"[:400]}
    result_file.write_text(json.dumps(result))
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)  # skip interpreter teardown (nothing left to do; keeps OMPL's binding quiet)


# ------------------------------------------------------------------ the loop
@dataclass
class BenchPlan:
    """What to run: scenarios (names or paths), planner specs, repetitions and the budget."""

    scenarios: list[str]
    specs: list[PlannerSpec]
    reps: int = 3
    ompl_reps: int | None = None
    time_limit: float = 30.0
    seed: int = 1
    validate: bool = True
    warmup: bool = True
    notes: list[str] = field(default_factory=list)
    labels: dict[str, str] = field(default_factory=dict)

    def reps_for(self, spec: PlannerSpec) -> int:
        return self.ompl_reps if (spec.is_ompl and self.ompl_reps is not None) else self.reps

    def tasks(self) -> list[tuple[Task, PlannerSpec]]:
        """Runs in order: per scenario, repetition-major (planners interleaved, so drift hits all alike)."""
        out = []
        top = max(self.reps_for(s) for s in self.specs)
        for sc in self.scenarios:
            for rep in range(top):
                for spec in self.specs:
                    if rep < self.reps_for(spec):
                        task = Task(sc, spec.text, rep, self.seed + rep, self.time_limit, self.validate, self.warmup)
                        out.append((task, spec))
        return out


def lower_bounds(bench: BenchPlan) -> dict[str, float]:
    """Each scenario's module-travel lower bound (nan, with a note in ``bench.notes``, when unavailable)."""
    bounds: dict[str, float] = {}
    for sc in bench.scenarios:
        lb, why = lower_bound_of(sc)
        bounds[sc] = lb
        if why and why not in bench.notes:
            bench.notes.append(why)
    return bounds


#: The module-travel lower bound's visibility graph has a pair per two of its vertices (about five per obstacle
#: corner): on the 50 m floor's 1,608 corners that was 7 GB and minutes in the bench's parent, so maps with more
#: obstacle vertices than this get none (the generated suite's have at most about 300).
LOWER_BOUND_MAX_VERTICES = 1000


def lower_bound_of(scenario: str) -> tuple[float, str]:
    """The scenario's module-travel lower bound, or ``(nan, why not)``."""
    from drina.scenario import load_scenario

    try:
        from drina.search.heuristics import module_travel_lower_bound  # type: ignore[attr-defined]
    except ImportError:
        return math.nan, "drina.search.heuristics.module_travel_lower_bound is not available"
    try:
        problem = load_scenario(scenario)
        vertices = sum(len(o.exterior.coords) - 1 + sum(len(r.coords) - 1 for r in o.interiors)
                       for o in problem.world.obstacles)
        if vertices > LOWER_BOUND_MAX_VERTICES:
            return math.nan, (f"no module-travel lower bound for {Path(scenario).name}: its {vertices} obstacle vertices "
                              f"are more than the bound's visibility graph is computed for ({LOWER_BOUND_MAX_VERTICES})")
        return float(module_travel_lower_bound(problem)), ""
    except Exception as exc:  # a bound we cannot compute is reported, not fatal
        return math.nan, f"module_travel_lower_bound failed on {scenario}: {exc}"


def run_bench(
    bench: BenchPlan,
    *,
    on_run: Callable[[int, int, dict[str, Any]], None] | None = None,
) -> list[dict[str, Any]]:
    """Run every task of ``bench`` in its own process; return one row per run."""
    rows: list[dict[str, Any]] = []
    bounds = lower_bounds(bench)
    tasks = bench.tasks()
    for i, (task, spec) in enumerate(tasks):
        outcome = run_child(task)
        row = row_of(task, spec, outcome, bounds[task.scenario], bench.labels.get(task.scenario, ""))
        rows.append(row)
        if on_run is not None:
            on_run(i + 1, len(tasks), row)
    return rows


if __name__ == "__main__":
    sys.exit(child_main(sys.argv[1:]))
