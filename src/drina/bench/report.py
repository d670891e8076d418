"""What ``drina bench`` writes: a CSV of runs, a Markdown summary, and OMPL benchmark logs.

The OMPL log follows the grammar in OMPL's ``doc/markdown/benchmark.md``
("The benchmark logfile format"), one file per scenario (one OMPL
"experiment"), all planners of that scenario in it, so that OMPL's
``ompl_benchmark_statistics.py`` can load the files into a database for
Planner Arena.
"""

from __future__ import annotations

import csv
import math
import statistics
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from drina.bench.ompl_peer import (
    OMPL_STATUS,
    STATUS_ABORT,
    STATUS_APPROXIMATE,
    STATUS_CRASH,
    STATUS_EXACT,
    STATUS_INFEASIBLE,
    STATUS_TIMEOUT,
    STATUS_UNKNOWN,
)
from drina.bench.runner import RUN_FIELDS
from drina.bench.specs import PlannerSpec
from drina.io_safety import atomic_path, write_text_atomic

#: The target ratio of per-expansion time, paper engine over fast engine (issue 3).
PER_EXPANSION_TARGET = 300.0

#: Properties recorded for every run in the OMPL log: (name, type), sorted by name as OMPL does.
LOG_RUN_PROPERTIES: tuple[tuple[str, str], ...] = tuple(sorted((
    ("approximate solution", "BOOLEAN"),
    ("checks per second", "REAL"),
    ("correct solution", "BOOLEAN"),
    ("expansions", "INTEGER"),
    ("generated", "INTEGER"),
    ("graph states", "INTEGER"),
    ("memory", "REAL"),
    ("module travel", "REAL"),
    ("module travel ratio", "REAL"),
    ("motion checks", "INTEGER"),
    ("paper g", "REAL"),
    ("peak rss", "REAL"),
    ("simplification time", "REAL"),
    ("solution length", "REAL"),
    ("solution segments", "INTEGER"),
    ("solved", "BOOLEAN"),
    ("state checks", "INTEGER"),
    ("status", "ENUM"),
    ("time", "REAL"),
    ("time per expansion", "REAL"),
)))

_DRINA_STATUS = {
    "solved": STATUS_EXACT,
    "invalid": STATUS_EXACT,  # the planner answered, the checks rejected the plan ("correct solution" 0)
    "limit_reached": STATUS_TIMEOUT,
    "approximate": STATUS_APPROXIMATE,
    "no_path": STATUS_INFEASIBLE,
    "killed": STATUS_CRASH,
    "crash": STATUS_CRASH,
    "error": STATUS_ABORT,
}


# ------------------------------------------------------------------ CSV
def write_csv(rows: Sequence[dict[str, Any]], path: Path) -> Path:
    """One line per run, the columns of :data:`drina.bench.runner.RUN_FIELDS`."""
    path = Path(path)
    with atomic_path(path) as tmp, tmp.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(RUN_FIELDS), extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: _csv_value(r.get(k, "")) for k in RUN_FIELDS})
    return path


def _csv_value(v: Any) -> Any:
    if isinstance(v, float) and not math.isfinite(v):
        return ""
    return v


def read_csv(path: Path) -> list[dict[str, str]]:
    """The rows of a CSV written by :func:`write_csv` (values as strings)."""
    with Path(path).open(newline="") as f:
        return list(csv.DictReader(f))


# ------------------------------------------------------------------ summary
def _num(v: Any) -> float | None:
    if v is None or v == "" or isinstance(v, bool):
        return None
    try:
        x = float(v)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def _truthy(v: Any) -> bool:
    return v is True or str(v).lower() in ("true", "1")


def _median(values: Iterable[Any]) -> float | None:
    xs = [x for x in (_num(v) for v in values) if x is not None]
    return statistics.median(xs) if xs else None


