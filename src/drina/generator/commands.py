"""``drina generate``: the command line of :func:`drina.generator.generate`."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from drina.cli import positive_int, register_command


def _arguments(p: argparse.ArgumentParser) -> None:
    from drina.generator.families import FAMILIES

    p.add_argument("--family", required=True, help=f"world family: {', '.join(FAMILIES)}")
    p.add_argument("--count", type=positive_int, default=10, help="how many worlds (default 10)")
    p.add_argument("--seed", type=int, default=0, help="random seed: the same seed gives the same worlds (default 0)")
    p.add_argument("--out", type=Path, required=True, help="folder to write into (made if missing)")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")


def run(args: argparse.Namespace) -> int:
    from drina.generator import generate

    paths = generate(args.family, args.count, args.seed, args.out)
    if not args.quiet:
        print(f"wrote {len(paths)} {args.family} worlds to {args.out}", file=sys.stdout)
    return 0


register_command("generate", "generate worlds (scenarios with witness plans) of a world family", _arguments, run)
