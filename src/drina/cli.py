"""The ``drina`` command line: argument parsing and exit codes, nothing else."""

from __future__ import annotations

import argparse
import os
import sys
import time
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path

from drina.errors import InputError
from drina.problem import Limits

EXIT_SOLVED, EXIT_NOT_SOLVED, EXIT_BAD_INPUT = 0, 1, 2
#: An unexpected error inside drina (a bug): one "internal error" line, the traceback with --debug.
EXIT_INTERNAL = 3
#: Standard output closed early (``drina scenarios | head``), as a process killed by SIGPIPE.
EXIT_BROKEN_PIPE = 141

#: Sub-commands: name -> (help, add_arguments, run).  Other modules register theirs here.
COMMANDS: dict[str, tuple[str, Callable[[argparse.ArgumentParser], None], Callable[[argparse.Namespace], int]]] = {}


def register_command(
    name: str,
    help: str,
    arguments: Callable[[argparse.ArgumentParser], None],
    run: Callable[[argparse.Namespace], int],
) -> None:
    """Add a sub-command: ``arguments(parser)`` declares its options, ``run(args)`` returns the exit code."""
    COMMANDS[name] = (help, arguments, run)


def positive_float(text: str) -> float:
    """argparse type: a finite number above 0."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not v > 0 or v != v or v == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text!r}")
    return v


def _integer_at_least(text: str, low: int) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None
    if v < low:
        raise argparse.ArgumentTypeError(f"must be at least {low}, got {text!r}")
    return v


def positive_int(text: str) -> int:
    """argparse type: an integer of at least 1."""
    return _integer_at_least(text, 1)


def non_negative_int(text: str) -> int:
    """argparse type: an integer of at least 0."""
    return _integer_at_least(text, 0)


def option_value(text: str) -> bool | int | float | str:
    """An option's value as written on a command line: a boolean (true/false, yes/no, on/off), a number, or a word."""
    low = text.lower()
    if low in ("true", "yes", "on"):
        return True
    if low in ("false", "no", "off"):
        return False
    for number in (int, float):
        try:
            return number(text)
        except ValueError:
            pass
    return text


def engine_option(text: str) -> tuple[str, bool | int | float | str]:
    """argparse type: ``key=value`` for an engine option (the value read by :func:`option_value`)."""
    key, sep, value = text.partition("=")
    key, value = key.strip(), value.strip()
    if not sep or not key or not value:
        raise argparse.ArgumentTypeError(f"{text!r} is not KEY=VALUE (for example successors=diagonal)")
    return key, option_value(value)


def add_planning_options(p: argparse.ArgumentParser) -> None:
    """Options shared by every command that plans: limits, grid, angle step, engine."""
    p.add_argument("--engine", help="search engine (default: the scenario's, else the library default)")
    p.add_argument("--time-limit", type=positive_float, help="seconds for the whole mission")
    p.add_argument("--max-expansions", type=positive_int, help="node expansions for the whole mission")
    p.add_argument("--resolution", type=positive_float, help="grid cell size (map units)")
    p.add_argument("--angle-step", type=positive_float, help="hinge step in degrees (must divide 360)")
    p.add_argument("--weight", type=positive_float, help="heuristic weight w (f = g + w h)")
    p.add_argument("--max-memory-gb", type=positive_float,
                   help="refuse a problem whose estimated memory passes this (default: the scenario's, else 1.5)")
    p.add_argument("--anytime", action="store_true",
                   help="keep improving the plan until the time limit (the fast engine's anytime mode)")
    p.add_argument("--set", dest="engine_options", metavar="KEY=VALUE", action="append", type=engine_option,
                   default=[], help="an engine option, e.g. --set successors=diagonal --set weight=2 "
                                    "(repeatable; overrides the scenario's planner options)")


