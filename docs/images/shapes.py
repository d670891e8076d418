"""Draw docs/images/shapes.png: the four-module robot's named shapes, its modules and hinges numbered.

    python docs/images/shapes.py
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from drina.kinematics import hinge_points, module_corners  # noqa: E402
from drina.robot import Robot  # noqa: E402
from drina.viz.scene import MODULE_COLOURS  # noqa: E402


def main() -> None:
    robot = Robot(4, 10.0)
    names = ["O", "I", "L", "Z", "T"]
    fig, axes = plt.subplots(1, len(names), figsize=(12, 3.4))
    for ax, name in zip(axes, names, strict=True):
        q = np.asarray(robot.shapes[name], dtype=float)
        corners = module_corners(robot, 0.0, 0.0, q)
        hinges = hinge_points(robot, 0.0, 0.0, q)
        for i, sq in enumerate(corners):
            ax.fill(*sq.T, facecolor=MODULE_COLOURS[i], alpha=0.8, edgecolor="black", lw=1)
            c = sq.mean(axis=0)
            ax.text(*c, str(i + 1), ha="center", va="center", fontsize=11, weight="bold", color="white")
        for i in range(1, robot.modules):
            ax.plot(*hinges[i], "o", color="black", ms=5)
            ax.annotate(f"q{i + 1}", hinges[i], xytext=(4, 4), textcoords="offset points", fontsize=8)
        ax.plot(0, 0, "x", color="black", ms=7)
        h = np.radians(q[0])
        ax.annotate("", (6 * np.cos(h), 6 * np.sin(h)), (0, 0), arrowprops={"arrowstyle": "->", "lw": 1.2})
        ax.set_title(f"{name}: q = ({', '.join(f'{v:g}' for v in q)})", fontsize=9)
        ax.set_aspect("equal")
        ax.margins(0.15)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle("The four-module robot's named shapes. Module 1's centre (x) is (x, y), its arrow the heading q1; "
                 "hinge q_i (dot) turns modules i..n", fontsize=9)
    fig.tight_layout()
    out = Path(__file__).with_name("shapes.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
