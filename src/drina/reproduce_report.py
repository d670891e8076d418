"""The report of ``drina reproduce``: the Table I analogue, the energy comparison, the paper's claims checked.

What the paper claims is written down here once, per case (:data:`PAPER`),
and every claim is checked against the results of the run; a claim that the
run does not bear out is listed under "Where we differ from the paper" with
the reason: an automatic one (a time limit, an exhausted search, a failed
validation, the numbers) and, where the cause is understood, the note kept in
:data:`NOTES`.
"""

from __future__ import annotations

import os
import platform
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from drina.reproduce import Result

#: The paper's Table I, its text and its figures' captions, per case.
#: ``baseline``: whether the existing (predefined-pattern) methods found a path
#: (None: the paper reports none).  ``table``: the paper's navigation costs.


@dataclass(frozen=True)
class PaperCase:
    title: str
    baseline: bool | None
    table: dict[str, float | None] = field(default_factory=dict)
    note: str = ""


PAPER: dict[str, PaperCase] = {
    "paper-case1": PaperCase(
        "Table I case 1: O to O through a narrow passage, no room to reconfigure before it", False,
        {"Modified A* [21]": None, "Heat conduction [24]": None, "EBITR* [23]": None, "DRiNA*": 1543.207}),
    "paper-case2": PaperCase(
        "Table I case 2: O to O through a narrow passage, ample room on both sides", True,
        {"Modified A* [21]": 2083.389, "Heat conduction [24]": 2083.389, "EBITR* [23]": 1908.504, "DRiNA*": 1781.302},
        "EBITR*, heat conduction and modified A* used 7.14 %, 16.95 % and 16.95 % more energy than DRiNA*"),
    "paper-case3": PaperCase(
        "Table I case 3: L to L, confined", False,
        {"Modified A* [21]": None, "Heat conduction [24]": None, "EBITR* [23]": None, "DRiNA*": 1619.541}),
    "paper-case4": PaperCase(
        "Table I case 4: in-place reconfiguration succeeds only with a detour", True,
        {"Modified A* [21]": None, "Heat conduction [24]": 1209.515, "EBITR* [23]": 1209.515, "DRiNA*": 1102.755},
        "heat conduction and EBITR* succeed (9.68 % more than DRiNA*), modified A* fails"),
    "paper-case5": PaperCase(
        "Table I case 5: confined, only reconfiguration on the move succeeds", False,
        {"Modified A* [21]": None, "Heat conduction [24]": None, "EBITR* [23]": None, "DRiNA*": 1656.76}),
    "paper-case6": PaperCase(
        "Table I case 6: confined, only reconfiguration on the move succeeds", False,
        {"Modified A* [21]": None, "Heat conduction [24]": None, "EBITR* [23]": None, "DRiNA*": 1244.306}),
    "paper-fig5a": PaperCase("Fig. 5(a): complex environment, O at L1 to O at L2", False),
    "paper-fig5b": PaperCase("Fig. 5(b): complex environment, Z to I to O to O over four waypoints", False),
    "paper-fig5c": PaperCase("Fig. 5(c): complex environment, L to O to O to L over four waypoints", False),
    "paper-fig6-n2": PaperCase("Fig. 6: two-module robot in a confined environment", None),
    "paper-fig6-n3": PaperCase("Fig. 6: three-module robot in a confined environment", None),
    "paper-fig6-n5": PaperCase("Fig. 6: five-module robot in a confined environment", None),
}

#: What we know about a case's result beyond the numbers (from the analysis of real runs; docs/reproduce.md).
NOTES: dict[str, str] = {
    "paper-case2": "The size of the gap depends on the map and on DRiNA*'s weight: with 70 x 70 cm rooms the baseline "
                   "can reconfigure right at the passage, so it loses only the transitions' module travel, not a detour.",
    "paper-case4": "Our baseline's detour is long by construction (back through a 60 cm corridor to the large room "
                   "and again forward as an I), so its extra cost is far above the paper's 9.7 %; the paper's map, "
                   "and with it the length of its detour, is not available.",
    "paper-fig6-n2": "The paper runs no existing method on two modules. Our baseline, generalised to any chain, finds "
                     "a path: a two-module V -> I transition swings one module through 90 degrees only, which fits "
                     "in the 26 x 26 cm closet.",
}