def summarize(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per (scenario, planner), in first-seen order: counts and medians over the repetitions.

    Times, expansions, per-expansion times and memory are medians over all
    runs; module travel and its ratio to the lower bound are medians over the
    solved runs.  ``per_exp_vs_paper`` is the paper engine's median
    per-expansion time on the same scenario divided by this planner's.
    """
    groups: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for r in rows:
        groups.setdefault((str(r["scenario"]), str(r["planner"])), []).append(r)
    out = []
    for (sc, pl), rs in groups.items():
        solved = [r for r in rs if _truthy(r.get("solved"))]
        statuses: dict[str, int] = {}
        for r in rs:
            statuses[str(r.get("status"))] = statuses.get(str(r.get("status")), 0) + 1
        out.append({
            "scenario": sc, "planner": pl, "family": rs[0].get("family", ""), "name": rs[0].get("name", ""),
            "inherited": _inherited(rs[0]),
            "runs": len(rs), "solved": len(solved), "statuses": statuses,
            "time_s": _median(r.get("time_s") for r in rs),
            "expansions": _median(r.get("expansions") for r in rs),
            "us_per_expansion": _median(r.get("us_per_expansion") for r in rs),
            "us_per_expansion_search": _median(r.get("us_per_expansion_search") for r in rs),
            "peak_rss_mb": _median(r.get("peak_rss_mb") for r in rs),
            "module_travel": _median(r.get("module_travel") for r in solved),
            "travel_ratio": _median(r.get("travel_ratio") for r in solved),
            "lower_bound": _median(r.get("lower_bound") for r in rs),
            "time_limit": _median(r.get("time_limit") for r in rs),
        })
    for s in out:
        for key, ratio in (("us_per_expansion", "per_exp_vs_paper"), ("us_per_expansion_search", "per_exp_vs_paper_search")):
            base = _paper_baseline(out, s["scenario"], key)
            s[ratio] = (base / s[key]) if (base and s[key]) else None
    return out


def _inherited(row: dict[str, Any]) -> str:
    """Engine options a drina run took from the scenario (not from its spec), as ``k=v`` text."""
    if row.get("family") != "drina" or not row.get("options"):
        return ""
    from drina.bench.specs import parse_spec

    try:
        own = parse_spec(str(row["planner"])).options
    except Exception:  # a row from elsewhere: show nothing rather than fail
        return ""
    pairs = [kv for kv in str(row["options"]).split(";") if "=" in kv and kv.split("=", 1)[0] not in own]
    return ",".join(pairs)


def _paper_baseline(summary: Sequence[dict[str, Any]], scenario: str, key: str = "us_per_expansion") -> float | None:
    """Median per-expansion time (``key``) of the paper engine on ``scenario`` (the spec ``paper`` if present)."""
    papers = [s for s in summary if s["scenario"] == scenario and s["family"] == "drina" and s["name"] == "paper"]
    papers.sort(key=lambda s: s["planner"] != "paper")
    for s in papers:
        if s[key]:
            return s[key]
    return None


def _f(v: float | None, digits: int = 3) -> str:
    if v is None:
        return "–"
    if v == 0:
        return "0"
    mag = abs(v)
    if mag >= 1000:
        return f"{v:,.0f}"
    if mag >= 100:
        return f"{v:.0f}"
    if mag >= 10:
        return f"{v:.1f}"
    if mag >= 1:
        return f"{v:.2f}"
    return f"{v:.{digits}g}"


def _status_text(statuses: dict[str, int]) -> str:
    short = {"limit_reached": "limit", "approximate": "approx"}
    return ", ".join(f"{short.get(k, k)} {v}" for k, v in sorted(statuses.items(), key=lambda kv: -kv[1]))


def _planner_cell(s: dict[str, Any]) -> str:
    cell = f"`{s['planner']}`"
    return f"{cell} ({s['inherited']} from the scenario)" if s.get("inherited") else cell


def markdown_table(summary: Sequence[dict[str, Any]]) -> str:
    """The results table (one line per scenario x planner)."""
    head = (
        "| scenario | planner | solved | outcomes | time s | expansions | µs / exp. | µs / exp. in search "
        "| paper ÷ this per exp. (total / search) | peak RSS MB | module travel | travel ÷ bound |"
    )
    lines = [head, "|" + "---|" * 12]
    for s in summary:
        r1, r2 = s["per_exp_vs_paper"], s["per_exp_vs_paper_search"]
        ratio = f"×{_f(r1)} / ×{_f(r2)}" if (r1 and r2) else "–"
        lines.append(
            f"| {s['scenario']} | {_planner_cell(s)} | {s['solved']}/{s['runs']} | {_status_text(s['statuses'])} "
            f"| {_f(s['time_s'])} | {_f(s['expansions'])} | {_f(s['us_per_expansion'])} | {_f(s['us_per_expansion_search'])} "
            f"| {ratio} | {_f(s['peak_rss_mb'])} | {_f(s['module_travel'])} | {_f(s['travel_ratio'])} |"
        )
    return "\n".join(lines)


def targets(summary: Sequence[dict[str, Any]], *, ompl_budget: float = 30.0) -> list[str]:
    """Plain statements of the issue's targets, measured on ``summary`` (met or not, with the numbers)."""
    lines: list[str] = []
    scenarios = list(dict.fromkeys(s["scenario"] for s in summary))
    # 1. cost per expansion, fast vs paper
    for sc in scenarios:
        fast = [s for s in summary if s["scenario"] == sc and s["family"] == "drina" and s["name"] == "fast"]
        base = _paper_baseline(summary, sc)
        for s in fast:
            if base is None or not s["per_exp_vs_paper"]:
                why = "no paper-engine expansions on this scenario" if base is None else "no expansions"
                lines.append(f"- per-expansion time, `{s['planner']}` vs `paper` on {sc}: not measurable ({why})")
                continue
            parts = []
            for key, ratio, what in (("us_per_expansion", "per_exp_vs_paper", "total time"),
                                     ("us_per_expansion_search", "per_exp_vs_paper_search", "search only")):
                b, r = _paper_baseline(summary, sc, key), s[ratio]
                verdict = "met" if (r and r >= PER_EXPANSION_TARGET) else "NOT met"
                parts.append(f"{what}: {_f(b)} µs ÷ {_f(s[key])} µs = ×{_f(r)} ({verdict})")
            lines.append(
                f"- per-expansion time, `{s['planner']}` vs `paper` on {sc}, target ×{PER_EXPANSION_TARGET:.0f}: "
                + "; ".join(parts)
            )
    # 2. success against OMPL
    for sc in scenarios:
        ompl = [s for s in summary if s["scenario"] == sc and s["family"] == "ompl"]
        drina = [s for s in summary if s["scenario"] == sc and s["family"] == "drina"]
        if not ompl or not drina:
            continue
        best_ompl = max(s["solved"] / s["runs"] for s in ompl)
        best_name = ", ".join(f"`{s['planner']}`" for s in ompl if s["solved"] / s["runs"] == best_ompl)
        proved = sum(s["statuses"].get("no_path", 0) for s in drina)
        budget = max((s["time_limit"] or 0) for s in ompl)
        for s in drina:
            rate = s["solved"] / s["runs"]
            verdict = "met" if rate >= best_ompl else "NOT met"
            lines.append(
                f"- success on {sc}: `{s['planner']}` {s['solved']}/{s['runs']} vs best OMPL {best_ompl:.0%} "
                f"({best_name}): {verdict}"
            )
        if best_ompl == 0:
            if proved:
                lines.append(
                    f"- {sc}: every OMPL planner failed in {_f(budget)} s; no plan exists at the lattice's resolution "
                    f"(drina reported no_path in {proved} runs), so there is nothing to solve"
                )
            else:
                solvers = [f"`{s['planner']}`" for s in drina if s["solved"] == s["runs"]]
                verdict = "met" if solvers else "NOT met"
                lines.append(
                    f"- {sc}: every OMPL planner failed in {_f(budget)} s; drina configurations solving every run: "
                    f"{', '.join(solvers) or 'none'} ({verdict})"
                )
        if budget and abs(budget - ompl_budget) > 1e-9:
            lines.append(f"- note: the OMPL budget on {sc} was {_f(budget)} s, not the issue's {ompl_budget:g} s")
    return lines


def markdown_report(rows: Sequence[dict[str, Any]], meta: dict[str, Any], notes: Sequence[str] = ()) -> str:
    """The whole Markdown report: command, machine, table, targets, notes."""
    summary = summarize(rows)
    parts = [
        "# drina bench",
        "",
        f"Command: `{meta.get('command', '')}`",
        "",
        f"Machine: {meta.get('cpu', '?')}, {meta.get('cores', '?')} cores, {meta.get('memory_gb', '?')} GB; "
        f"{meta.get('platform', '')}; Python {meta.get('python', '')}, numpy {meta.get('numpy', '')}, "
        f"drina {meta.get('drina', '')}" + (f" ({meta['git']})" if meta.get("git") else "")
        + (f", OMPL {meta['ompl']}" if meta.get("ompl") else ", OMPL not installed") + ".",
        "",
        f"Started {meta.get('started', '')}; {meta.get('runs', len(rows))} runs in {_f(meta.get('total_s'))} s; "
        f"budget {_f(meta.get('time_limit'))} s per run; repetitions: {meta.get('reps_text', '')}; "
        f"load average (1, 5, 15 min) {meta.get('load_start', '?')} at the start, {meta.get('load_end', '?')} at the end"
        + (f"; CPU steal (time the hypervisor gave to other guests) {meta['cpu_steal']:.0%} of the run"
           if meta.get("cpu_steal") is not None else "") + ".",
        "",
        "Medians over the repetitions (module travel and its ratio over solved runs only). "
        "`paper ÷ this` is the paper engine's median time per expansion on the same scenario, in this run, "
        "divided by this planner's. See docs/bench.md for every column.",
        "",
        markdown_table(summary),
        "",
    ]
    from drina.bench.world_families import family_summary, family_table

    by_family = family_summary(rows)
    if by_family:
        parts += ["## By world family", "",
                  "Solved: feasible worlds (`expect: solved`) with a plan; correct no_path: infeasible worlds "
                  "(`expect: no_path`) proved so. Time percentiles over every run; travel ratios are medians over "
                  "solved runs (witness: the generator's own path).", "", family_table(by_family), ""]
    t = targets(summary)
    if t:
        parts += ["## Targets", "", *t, ""]
    if notes:
        parts += ["## Notes", "", *[f"- {n}" for n in notes], ""]
    return "\n".join(parts)


# ------------------------------------------------------------------ OMPL benchmark log
def _clean(text: str) -> str:
    return "_".join(str(text).split()) or "NO_NAME"


def _log_value(v: Any, kind: str) -> str:
    if v is None or v == "":
        return ""
    if kind == "BOOLEAN":
        return "1" if _truthy(v) else "0"
    x = _num(v)
    if x is None:
        return "nan" if str(v).lower() == "nan" else ""
    if kind in ("INTEGER", "ENUM"):
        return str(int(round(x)))
    return f"{x:.10g}"


def _run_values(r: dict[str, Any]) -> dict[str, Any]:
    status = str(r.get("status", ""))
    if r.get("family") == "ompl" and _num(r.get("ompl_status")) is not None and status not in ("killed", "crash", "error"):
        code = int(_num(r["ompl_status"]) or 0)
    else:
        code = _DRINA_STATUS.get(status, STATUS_UNKNOWN)
    solved = _truthy(r.get("solved"))
    is_ompl = r.get("family") == "ompl"
    segs = _num(r.get("path_states"))
    mem = _num(r.get("plan_mem_mb"))
    per = _num(r.get("us_per_expansion"))
    return {
        "approximate solution": code == STATUS_APPROXIMATE,
        "checks per second": _num(r.get("checks_per_s")),
        "correct solution": r.get("verified") if r.get("verified") not in (None, "") else None,
        "expansions": None if is_ompl else r.get("expansions"),
        "generated": None if is_ompl else r.get("generated"),
        "graph states": r.get("graph_states") if is_ompl else None,
        "memory": mem if mem is not None and mem >= 0 else None,
        "module travel": r.get("module_travel") if solved else None,
        "module travel ratio": r.get("travel_ratio") if solved else None,
        "motion checks": r.get("motion_checks") if is_ompl else None,
        "paper g": r.get("paper_g") if solved else None,
        "peak rss": r.get("peak_rss_mb"),
        "simplification time": r.get("simplify_s") if r.get("simplify_s") not in (None, "") else 0.0,
        "solution length": r.get("solution_length") if solved else None,
        "solution segments": (segs - 1) if (solved and segs) else None,
        "solved": solved,
        "state checks": r.get("state_checks") if is_ompl else None,
        "status": code,
        "time": r.get("solve_s") if r.get("solve_s") not in (None, "") else r.get("time_s"),
        "time per expansion": per / 1e6 if per is not None else None,
    }


def ompl_log_text(
    scenario: str,
    rows: Sequence[dict[str, Any]],
    specs: Sequence[PlannerSpec],
    meta: dict[str, Any],
    *,
    properties: dict[str, float] | None = None,
) -> str:
    """One scenario's runs as an OMPL benchmark log (one experiment, every planner that ran on it)."""
    mine = [r for r in rows if r["scenario"] == scenario]
    props = {k: v for k, v in (properties or {}).items() if v is not None and math.isfinite(float(v))}
    out: list[str] = [f"drina version {meta.get('drina', '0')}", f"Experiment {_clean('drina-bench-' + scenario)}"]
    if props:
        out.append(f"{len(props)} experiment properties")
        for k, v in props.items():
            kind = "INTEGER" if float(v) == int(v) and isinstance(v, int) else "REAL"
            out.append(f"{_clean(k)} {kind} = {_log_value(v, kind)}")
    out += [f"Running on {_clean(meta.get('hostname', 'UNKNOWN'))}", f"Starting at {meta.get('started', '')}"]
    setup = [
        f"drina bench on scenario {scenario}",
        f"command: {meta.get('command', '')}",
        f"time budget per run: {meta.get('time_limit', '')} s",
        "planners: " + " ".join(s.text for s in specs),
    ]
    out += ["<<<|", *setup, "|>>>"]
    machine = f"{meta.get('cpu', '?')}, {meta.get('cores', '?')} cores, {meta.get('memory_gb', '?')} GB"
    cpu = [machine, str(meta.get("platform", ""))]
    out += ["<<<|", *cpu, "|>>>"]
    times = [x for x in (_num(r.get("wall_s")) for r in mine) if x is not None]
    reps = max((int(r["rep"]) + 1 for r in mine), default=0)
    out += [
        f"{int(meta.get('seed', 1))} is the random seed",
        f"{_log_value(meta.get('time_limit', 0.0), 'REAL')} seconds per run",
        "0 MB per run",
        f"{reps} runs per planner",
        f"{_log_value(sum(times), 'REAL')} seconds spent to collect the data",
        "1 enum type",
        "status|" + "|".join(OMPL_STATUS),
    ]
    by_spec = [(s, [r for r in mine if r["planner"] == s.text]) for s in specs]
    by_spec = [(s, rs) for s, rs in by_spec if rs]
    out.append(f"{len(by_spec)} planners")
    used: set[str] = set()
    for spec, rs in by_spec:
        name = spec.log_name()
        k = 2
        while name in used:
            name, k = f"{spec.log_name()}_{k}", k + 1
        used.add(name)
        common = {"spec": spec.text, "family": spec.family, ("planner" if spec.is_ompl else "engine"): spec.name}
        opts = dict(spec.options)
        if spec.is_ompl:
            opts.setdefault("run", "first")
            opts.setdefault("simplify", 1)
        elif rs[0].get("options"):
            opts = dict(kv.split("=", 1) for kv in str(rs[0]["options"]).split(";") if "=" in kv)
        common.update({k: v for k, v in opts.items()})
        out.append(name)
        out.append(f"{len(common)} common properties")
        out += [f"{k} = {v}" for k, v in sorted(common.items())]
        out.append(f"{len(LOG_RUN_PROPERTIES)} properties for each run")
        out += [f"{n} {t}" for n, t in LOG_RUN_PROPERTIES]
        out.append(f"{len(rs)} runs")
        for r in rs:
            vals = _run_values(r)
            out.append("".join(f"{_log_value(vals[n], t)}; " for n, t in LOG_RUN_PROPERTIES))
        out.append(".")
    return "\n".join(out) + "\n"


def write_ompl_logs(
    rows: Sequence[dict[str, Any]],
    specs: Sequence[PlannerSpec],
    meta: dict[str, Any],
    out_dir: Path,
    *,
    properties: dict[str, dict[str, float]] | None = None,
) -> list[Path]:
    """Write ``<out_dir>/<scenario>.log`` for every scenario; return the paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for sc in dict.fromkeys(r["scenario"] for r in rows):
        p = out_dir / f"{_clean(sc)}.log"
        write_text_atomic(p, ompl_log_text(sc, rows, specs, meta, properties=(properties or {}).get(sc)))
        paths.append(p)
    return paths