def problem_from_args(args: argparse.Namespace):  # noqa: ANN201 - returns drina.problem.Problem
    """Load the scenario named on the command line and apply the overrides."""
    from dataclasses import replace

    from drina.scenario import load_scenario

    problem = load_scenario(args.scenario)
    from drina.planner import ANGLE_STEP_RANGE
    from drina.scenario import MAX_EXPANSIONS, TIME_LIMIT

    top = min(problem.world.width, problem.world.height)
    for flag, value, low, high, closed in (("--resolution", args.resolution, 0.0, top, False),
                                           ("--angle-step", args.angle_step, *ANGLE_STEP_RANGE, True),
                                           ("--time-limit", args.time_limit, *TIME_LIMIT, False),
                                           ("--max-expansions", args.max_expansions, *MAX_EXPANSIONS, True)):
        if value is not None and not (low <= value <= high and (closed or value > low)):
            shown = f"{value:g}" if isinstance(value, float) or abs(value) < 10**15 else f"{len(str(value))} digits"
            raise InputError(f"must be in {'[' if closed else '('}{low:g}, {high:g}], got {shown}", field=flag)
    changes: dict = {}
    if args.time_limit is not None or args.max_expansions is not None:
        changes["limits"] = Limits(
            args.time_limit if args.time_limit is not None else problem.limits.time_limit,
            args.max_expansions if args.max_expansions is not None else problem.limits.max_expansions,
        )
    if args.resolution is not None:
        changes["world"] = replace(problem.world, resolution=args.resolution)
    if args.angle_step is not None:
        changes["angle_step"] = args.angle_step
    options = dict(problem.options)
    if args.max_memory_gb is not None:
        from drina.memory_budget import max_memory_gb

        options["max_memory_gb"] = max_memory_gb(args.max_memory_gb, field="--max-memory-gb")
    if args.engine:
        options["engine"] = args.engine
    if args.weight is not None:
        options["weight"] = args.weight
    changes["options"] = options
    return problem.with_settings(**changes)


def engine_options_from_args(args: argparse.Namespace) -> dict:
    """The engine options given by ``--set`` and ``--anytime`` (a later ``--set`` of a key wins)."""
    options = dict(args.engine_options)
    if args.anytime:
        options["anytime"] = True
    return options


def _plan_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", help="scenario YAML file, or the name of a shipped scenario")
    p.add_argument("-o", "--output", type=Path,
                   help="plan JSON file to write (default: SCENARIO.plan.json in the current folder, SCENARIO being "
                        "the scenario file's own name)")
    add_planning_options(p)
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")


def run_plan(args: argparse.Namespace) -> int:
    from drina.io_safety import check_output, default_output
    from drina.planner import plan
    from drina.scenario import scenario_path

    started = time.perf_counter()
    problem = problem_from_args(args)
    read_s = time.perf_counter() - started  # reading the map counts against the time limit
    # checked before the search, so that a plan is never lost to an output that cannot be written
    out = check_output(args.output or default_output(scenario_path(args.scenario), ".plan.json"), inputs=problem.inputs)
    # given here for this engine: an option it does not take is an error (a scenario's are only noted)
    options = engine_options_from_args(args)
    if args.quiet:
        result = plan(problem, spent=read_s, **options)
    else:
        from drina.planner import DEFAULT_ENGINE
        from drina.progress import compiling_notice, terminal_progress

        if (problem.options.get("engine") or DEFAULT_ENGINE) == "fast":
            from drina.search.fast import warm_up

            with compiling_notice(sys.stderr):
                warm_up()  # what plan() does first, before its clock starts (not in read_s): with a word if long
        with terminal_progress(sys.stderr) as on_progress:  # clears its line even on Ctrl-C
            result = plan(problem, on_progress=on_progress, spent=read_s, **options)
    result.save(out)
    if not args.quiet:
        c = result.cost
        s = result.stats
        line = f"{problem.name}: {result.status}"
        if result.solved:
            line += f", {len(result)} states, module_travel {c['module_travel']:.1f}, paper_g {c['paper_g']:.1f}"
        elif result.message:
            line += f" ({result.message})"
        line += f", {s['expansions']} expansions in {s['time_s']:.2f} s -> {out}"
        print(line)
    return EXIT_SOLVED if result.solved else EXIT_NOT_SOLVED


register_command("plan", "plan a scenario and write a plan file", _plan_arguments, run_plan)


def _scenarios_arguments(p: argparse.ArgumentParser) -> None:
    pass


