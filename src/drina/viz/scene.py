"""What every picture of a plan needs: the plan's states, the map it was planned in, and the poses asked for.

A plan file does not hold the map.  :func:`find_problem` looks for the scenario
in this order (the first that works wins):

1. a scenario given explicitly (a file path or a shipped scenario's name, or a
   :class:`~drina.problem.Problem` object);
2. the problem a plan made in this process still carries (``plan.problem``);
3. the plan file's ``source`` field (the scenario file's absolute path, written
   by ``drina plan`` since this field was added), or a file of that name next to
   the plan file;
4. the plan's ``scenario`` name, if a shipped scenario has that name.

If none is found (or the one found has another robot), the pictures still show
the robot, without a map, and a :class:`VizWarning` says why.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry import box

from drina.costs import angle_deltas, step_module_travel
from drina.errors import InputError
from drina.kinematics import module_corners
from drina.plan import Plan
from drina.problem import Pose, Problem
from drina.world.map import Map


class VizWarning(UserWarning):
    """Something a picture could not show as asked (for example: no map was found)."""


#: Module colours (colour-blind friendly, after Okabe & Ito / Tol), one per module, cycled.
MODULE_COLOURS = (
    "#0072B2",  # blue
    "#E69F00",  # orange
    "#009E73",  # green
    "#CC3311",  # red
    "#9467BD",  # purple
    "#56B4E9",  # sky
    "#8C564B",  # brown
    "#E377C2",  # pink
    "#7F7F7F",  # grey
    "#BCBD22",  # olive
)
OBSTACLE_COLOUR = "#4a4a4a"
INFLATION_COLOUR = "#c9c9c9"
FREE_COLOUR = "#ffffff"


def module_colour(i: int) -> str:
    """The colour of module ``i`` (0-based)."""
    return MODULE_COLOURS[i % len(MODULE_COLOURS)]


def inflated_region(world: Map) -> shapely.Geometry:
    """Where the robot may not be: the obstacles grown by the inflation, and the band along the walls."""
    parts = [world.inflated_obstacles()]
    if world.inflation > 0:
        inner = box(world.inflation, world.inflation, world.width - world.inflation, world.height - world.inflation)
        parts.append(world.bounds.difference(inner))
    return shapely.union_all(parts).intersection(world.bounds)


def find_problem(
    plan: Plan, scenario: str | Path | Problem | None = None, *, plan_file: str | Path | None = None
) -> tuple[Problem | None, str]:
    """The problem (map, start, goals) a plan belongs to, and a note saying why there is none."""
    from drina.scenario import load_scenario, shipped_scenarios

    if isinstance(scenario, Problem):
        return _checked(plan, scenario, "the given problem")
    if scenario is not None:
        problem = load_scenario(scenario)  # an explicit request: its errors are the user's to see
        return _checked(plan, problem, f"scenario {scenario}")
    if isinstance(plan.problem, Problem):
        return _checked(plan, plan.problem, "the plan's problem")
    tried: list[str] = []
    if plan.source:
        candidates = [Path(plan.source)]
        if plan_file is not None:
            candidates.append(Path(plan_file).parent / Path(plan.source).name)
        for c in candidates:
            if c.is_file():
                try:
                    return _checked(plan, load_scenario(c), f"scenario file {c}")
                except InputError as exc:
                    tried.append(f"{c} ({exc.problem})")
            else:
                tried.append(f"{c} (not found)")
    if plan.scenario and plan.scenario in shipped_scenarios():
        return _checked(plan, load_scenario(plan.scenario), f"shipped scenario {plan.scenario}")
    what = f"the plan's source {', '.join(tried)}" if tried else "the plan file names no scenario file"
    if plan.scenario:
        what += f", and no shipped scenario is called {plan.scenario!r}"
    return None, f"no map found ({what}); drawing the robot only: pass --scenario FILE_OR_NAME"


def _checked(plan: Plan, problem: Problem, what: str) -> tuple[Problem | None, str]:
    r, p = plan.robot, problem.robot
    if r.modules != p.modules or abs(r.side - p.side) > 1e-9 or tuple(r.hinges) != tuple(p.hinges):
        return None, (
            f"{what} has another robot ({p.modules} modules of side {p.side:g}) than the plan "
            f"({r.modules} modules of side {r.side:g}); drawing the robot only"
        )
    return problem, ""


@dataclass
class Scene:
    """A plan ready to draw: states, module squares and centres, costs so far, the map and the poses asked for."""

    plan: Plan
    problem: Problem | None
    note: str = ""
    corners: NDArray[np.float64] = field(init=False, repr=False)
    centres: NDArray[np.float64] = field(init=False, repr=False)
    travel_so_far: NDArray[np.float64] = field(init=False, repr=False)
    paper_g_so_far: NDArray[np.float64] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        plan = self.plan
        n = plan.robot.modules
        if len(plan):
            self.corners = plan.corners()
            self.centres = self.corners.mean(axis=-2)
            steps = step_module_travel(plan.robot, plan.xs, plan.ys, plan.qs)
            lin = np.abs(np.diff(plan.xs)) + np.abs(np.diff(plan.ys))
            ang = np.abs(np.radians(angle_deltas(plan.qs))).sum(axis=-1)
            self.travel_so_far = np.concatenate(([0.0], np.cumsum(steps)))
            self.paper_g_so_far = np.concatenate(([0.0], np.cumsum(lin + plan.robot.side * ang)))
        else:
            self.corners = np.zeros((0, n, 4, 2))
            self.centres = np.zeros((0, n, 2))
            self.travel_so_far = np.zeros(0)
            self.paper_g_so_far = np.zeros(0)

    @property
    def world(self) -> Map | None:
        return self.problem.world if self.problem is not None else None

    @property
    def n_states(self) -> int:
        return len(self.plan)

    def waypoint_states(self) -> list[int]:
        """State indices of the start and of each goal reached."""
        if not self.n_states:
            return []
        idx = [0] + [b for _, _, b in self.plan.segments]
        if len(idx) == 1:
            idx.append(self.n_states - 1)
        return sorted(set(idx))

    def segment_of(self, state: int) -> int:
        """Which goal (0-based) the robot is heading for at ``state``."""
        for g, a, b in self.plan.segments:
            if a <= state < b or (state == b and g == self.plan.segments[-1][0]):
                return g
        return 0

    def pose_corners(self, pose: Pose) -> NDArray[np.float64]:
        return module_corners(self.plan.robot, pose.x, pose.y, np.asarray(pose.q, dtype=float))

    def asked_poses(self) -> list[tuple[str, NDArray[np.float64]]]:
        """The start and goal poses from the scenario (label, corners), or from the plan if there is no scenario."""
        if self.problem is not None:
            out = [("start", self.pose_corners(self.problem.start))]
            many = len(self.problem.goals) > 1
            for i, g in enumerate(self.problem.goals):
                out.append((f"goal {i + 1}" if many else "goal", self.pose_corners(g)))
            return out
        wp = self.waypoint_states()
        out = []
        for k, s in enumerate(wp):
            label = "start" if k == 0 else (f"goal {k}" if len(wp) > 2 else "goal")
            out.append((label, self.corners[s]))
        return out

    def bounds(self, margin: float = 0.0) -> tuple[float, float, float, float]:
        """``(xmin, xmax, ymin, ymax)`` of the map, else of everything drawn."""
        if self.world is not None:
            xmin, xmax, ymin, ymax = 0.0, self.world.width, 0.0, self.world.height
        else:
            pts = [self.corners.reshape(-1, 2)] + [c.reshape(-1, 2) for _, c in self.asked_poses()]
            allp = np.concatenate(pts) if pts else np.zeros((0, 2))
            if not len(allp):
                return (-1.0, 1.0, -1.0, 1.0)
            side = self.plan.robot.side
            xmin, ymin = allp.min(axis=0) - side
            xmax, ymax = allp.max(axis=0) + side
        return (float(xmin - margin), float(xmax + margin), float(ymin - margin), float(ymax + margin))

    def title(self) -> str:
        """``name: status`` and, on a second line, cost, size (states, or a trajectory's samples and seconds) and planning time."""
        plan = self.plan
        head = f"{plan.scenario or 'plan'}: {plan.status.replace('_', ' ') or 'unknown'}"
        parts = []
        if plan.solved:
            c = plan.cost
            parts.append(f"module travel {c['module_travel']:.1f} cm")
            parts.append(f"paper g {c['paper_g']:.1f}")
            if plan.stats.get("planner") == "drina-trajectory":  # a trajectory's samples (drina.trajectory.playback)
                parts.append(f"{len(plan)} samples, {float(plan.stats.get('duration_s', 0.0)):.1f} s")
            else:
                parts.append(f"{len(plan)} states")
        elif plan.message:
            parts.append(plan.message)
        s = plan.stats
        if isinstance(s.get("time_s"), (int, float)):
            t = float(s["time_s"])
            parts.append(f"planned in {t:.2f} s" if t < 100 else f"planned in {t:.0f} s")
        if s.get("engine"):
            parts.append(f"engine {s['engine']}")
        return head + ("\n" + ", ".join(parts) if parts else "")


def make_scene(
    plan: Plan,
    problem: str | Path | Problem | None = None,
    *,
    plan_file: str | Path | None = None,
    warn: bool = True,
) -> Scene:
    """Find the plan's map (see :func:`find_problem`) and prepare everything to draw."""
    found, note = find_problem(plan, problem, plan_file=plan_file)
    if note and warn:
        warnings.warn(note, VizWarning, stacklevel=_caller_level())
    return Scene(plan, found, note)


def _caller_level() -> int:
    """The stack level of the first caller outside the drina package (for warnings)."""
    import sys

    root = str(Path(__file__).resolve().parents[1])
    frame, level = sys._getframe(1), 1
    while frame is not None and str(Path(frame.f_code.co_filename).resolve()).startswith(root):
        frame, level = frame.f_back, level + 1
    return level


def as_plan(plan: Plan | str | Path, *, max_memory_gb: float | None = None) -> tuple[Plan, Path | None]:
    """A Plan object, loading it if given a file path (and that path)."""
    if isinstance(plan, Plan):
        return plan, None
    return Plan.load(plan, max_memory_gb=max_memory_gb), Path(plan)


def ensure_parent(path: str | Path, *, inputs: Iterable[str | Path | None] = ()) -> Path:
    """The output path, refused if it cannot be written or is one of ``inputs`` (see :mod:`drina.io_safety`)."""
    from drina.io_safety import check_output

    return check_output(path, inputs=[i for i in inputs if i], field="")


def ensure_not_input(out: Path, scene: Scene) -> None:
    """Refuse an output that is one of the files the scene's map was read from."""
    if scene.problem is not None:
        ensure_parent(out, inputs=scene.problem.inputs or (scene.problem.source,))


def check_pixels(w_px: float, h_px: float, *, frames: float = 0, file: str | Path = "", field: str = "--width",
                 max_memory_gb: float | None = None) -> None:
    """Refuse a picture whose pixels (an RGBA canvas and its copies, plus ``frames`` stored 1-byte frames) pass the cap."""
    from drina.memory_budget import check
    from drina.memory_budget import max_memory_gb as checked

    check(float(w_px) * float(h_px) * (16.0 + frames), what=f"a picture of {w_px:.0f} x {h_px:.0f} pixels"
          + (f" and {frames:.0f} frames" if frames else ""), field=field, file=str(file), limit_gb=checked(max_memory_gb))


def suffix_of(path: Path, allowed: tuple[str, ...], what: str) -> str:
    ext = path.suffix.lower().lstrip(".")
    if ext not in allowed:
        raise InputError(f"cannot write a {what} as {ext or 'a file without suffix'!r}: use {', '.join(allowed)}",
                         file=str(path))
    return ext


def trajectory_scene(scene: Scene, fps: float, max_frames: int = 0) -> tuple[Scene, NDArray, float]:
    """The scene of the plan's trajectory (``drina export``'s) sampled ``fps`` times a second, the samples' times
    (s), and the samples per second kept: fewer when there would be more than ``max_frames`` (0: no limit).

    Played at the returned rate the motion runs in real time; a long motion
    gets fewer samples a second, not a faster clock.
    """
    from drina.trajectory.model import make_trajectory
    from drina.trajectory.playback import sample_plan

    if scene.problem is None:
        raise InputError(f"playing the trajectory needs the plan's map and limits: {scene.note.split('; drawing')[0]}"
                         "; give --scenario FILE_OR_NAME")
    if not scene.n_states:
        raise InputError(f"the plan is {scene.plan.status!r}: it has no trajectory to play")
    traj = make_trajectory(scene.plan, scene.problem, rate=fps)
    every = int(np.ceil(len(traj) / max_frames)) if max_frames > 0 and len(traj) > max_frames else 1
    plan, times = sample_plan(traj, scene.plan, every=every)
    return make_scene(plan, scene.problem), times, fps / every
