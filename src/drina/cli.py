"""The ``drina`` command line: argument parsing and exit codes, nothing else."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from drina.errors import InputError
from drina.problem import Limits

EXIT_SOLVED, EXIT_NOT_SOLVED, EXIT_BAD_INPUT = 0, 1, 2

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
    p.add_argument("--anytime", action="store_true",
                   help="keep improving the plan until the time limit (the fast engine's anytime mode)")
    p.add_argument("--set", dest="engine_options", metavar="KEY=VALUE", action="append", type=engine_option,
                   default=[], help="an engine option, e.g. --set successors=diagonal --set refine=true "
                                    "(repeatable; overrides the scenario's planner options)")


def problem_from_args(args: argparse.Namespace):  # noqa: ANN201 - returns drina.problem.Problem
    """Load the scenario named on the command line and apply the overrides."""
    from dataclasses import replace

    from drina.scenario import load_scenario

    problem = load_scenario(args.scenario)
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
    p.add_argument("-o", "--output", type=Path, help="plan JSON file to write (default: SCENARIO-NAME.plan.json)")
    add_planning_options(p)
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")


def run_plan(args: argparse.Namespace) -> int:
    from drina.planner import plan

    problem = problem_from_args(args)
    out = args.output or Path(f"{problem.name}.plan.json")
    # given here for this engine: an option it does not take is an error (a scenario's are only noted)
    options = engine_options_from_args(args)
    if args.quiet:
        result = plan(problem, **options)
    else:
        from drina.progress import terminal_progress

        with terminal_progress(sys.stderr) as on_progress:  # clears its line even on Ctrl-C
            result = plan(problem, on_progress=on_progress, **options)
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
    from drina.scenario import scenario_path, shipped_scenarios

    for name in shipped_scenarios():
        print(f"{name}\t{scenario_path(name)}")
    return 0


register_command("scenarios", "list the scenarios that ship with drina", _scenarios_arguments, run_scenarios)


def _load_plugins() -> None:
    """Import the modules that add sub-commands (each is optional)."""
    import importlib

    for mod in ("drina.viz.commands", "drina.bench.commands", "drina.reproduce", "drina.generator.commands",
                "drina.trajectory.commands"):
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
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, (help_text, arguments, run) in COMMANDS.items():
        p = sub.add_parser(name, help=help_text)
        arguments(p)
        p.set_defaults(run=run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.run(args))
    except InputError as exc:
        print(f"drina: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("drina: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