METHOD_NAMES = {"drina": "DRiNA*", "baseline": "baseline", "baseline-energy": "baseline-energy"}


def scenario_comment(case: str) -> str:
    """The comment block at the top of a shipped scenario file (its stated properties)."""
    from drina.scenario import scenario_path

    lines = []
    try:
        text = scenario_path(case).read_text()
    except OSError:
        return ""
    for line in text.splitlines():
        if not line.startswith("#"):
            break
        lines.append(line[1:].rstrip()[1:] if line.startswith("# ") else line[1:].rstrip())
    return "\n".join(lines).strip()


def _fmt(v: float | None, digits: int = 1) -> str:
    return "-" if v is None else f"{v:.{digits}f}"


def _pct(a: float, b: float) -> float:
    """How much more ``a`` is than ``b``, in percent."""
    return (a - b) / b * 100.0


def _more_or_less(p: float) -> str:
    return f"{p:.1f} % more" if p >= 0 else f"{-p:.1f} % less"


@dataclass
class Claim:
    text: str
    ok: bool
    evidence: str
    reason: str = ""


def _why_unsolved(r: Result) -> str:
    if r.status == "limit_reached":
        return f"{METHOD_NAMES.get(r.method, r.method)} stopped at its limit ({r.message}) after {r.expansions} expansions"
    if r.status == "no_path":
        return f"{METHOD_NAMES.get(r.method, r.method)} exhausted its search space ({r.message})"
    return f"{r.method}: {r.status} {r.message}"


def check_claims(results: Sequence[Result]) -> list[Claim]:
    """Every claim of the paper that this run can test, with the evidence for or against it."""
    by = {(r.case, r.method): r for r in results}
    cases = list(dict.fromkeys(r.case for r in results))
    variants = [m for m in dict.fromkeys(r.method for r in results) if m != "drina"]
    claims: list[Claim] = []
    for case in cases:
        paper = PAPER.get(case)
        d = by.get((case, "drina"))
        if d is not None:
            ev = f"{d.status}" + (f", module travel {d.module_travel:.1f}, valid: {d.valid}" if d.solved else "")
            claims.append(Claim(f"{case}: DRiNA* finds a path", d.solved, ev, "" if d.solved else _why_unsolved(d)))
        if paper is None or paper.baseline is None:
            continue
        for v in variants:
            b = by.get((case, v))
            if b is None:
                continue
            if paper.baseline:
                ok = b.solved
                reason = "" if ok else _why_unsolved(b)
                claims.append(Claim(f"{case}: the predefined-pattern method ({v}) finds a path", ok,
                                    b.status + (f", module travel {b.module_travel:.1f}" if b.solved else ""), reason))
            else:
                ok = not b.solved
                if b.status == "limit_reached":
                    ok = False
                    reason = f"{v} stopped at its limit before it could show that no path exists ({b.message})"
                elif b.solved:
                    reason = (f"{v} found a path (module travel {b.module_travel:.1f}): this map leaves room for an "
                              "in-place transition")
                else:
                    reason = ""
                claims.append(Claim(f"{case}: the predefined-pattern method ({v}) fails", ok,
                                    b.status + (f" ({b.message})" if b.message else ""), reason))
    # cost: where both succeed, DRiNA* is cheaper
    for case in cases:
        d = by.get((case, "drina"))
        for v in variants:
            b = by.get((case, v))
            if d is None or b is None or not (d.solved and b.solved):
                continue
            p = _pct(b.module_travel, d.module_travel)  # type: ignore[arg-type]
            ok = p > 0
            reason = "" if ok else (
                f"{v}'s plan is cheaper in module travel ({b.module_travel:.1f} vs {d.module_travel:.1f}); "
                f"{v} is an optimal search of its own space while DRiNA* runs weighted A* "
                f"(weight {d.stats.get('segments', [{}])[0].get('weight', '?')}), which gives up optimality for speed")
            claims.append(Claim(f"{case}: DRiNA*'s module travel is lower than {v}'s", ok,
                                f"{d.module_travel:.1f} vs {b.module_travel:.1f}: {v} used {_more_or_less(p)}", reason))
    # case 4: the baseline's success needs a detour
    d, b = by.get(("paper-case4", "drina")), by.get(("paper-case4", "baseline"))
    if d is not None and b is not None and d.solved and b.solved and d.ref_path and b.ref_path:
        ratio = b.ref_path / d.ref_path
        claims.append(Claim("paper-case4: in-place reconfiguration needs a detour", ratio > 1.2,
                            f"module 1 travels {b.ref_path:.0f} cm with the baseline, {d.ref_path:.0f} cm with DRiNA* "
                            f"({ratio:.2f} x)", "" if ratio > 1.2 else "the baseline's path is not markedly longer"))
    solved = [r for r in results if r.solved]
    bad = [r for r in solved if not r.valid]
    claims.append(Claim("every plan passes the independent validity check", not bad,
                        f"{len(solved) - len(bad)} of {len(solved)} solved plans valid", _why_invalid(bad)))
    return claims


