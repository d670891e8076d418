"""Write a large floor scenario: W x H at 1 cm, N boxes from a seed, and a mission through a 16 cm gap.

Usage (from the repository root):

    python benchmarks/big_floor.py --width 2000 --height 2000 --boxes 50 --seed 1 -o /tmp/floor-20m.yaml
    python benchmarks/big_floor.py --suite benchmarks/floors      # the benchmark suite's two 50 m floors

The floor is a walled rectangle; a wall 20 cm thick and 120 cm long with one
16 cm gap stands in the middle of the floor, a four-module robot (side 10)
starts as an O ``--mission / 2`` before the gap and must end as an O as far
after it (it passes as an I).  With ``--diagonal D`` the mission runs instead
from one corner of the floor to the other, along the diagonal through the
gap, start and goal ``D`` apart.  Boxes of 30 to 150 cm are scattered from
``--seed`` away from the mission's corridor and its ends.  A short mission on
a big floor measures what the floor costs beyond the mission's need.
"""

from __future__ import annotations

import argparse
import math
import random
from pathlib import Path

import yaml

#: The benchmark suite's floors (``--suite``): the issue's 4 m mission through the gap and its 60 m one from
#: corner to corner, on one 50 m x 50 m floor at 1 cm with 400 boxes.
SUITE = {
    "floor-50m-gap-4m": {"width": 5000.0, "height": 5000.0, "boxes": 400, "seed": 1, "mission": 400.0},
    "floor-50m-corners-60m": {"width": 5000.0, "height": 5000.0, "boxes": 400, "seed": 1, "diagonal": 6000.0},
}


def floor(width: float, height: float, boxes: int, seed: int, mission: float = 200.0,
          diagonal: float | None = None) -> dict:
    """The scenario (a dict for YAML): see the module doc."""
    rng = random.Random(seed)
    cx, cy = width / 2.0, height / 2.0
    if diagonal is None:
        start, goal = (cx - mission / 2.0, cy), (cx + mission / 2.0, cy)
        name = f"floor-{width:g}x{height:g}-{boxes}-{seed}" + ("" if mission == 200.0 else f"-{mission:g}")
    else:
        off = round(diagonal / (2.0 * math.sqrt(2.0)))
        start, goal = (cx - off, cy - off), (cx + off, cy + off)
        if min(start) < 30 or max(goal[0] - width, goal[1] - height) > -30:
            raise SystemExit(f"a diagonal of {diagonal:g} does not fit the floor")
        name = f"floor-{width:g}x{height:g}-{boxes}-{seed}-diagonal-{diagonal:g}"
    # the wall across the corridor: x in [cx - 10, cx + 10], y in [cy - 60, cy + 60], a 16 cm gap at cy
    obstacles = [
        [[cx - 10, cy - 60], [cx + 10, cy - 60], [cx + 10, cy - 8], [cx - 10, cy - 8]],
        [[cx - 10, cy + 8], [cx + 10, cy + 8], [cx + 10, cy + 60], [cx - 10, cy + 60]],
    ]
    # the corridor about the gap (and, for a diagonal mission, its two ends) stays free of boxes
    keep_out = [(cx - mission / 2.0 - 50, cy - 80, cx + mission / 2.0 + 50, cy + 80)] if diagonal is None else \
        [(cx - 150, cy - 80, cx + 150, cy + 80)] + [(px - 60, py - 60, px + 60, py + 60) for px, py in (start, goal)]
    while len(obstacles) < boxes + 2:
        w, h = rng.uniform(30, 150), rng.uniform(30, 150)
        x, y = rng.uniform(5, width - w - 5), rng.uniform(5, height - h - 5)
        if any(x < k[2] and x + w > k[0] and y < k[3] and y + h > k[1] for k in keep_out):
            continue
        obstacles.append([[round(x), round(y)], [round(x + w), round(y)], [round(x + w), round(y + h)],
                          [round(x), round(y + h)]])
    return {
        "format": "drina-scenario/1",
        "name": name,
        "description": "benchmarks/big_floor.py: a large floor at 1 cm, a mission through a 16 cm gap",
        "robot": {"modules": 4, "side": 10},
        "map": {"size": [width, height], "resolution": 1, "inflation": 2, "obstacles": obstacles},
        "start": {"x": start[0], "y": start[1], "shape": "O"},
        "goals": [{"x": goal[0], "y": goal[1], "shape": "O"}],
        "planner": {"angle_step": 45, "time_limit": 60},
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--width", type=float, default=2000.0, help="floor width, cm (default 2000)")
    ap.add_argument("--height", type=float, default=2000.0, help="floor height, cm (default 2000)")
    ap.add_argument("--boxes", type=int, default=50, help="number of boxes (default 50)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--mission", type=float, default=200.0, help="start to goal through the gap, cm (default 200)")
    ap.add_argument("--diagonal", type=float, default=None,
                    help="instead: a mission from corner to corner along the diagonal, start and goal this far apart (cm)")
    out = ap.add_mutually_exclusive_group(required=True)
    out.add_argument("-o", "--output", type=Path)
    out.add_argument("--suite", type=Path, help="write the benchmark suite's floors (SUITE) into this directory")
    args = ap.parse_args()
    if args.suite is not None:
        args.suite.mkdir(parents=True, exist_ok=True)
        for name, spec in SUITE.items():
            path = args.suite / f"{name}.yaml"
            path.write_text(yaml.safe_dump({**floor(**spec), "name": name}, sort_keys=False))
            print(f"wrote {path}")
        return
    scenario = floor(args.width, args.height, args.boxes, args.seed, args.mission, args.diagonal)
    args.output.write_text(yaml.safe_dump(scenario, sort_keys=False))
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