def run_scenarios(args: argparse.Namespace) -> int:
    from drina.scenario import scenario_path, scenario_summary, shipped_scenarios

    for name in shipped_scenarios():
        path = scenario_path(name)
        print(f"{name}\t{scenario_summary(path)}\t{path}")
    return 0


register_command("scenarios", "list the scenarios that ship with drina", _scenarios_arguments, run_scenarios)


def _load_plugins() -> None:
    """Import the modules that add sub-commands (each is optional)."""
    import importlib

    for mod in ("drina.viz.commands", "drina.viz.show", "drina.bench.commands", "drina.reproduce", "drina.generator.commands",
                "drina.trajectory.commands", "drina.simulate.commands"):
        try:
            importlib.import_module(mod)
        except ModuleNotFoundError as exc:
            if exc.name is None or not mod.startswith(exc.name):
                raise


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit code 2
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    _load_plugins()
    parser = _Parser(prog="drina", description="Path planning for reconfigurable chain-of-squares robots (DRiNA*).")
    from drina import __version__

    parser.add_argument("--version", action="version", version=f"drina {__version__}")
    parser.add_argument("--debug", action="store_true",
                        help="show the traceback of an error (accepted anywhere on the command line)")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, (help_text, arguments, run) in COMMANDS.items():
        p = sub.add_parser(name, help=help_text)
        arguments(p)
        p.set_defaults(run=run)
    return parser


def _pop_debug(argv: list[str]) -> bool:
    """Remove every ``--debug`` before a ``--`` from ``argv``; whether there was one."""
    end = argv.index("--") if "--" in argv else len(argv)
    found = "--debug" in argv[:end]
    argv[:end] = [a for a in argv[:end] if a != "--debug"]
    return found


def _stdout_gone() -> int:
    """Standard output was closed by its reader: say nothing more, and let the interpreter's last flush pass."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # stdout is not a file (captured in tests)
        pass
    return EXIT_BROKEN_PIPE


def _internal(exc: BaseException, debug: bool) -> int:
    if debug:
        import traceback

        traceback.print_exception(exc, file=sys.stderr)
    what = "out of memory" if isinstance(exc, MemoryError) else f"{type(exc).__name__}: {exc}".splitlines()[0][:300]
    hint = "" if debug else " (run again with --debug for the traceback)"
    print(f"drina: internal error: {what}{hint}", file=sys.stderr)
    return EXIT_INTERNAL


def run_command(args: argparse.Namespace, *, debug: bool = False) -> int:
    """Run a parsed command through drina's one error path.

    An :class:`InputError` prints one line and returns 2; any other exception is
    an internal error (one line, the traceback with ``debug``) and returns 3;
    a closed standard output returns quietly.  Warnings raised while the
    command runs are shown after it only if it did not fail on its input, so
    that a refused input prints exactly one line.
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("default")
        try:
            code = int(args.run(args))
            sys.stdout.flush()
        except InputError as exc:
            if debug:
                import traceback

                traceback.print_exception(exc, file=sys.stderr)
            print(f"drina: error: {exc}", file=sys.stderr)
            return EXIT_BAD_INPUT
        except KeyboardInterrupt:
            print("drina: interrupted", file=sys.stderr)
            return 130
        except BrokenPipeError:
            return _stdout_gone()
        except Exception as exc:  # noqa: BLE001 - the one place where a bug (or a MemoryError) becomes one line
            return _internal(exc, debug)
    for w in caught:
        sys.stderr.write(warnings.formatwarning(w.message, w.category, w.filename, w.lineno))
    return code


def main(argv: Sequence[str] | None = None) -> int:
    """The ``drina`` command: parse ``argv`` (default: the process's) and run the command; the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = _pop_debug(argv)
    try:
        parser = build_parser()
    except Exception as exc:  # noqa: BLE001 - a broken plug-in module
        return _internal(exc, debug)
    args = parser.parse_args(argv)
    return run_command(args, debug=debug)


if __name__ == "__main__":
    # run the importable module's main, so that commands registered by plug-ins (which import drina.cli) are found
    from drina.cli import main as _main

    sys.exit(_main())