def _why_invalid(bad: Sequence[Result]) -> str:
    """Which plans fail validation, and the first problem of each."""
    return "; ".join(f"{r.case} {r.method}: {r.validation.split('; ')[0]}" for r in bad)


def summary_table(results: Sequence[Result]) -> str:
    """One row per case: each method's module travel (or 'no path') and time; the baseline's extra travel."""
    by = {(r.case, r.method): r for r in results}
    cases = list(dict.fromkeys(r.case for r in results))
    methods = list(dict.fromkeys(r.method for r in results))
    head = "| case | " + " | ".join(METHOD_NAMES.get(m, m) for m in methods) + " | baseline's extra travel |"
    rows = [head, "|---|" + "---:|" * len(methods) + "---:|"]
    for case in cases:
        cells = []
        for m in methods:
            r = by.get((case, m))
            if r is None:
                cells.append("")
            elif r.solved:
                cells.append(f"{r.module_travel:.0f} cm, {r.time_s:.1f} s" + ("" if r.valid else " (invalid)"))
            else:
                cells.append(("no path" if r.status == "no_path" else r.status) + f", {r.time_s:.1f} s")
        d, b = by.get((case, "drina")), by.get((case, "baseline"))
        extra = f"{_pct(b.module_travel, d.module_travel):+.1f} %" if d and b and d.solved and b.solved else "-"
        rows.append(f"| {case} | " + " | ".join(cells) + f" | {extra} |")
    return "\n".join(rows)


