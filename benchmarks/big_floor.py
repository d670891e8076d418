"""Write a large floor scenario: W x H at 1 cm, N boxes from a seed, and a short mission through a 16 cm gap.

Usage (from the repository root):

    python benchmarks/big_floor.py --width 2000 --height 2000 --boxes 50 --seed 1 -o /tmp/floor-20m.yaml

The floor is a walled rectangle; a wall 20 cm thick with one 16 cm gap stands
across the middle of the mission, a four-module robot (side 10) starts as an O
1 m before it and must end as an O 1 m after it (it passes as an I).  Boxes of
30 to 150 cm are scattered from ``--seed`` away from the mission's corridor.
The mission is small on purpose: what a big floor costs is then preparation.
"""

from __future__ import annotations

import argparse
import random
from pathlib import Path

import yaml


def floor(width: float, height: float, boxes: int, seed: int) -> dict:
    rng = random.Random(seed)
    cx, cy = width / 2.0, height / 2.0
    # the wall across the corridor: x in [cx - 10, cx + 10], y in [cy - 60, cy + 60], a 16 cm gap at cy
    obstacles = [
        [[cx - 10, cy - 60], [cx + 10, cy - 60], [cx + 10, cy - 8], [cx - 10, cy - 8]],
        [[cx - 10, cy + 8], [cx + 10, cy + 8], [cx + 10, cy + 60], [cx - 10, cy + 60]],
    ]
    keep_out = (cx - 150, cy - 80, cx + 150, cy + 80)
    while len(obstacles) < boxes + 2:
        w, h = rng.uniform(30, 150), rng.uniform(30, 150)
        x, y = rng.uniform(5, width - w - 5), rng.uniform(5, height - h - 5)
        if x < keep_out[2] and x + w > keep_out[0] and y < keep_out[3] and y + h > keep_out[1]:
            continue
        obstacles.append([[round(x), round(y)], [round(x + w), round(y)], [round(x + w), round(y + h)],
                          [round(x), round(y + h)]])
    return {
        "format": "drina-scenario/1",
        "name": f"floor-{width:g}x{height:g}-{boxes}-{seed}",
        "description": "benchmarks/big_floor.py: a large floor at 1 cm, a short mission through a 16 cm gap",
        "robot": {"modules": 4, "side": 10},
        "map": {"size": [width, height], "resolution": 1, "inflation": 2, "obstacles": obstacles},
        "start": {"x": cx - 100, "y": cy, "shape": "O"},
        "goals": [{"x": cx + 100, "y": cy, "shape": "O"}],
        "planner": {"angle_step": 45, "time_limit": 60},
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--width", type=float, default=2000.0, help="floor width, cm (default 2000)")
    ap.add_argument("--height", type=float, default=2000.0, help="floor height, cm (default 2000)")
    ap.add_argument("--boxes", type=int, default=50, help="number of boxes (default 50)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("-o", "--output", type=Path, required=True)
    args = ap.parse_args()
    args.output.write_text(yaml.safe_dump(floor(args.width, args.height, args.boxes, args.seed), sort_keys=False))
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
