"""Animations of a plan: the robot moving and reshaping step by step, as a GIF or an MP4.

Frames: a plan of ``T`` states gives ``T`` frames when ``T <= max_frames``.
A longer plan is subsampled: ``max_frames`` states evenly spaced from the first
to the last, plus every waypoint (start and each goal reached), so the robot is
shown at least at each goal; the readout always tells the true step number.
The defaults are at most 300 frames for a GIF (a few MB) and 1800 for an MP4.
``max_frames=0`` draws every state.  The frame rate defaults to one that plays
the animation in about 8 s, between 4 and 25 frames/s for a GIF (so at most
12 s) and between 4 and 30 for an MP4 (at most a minute); short plans thus play
slowly enough to follow each step.  The last frame is held for ``hold`` seconds.

MP4 needs the ``video`` extra (``pip install 'drina[video]'``: imageio and
imageio-ffmpeg, which bundles an ffmpeg binary).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from drina.errors import InputError
from drina.io_safety import atomic_path
from drina.plan import Plan
from drina.problem import Problem
from drina.viz import draw
from drina.viz.run_overlay import RunOverlay, run_overlay
from drina.viz.scene import (
    FREE_COLOUR,
    INFLATION_COLOUR,
    MODULE_COLOURS,
    OBSTACLE_COLOUR,
    Scene,
    as_plan,
    check_pixels,
    ensure_not_input,
    ensure_parent,
    make_scene,
    suffix_of,
    trajectory_scene,
)

ANIMATION_FORMATS = ("gif", "mp4")
DEFAULTS = {"gif": (300, 25.0), "mp4": (1800, 30.0)}


def frame_states(scene: Scene, max_frames: int) -> NDArray[np.int64]:
    """Which states become frames (see the module's doc)."""
    t = scene.n_states
    if t == 0:
        return np.zeros(1, dtype=np.int64)  # one frame: the map with the poses asked for
    if max_frames <= 0 or t <= max_frames:
        return np.arange(t, dtype=np.int64)
    even = np.round(np.linspace(0, t - 1, max(max_frames, 2))).astype(np.int64)
    return np.unique(np.concatenate((even, np.asarray(scene.waypoint_states(), dtype=np.int64))))


# a fixed layout (inches): room for the axis labels, a two-line title and the readout
_LEFT, _RIGHT, _TOP, _BOTTOM = 0.62, 0.18, 0.52, 0.78


def frame_layout(scene: Scene, width_px: int, dpi: float = 100.0) -> tuple[int, int, float, float]:
    """A frame's size in pixels (both even) and its axes' width and height in inches."""
    xmin, xmax, ymin, ymax = scene.bounds()
    aspect = (ymax - ymin) / max(xmax - xmin, 1e-9)
    w_in = width_px / dpi
    ax_w = w_in - _LEFT - _RIGHT
    ax_h = min(max(ax_w * aspect, 1.5), 3.0 * ax_w)
    if ax_h < ax_w * aspect:  # very tall maps: narrower axes
        ax_w = ax_h / aspect
    h_in = ax_h + _TOP + _BOTTOM
    # even pixel sizes (needed by the yuv420p video encoders)
    return int(round(w_in * dpi / 2) * 2), int(round(h_in * dpi / 2) * 2), ax_w, ax_h


class _Renderer:
    """Draws the static background once, then each frame by blitting only the moving artists."""

    def __init__(self, scene: Scene, width_px: int, dpi: float = 100.0, times: NDArray | None = None,
                 overlay: RunOverlay | None = None) -> None:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        self.scene = scene
        self.times = times  # seconds of each state, when the states are a trajectory's samples
        self.overlay = overlay  # what a drina simulate run knew when
        self.max_chars = max(int(width_px / 7.6), 20)  # of a readout line (9 pt monospace)
        w_px, h_px, ax_w, ax_h = frame_layout(scene, width_px, dpi)
        left, bottom = _LEFT, _BOTTOM
        w_in, h_in = w_px / dpi, h_px / dpi
        self.fig = Figure(figsize=(w_in, h_in), dpi=dpi)
        self.canvas = FigureCanvasAgg(self.fig)
        ax = self.fig.add_axes((left / w_in, bottom / h_in, ax_w / w_in, ax_h / h_in))
        self.ax = ax
        draw.frame_axes(ax, scene)
        if scene.world is not None:
            draw.draw_map(ax, scene.world)
        self.labels: list = []  # drawn on top of the moving traces in every frame
        for label, corners in scene.asked_poses():
            ax.add_collection(
                draw.robot_collection(corners, alpha=0.0, edge="#333333", lw=0.9, linestyle=(0, (3, 2)), fill=False,
                                      zorder=2.5)
            )
            self.labels.append(draw.label_pose(ax, corners, label, fontsize=7))
        if scene.n_states:
            # the whole way, faint, so that one sees where the robot is going
            draw.trace_lines(ax, scene.centres, lw=1.0, alpha=0.25, zorder=2.2, halo=False)
        if overlay is not None and scene.n_states:
            draw.replan_marks(ax, scene.centres[overlay.replans, 0] if overlay.replans else np.zeros((0, 2)))
        self.fig.suptitle(scene.title(), fontsize=9, y=1 - 0.06 / h_in, va="top")
        self.readout = self.fig.text(0.5, 0.08 / h_in, "", ha="center", va="bottom", fontsize=9, family="monospace",
                                     animated=True)
        self.canvas.draw()
        n = scene.plan.robot.modules
        start = scene.corners[0] if scene.n_states else np.zeros((n, 4, 2))
        self.robot = draw.robot_collection(start, alpha=0.85, edge="black", lw=0.9, zorder=6.0)
        self.robot.set_animated(True)
        ax.add_collection(self.robot)
        self.traces = draw.trace_lines(ax, scene.centres[:1] if scene.n_states else np.zeros((0, n, 2)), lw=1.4, zorder=5.0)
        self.surprises = draw.surprise_patches(ax, overlay) if overlay is not None else []
        for artist in [*self.traces, *self.labels, *self.surprises]:
            artist.set_animated(True)
        self.background = self.canvas.copy_from_bbox(self.fig.bbox)

    def frame(self, state: int) -> NDArray[np.uint8]:
        """The RGB pixels of the frame showing ``state``."""
        s = self.scene
        self.canvas.restore_region(self.background)
        if s.n_states:
            self.robot.set_verts(s.corners[state])
            for i, ln in enumerate(self.traces):
                ln.set_data(s.centres[: state + 1, i, 0], s.centres[: state + 1, i, 1])
                self.ax.draw_artist(ln)
            for lab in self.labels:
                self.ax.draw_artist(lab)
            if self.overlay is not None:
                draw.update_surprises(self.surprises, self.overlay, state)
                for patch in self.surprises:
                    self.ax.draw_artist(patch)
            self.ax.draw_artist(self.robot)
            goal = s.segment_of(state)
            goals = len(s.plan.segments)
            where = f"   to goal {goal + 1}/{goals}" if goals > 1 else ""
            when = f"step {state:>{len(str(s.n_states - 1))}d}/{s.n_states - 1}"
            times = self.times if self.times is not None else (self.overlay.times if self.overlay else None)
            if times is not None:
                when = f"t {times[state]:6.2f} s / {times[-1]:.2f} s"
            text = f"{when}   module travel {s.travel_so_far[state]:7.1f} cm   paper g {s.paper_g_so_far[state]:6.1f}{where}"
            if self.overlay is not None:
                replans = sum(1 for r in self.overlay.replans if r <= state)
                text = f"{when}   step {state}   replans {replans}{where}\n{self.overlay.last_event(state)[:self.max_chars]}"
            self.readout.set_text(text)
        else:
            for lab in self.labels:
                self.ax.draw_artist(lab)
            self.readout.set_text(f"{s.plan.status.replace('_', ' ')}: no states to show")
        self.fig.draw_artist(self.readout)
        self.canvas.blit(self.fig.bbox)
        buf = np.asarray(self.canvas.buffer_rgba())
        return np.ascontiguousarray(buf[..., :3])


def render_frames(scene: Scene, states: NDArray[np.int64], *, width_px: int = 800,
                  times: NDArray | None = None, overlay: RunOverlay | None = None) -> Iterator[NDArray[np.uint8]]:
    """RGB frames (``H x W x 3`` uint8), one per state index in ``states`` (``times``: the states' seconds;
    ``overlay``: what a simulated run knew when, :mod:`drina.viz.run_overlay`)."""
    r = _Renderer(scene, width_px, times=times, overlay=overlay)
    for s in states:
        yield r.frame(int(s))


#: Colours every GIF palette holds exactly: the modules', the map's, black and white, ...
EXACT_COLOURS = (*MODULE_COLOURS, OBSTACLE_COLOUR, INFLATION_COLOUR, FREE_COLOUR, "#000000")
#: ... and the first frame's most frequent colours (its flat areas: the modules as drawn, blended or not).
FREQUENT_COLOURS = 48


def _palette(img):  # noqa: ANN001, ANN202 - PIL images
    """A 256-colour palette image for ``img``: exact entries for the colours that matter, median cut for the rest.

    A median cut alone merges colours of similar hue: two modules drawn in
    different colours came out as one (modules 1 and 3 as RGB (30, 132, 142)).
    """
    from PIL import Image

    exact = [tuple(int(c[k:k + 2], 16) for k in (1, 3, 5)) for c in EXACT_COLOURS]
    counts = sorted(img.getcolors(maxcolors=1 << 24) or [], reverse=True)
    for _, rgb in counts[:FREQUENT_COLOURS]:
        if tuple(rgb[:3]) not in exact:
            exact.append(tuple(rgb[:3]))
    cut = img.quantize(colors=256 - len(exact), method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    colours = (cut.getpalette() or [])[: 3 * (256 - len(exact))]
    colours += [0] * (3 * (256 - len(exact)) - len(colours))
    pal = Image.new("P", (1, 1))
    pal.putpalette(colours + [v for rgb in exact for v in rgb])
    return pal


def _quantized(img, rgb: NDArray[np.uint8], palette):  # noqa: ANN001, ANN202 - PIL images
    """``img`` in ``palette``'s colours: Pillow's nearest colour, except that a colour the palette holds is its own.

    (Pillow looks colours up at reduced precision, so it may put a palette colour on a neighbouring entry.)
    """
    from PIL import Image

    out = img.quantize(palette=palette, dither=Image.Dither.NONE)
    pal = np.asarray(palette.getpalette()[:768], dtype=np.int64).reshape(-1, 3)
    keys = (pal[:, 0] << 16) | (pal[:, 1] << 8) | pal[:, 2]
    order = np.argsort(keys, kind="stable")
    sorted_keys = keys[order]
    px = rgb.astype(np.int64)
    packed = (px[..., 0] << 16) | (px[..., 1] << 8) | px[..., 2]
    pos = np.clip(np.searchsorted(sorted_keys, packed), 0, len(sorted_keys) - 1)
    hit = sorted_keys[pos] == packed
    idx = np.asarray(out).copy()
    idx[hit] = order[pos[hit]]
    fixed = Image.fromarray(idx.astype(np.uint8), mode="P")
    fixed.putpalette(palette.getpalette())
    return fixed


def _write_gif(frames: Iterator[NDArray[np.uint8]], out: Path, fps: float, hold: float) -> int:
    from PIL import Image

    # one palette for all frames (made from the first, which shows the map and the whole robot), so that
    # Pillow can store each later frame as the small rectangle that changed; the module and map colours are
    # in it exactly, so that no two modules share a colour
    images: list[Image.Image] = []
    palette: Image.Image | None = None
    for f in frames:
        img = Image.fromarray(f)
        if palette is None:
            palette = _palette(img)
        images.append(_quantized(img, f, palette))
    if not images:
        raise InputError("nothing to animate", file=str(out))
    ms = max(int(round(1000.0 / fps)), 20)  # GIF delays are in 10 ms units; browsers slow anything below 20 ms
    durations = [ms] * len(images)
    durations[-1] = max(ms, int(hold * 1000))
    images[0].save(out, format="GIF", save_all=True, append_images=images[1:], duration=durations, loop=0,
                   optimize=False, disposal=1)
    return len(images)


def video_writer_available() -> bool:
    """True if imageio and imageio-ffmpeg are installed (the ``video`` extra)."""
    try:
        import imageio.v2  # noqa: F401
        import imageio_ffmpeg  # noqa: F401
    except ImportError:
        return False
    return True


def _write_mp4(frames: Iterator[NDArray[np.uint8]], out: Path, fps: float, hold: float) -> int:
    if not video_writer_available():
        raise InputError("writing MP4 needs the video extra: pip install 'drina[video]' (imageio, imageio-ffmpeg)",
                         file=str(out))
    import imageio.v2 as imageio

    count = 0
    last = None
    with imageio.get_writer(out, format="FFMPEG", mode="I", fps=fps, codec="libx264", pixelformat="yuv420p",
                            quality=7, macro_block_size=2, ffmpeg_log_level="error") as w:
        for f in frames:
            w.append_data(f)
            last = f
            count += 1
        for _ in range(int(round(hold * fps))):
            if last is not None:
                w.append_data(last)
    return count


#: Frames per second of a trajectory played in real time, by default.
TRAJECTORY_FPS = {"gif": 10.0, "mp4": 25.0}


def animate_plan(
    plan: Plan | str | Path,
    path: str | Path,
    *,
    problem: str | Path | Problem | None = None,
    fps: float | None = None,
    max_frames: int | None = None,
    width: int = 800,
    hold: float = 1.0,
    on_frame: Callable[[int, int], None] | None = None,
    trajectory: bool = False,
    max_memory_gb: float | None = None,
) -> Path:
    """Write an animation of ``plan`` to ``path`` (``.gif``, or ``.mp4`` with the video extra).

    ``fps`` frames per second and ``max_frames`` (0 for every state) default per
    format (see the module's doc); ``width`` in pixels; ``hold`` seconds on the
    last frame; ``on_frame(done, total)`` is called after each frame.  With
    ``trajectory`` it plays the smoothed, timed trajectory of ``drina export``
    in real time instead (see :func:`drina.viz.scene.trajectory_scene`).
    """
    plan_obj, plan_file = as_plan(plan, max_memory_gb=max_memory_gb)
    out = ensure_parent(path, inputs=[plan_file])
    fmt = suffix_of(out, ANIMATION_FORMATS, "animation")
    if fmt == "mp4" and not video_writer_available():
        _write_mp4(iter(()), out, 1.0, 0.0)  # raises the one-line error
    default_frames, max_fps = DEFAULTS[fmt]
    scene = make_scene(plan_obj, problem, plan_file=plan_file)
    ensure_not_input(out, scene)
    times = None
    if trajectory:
        scene, times, fps = trajectory_scene(scene, fps or TRAJECTORY_FPS[fmt],
                                              default_frames if max_frames is None else max_frames)
        states = np.arange(scene.n_states, dtype=np.int64)
        overlay = None
    else:
        states = frame_states(scene, default_frames if max_frames is None else max_frames)
        overlay = run_overlay(scene.plan, scene.problem)
        if overlay is not None:  # every moment something was sensed or replanned is a frame
            moments = [st for st, _ in overlay.events if st < scene.n_states]
            states = np.unique(np.concatenate((states, np.asarray(moments, dtype=np.int64))))
    w_px, h_px, _, _ = frame_layout(scene, width)
    check_pixels(w_px, h_px, frames=len(states) if fmt == "gif" else 0, file=out, field="--width",
                 max_memory_gb=max_memory_gb)
    fps = float(fps if fps is not None else min(max_fps, max(4.0, len(states) / 8.0)))
    if not fps > 0:
        raise InputError(f"fps must be positive, got {fps}")

    def frames() -> Iterator[NDArray[np.uint8]]:
        for k, f in enumerate(render_frames(scene, states, width_px=width, times=times, overlay=overlay)):
            yield f
            if on_frame is not None:
                on_frame(k + 1, len(states))

    with atomic_path(out) as tmp:
        (_write_gif if fmt == "gif" else _write_mp4)(frames(), tmp, fps, hold)
    return out