def render(results: Sequence[Result], *, elapsed: float, jobs: int, quick: bool = False,
           time_limit: float | None = None) -> str:
    """The Markdown report."""
    from drina import __version__

    by = {(r.case, r.method): r for r in results}
    cases = list(dict.fromkeys(r.case for r in results))
    methods = list(dict.fromkeys(r.method for r in results))
    engines = sorted({r.engine for r in results if r.method == "drina" and r.engine})
    out: list[str] = []
    w = out.append
    w("# drina reproduce: the paper's test cases, DRiNA* against the predefined-pattern baseline\n")
    w(f"drina {__version__}, {time.strftime('%Y-%m-%d %H:%M')}, {platform.machine()} with {os.cpu_count()} cores, "
      f"{jobs} parallel jobs; the whole run took **{elapsed:.1f} s**"
      + (" (quick subset)" if quick else "") + (f"; time limit {time_limit:g} s per plan" if time_limit else "") + ".\n")
    w(f"DRiNA* is drina's engine `{', '.join(engines) or '?'}` with each scenario's planner settings; "
      "`baseline` is the predefined-pattern planner minimising the paper's equation (6), "
      "`baseline-energy` the same planner minimising module travel (see `docs/reproduce.md`). "
      "All cases at 1 cm, 5 degrees, 2 cm inflation. module_travel is the paper's navigation cost "
      "(the distance travelled by all module centres, cm); time is the planner's own time.\n")

    w("## Summary\n")
    w("Module travel (the paper's navigation cost) and planning time of each method; "
      "\"baseline's extra travel\" is how much more the baseline used than DRiNA*.\n")
    w(summary_table(results))
    w("")
    w("## Table I, reproduced\n")
    w("| case | method | path found | module_travel | paper_g | time (s) | expansions | valid |")
    w("|---|---|---|---:|---:|---:|---:|---|")
    for case in cases:
        for m in methods:
            r = by.get((case, m))
            if r is None:
                continue
            found = "yes" if r.solved else ("no" if r.status == "no_path" else f"no ({r.status})")
            valid = "-" if r.valid is None else ("yes" if r.valid else "**no**")
            w(f"| {case} | {METHOD_NAMES.get(m, m)} | {found} | {_fmt(r.module_travel)} | {_fmt(r.paper_g)} | "
              f"{r.time_s:.2f} | {r.expansions} | {valid} |")
    w("")

    w("## Energy: how much more the baseline used than DRiNA*\n")
    lines = []
    for case in cases:
        d = by.get((case, "drina"))
        if d is None or not d.solved:
            continue
        parts = []
        for m in methods:
            b = by.get((case, m))
            if m == "drina" or b is None or not b.solved:
                continue
            parts.append(f"the {m} used {_more_or_less(_pct(b.module_travel, d.module_travel))} than DRiNA* "
                         f"({b.module_travel:.1f} vs {d.module_travel:.1f})")
        if parts:
            paper = PAPER.get(case)
            extra = f" The paper: {paper.note}." if paper and paper.note else ""
            note = f" {NOTES[case]}" if case in NOTES else ""
            lines.append(f"- **{case}**: " + "; ".join(parts) + "." + extra + note)
    w("\n".join(lines) if lines else "No case where both DRiNA* and a baseline found a path.")
    w("")

    claims = check_claims(results)
    w("## The paper's claims, checked\n")
    w("| claim | reproduced | evidence |")
    w("|---|---|---|")
    for c in claims:
        w(f"| {c.text} | {'yes' if c.ok else '**no**'} | {c.evidence} |")
    w("")
    w("## Where we differ from the paper\n")
    diffs = [c for c in claims if not c.ok]
    for c in diffs:
        w(f"- **{c.text}: not reproduced.** {c.reason}.")
    if not diffs:
        w("Every claim checked above holds in this run.")
    w("")
    w("Differences that hold for every run:\n")
    w("- The paper's maps exist only as pictures described in its section IV; each case here is a map we drew to have "
      "the properties the text describes (listed below and at the top of each scenario file). Absolute costs are "
      "therefore not comparable with the paper's Table I; the paper's numbers are listed below for reference.")
    w("- The paper compares three existing planners; we implement their shared limit (rigid shapes, in-place "
      "transitions by a predefined pattern) as one planner with two objectives. Where the paper's three methods "
      "disagree (case 4: modified A* fails, the other two succeed) our baseline can only stand for the majority.")
    w("- The paper's case-3 'L' vector [90, 0, 45, 135] and its Fig. 5 'O' vector [90, 0, 135, 135] are not valid "
      "in the kinematic convention that reproduces its case-1 vectors (docs/kinematics.md); the scenarios use drina's "
      "named shapes instead.")
    w("- Fig. 6: the paper runs no existing method on two, three or five modules (they are built for four); our "
      "baseline generalises to any chain, so its results are shown for information only.\n")

    w("## The cases\n")
    for case in cases:
        paper = PAPER.get(case)
        w(f"### {case}\n")
        if paper:
            w(f"*{paper.title}.*")
            if paper.table:
                w(" Paper's Table I: " + ", ".join(f"{k} {'no path' if v is None else f'{v:g}'}"
                                                     for k, v in paper.table.items()) + ".")
            w("")
        comment = scenario_comment(case)
        if comment:
            w(f"{comment}\n")
        if case in NOTES:
            w(f"*Note:* {NOTES[case]}\n")
        for m in methods:
            r = by.get((case, m))
            if r is not None and r.figure:
                w(f"![{case} {m}]({r.figure})")
        w("")
    return "\n".join(out) + "\n"


def write_report(results: Sequence[Result], path: Path, **options: Any) -> Path:
    """Write the Markdown report to ``path``."""
    from drina.io_safety import write_text_atomic

    return write_text_atomic(path, render(results, **options))
