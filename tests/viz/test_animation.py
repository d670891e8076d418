"""``drina animate`` and Plan.animate: GIF (always) and MP4 (with the video extra)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image, ImageSequence

import drina
from drina.cli import main
from drina.plan import Plan
from drina.viz import animation
from drina.viz.animation import frame_states, render_frames, video_writer_available
from drina.viz.scene import MODULE_COLOURS, make_scene

from .conftest import synthetic_plan


def _module_centroid(frame: np.ndarray, hex_colour: str, alpha: float = 0.85, tol: float = 14.0) -> np.ndarray:
    want = alpha * np.array([int(hex_colour[i : i + 2], 16) for i in (1, 3, 5)]) + (1 - alpha) * 255
    ys, xs = np.nonzero(np.abs(frame.astype(float) - want).max(axis=-1) <= tol)
    assert len(xs) > 100, "the module is not drawn"
    return np.array([xs.mean(), ys.mean()])


def test_gif_has_one_frame_per_state_and_the_robot_moves(planned: Plan, tmp_path: Path) -> None:
    out = planned.animate(tmp_path / "run.gif", fps=20)
    img = Image.open(out)
    assert img.format == "GIF"
    frames = [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(img)]
    assert len(frames) == len(planned)
    assert img.info.get("loop") == 0
    # module 1 is drawn in every frame, and it is further right at the end (the plan drives +40 cm in x)
    first = _module_centroid(frames[0], MODULE_COLOURS[0])
    last = _module_centroid(frames[-1], MODULE_COLOURS[0])
    assert last[0] - first[0] > 50
    # the readout at the bottom changes from frame to frame
    h = frames[0].shape[0]
    assert not np.array_equal(frames[0][h - 40 :], frames[len(frames) // 2][h - 40 :])


def test_long_plans_are_subsampled_keeping_the_waypoints() -> None:
    scene = make_scene(synthetic_plan(1001, goals=3))
    states = frame_states(scene, 100)
    assert 100 <= len(states) <= 104
    assert states[0] == 0 and states[-1] == 1000
    assert set(scene.waypoint_states()) <= set(states.tolist())
    assert np.all(np.diff(states) > 0)
    assert len(frame_states(scene, 0)) == 1001  # 0: every state


def test_frames_keep_their_size_and_follow_the_states() -> None:
    scene = make_scene(synthetic_plan(40, goals=1))
    frames = list(render_frames(scene, np.array([0, 20, 39]), width_px=480))
    assert {f.shape for f in frames} == {frames[0].shape}
    assert frames[0].shape[1] == 480 and frames[0].shape[0] % 2 == 0
    xs = [_module_centroid(f, MODULE_COLOURS[0])[0] for f in frames]
    assert xs[0] < xs[1] < xs[2]


def test_gif_of_an_unsolved_plan_is_one_frame(tmp_path: Path) -> None:
    plan = drina.plan(drina.load_scenario("no-path"))
    out = plan.animate(tmp_path / "none.gif")
    assert Image.open(out).n_frames == 1


@pytest.mark.skipif(not video_writer_available(), reason="the video extra (imageio, imageio-ffmpeg) is not installed")
def test_mp4(tmp_path: Path) -> None:
    import imageio.v2 as imageio

    plan = synthetic_plan(30, goals=1)
    out = plan.animate(tmp_path / "run.mp4", fps=10, hold=0.0, width=480)
    head = out.read_bytes()[:12]
    assert head[4:8] == b"ftyp"
    reader = imageio.get_reader(out)
    try:
        n = reader.count_frames()
        first = reader.get_data(0)
    finally:
        reader.close()
    assert n == 30
    assert first.shape[1] == 480


def test_mp4_without_the_encoder_is_a_one_line_error(
    plan_file: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(animation, "video_writer_available", lambda: False)
    out = tmp_path / "run.mp4"
    assert main(["animate", str(plan_file), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pip install 'drina[video]'" in err
    assert not out.exists()


def test_cli_animate(plan_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "cli.gif"
    assert main(["animate", str(plan_file), "-o", str(out), "--max-frames", "10", "--width", "400"]) == 0
    assert "frames" in capsys.readouterr().out
    img = Image.open(out)
    assert img.size[0] == 400 and 10 <= img.n_frames <= 12
    assert main(["animate", str(plan_file), "-o", str(tmp_path / "x.avi")]) == 2
    assert "gif, mp4" in capsys.readouterr().err


@pytest.mark.parametrize("bad", [["--fps", "0"], ["--max-frames", "-1"], ["--width", "0"], ["--width", "1.5"]])
def test_cli_animate_bad_options(plan_file: Path, tmp_path: Path, bad: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["animate", str(plan_file), "-o", str(tmp_path / "x.gif"), *bad])
    assert exc.value.code == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert not (tmp_path / "x.gif").exists()


def test_gif_of_the_trajectory_plays_in_real_time(planned: Plan, open_space_problem, tmp_path: Path) -> None:  # noqa: ANN001
    from drina.trajectory.model import make_trajectory

    out = animation.animate_plan(planned, tmp_path / "t.gif", problem=open_space_problem, trajectory=True, fps=5,
                                 width=320)
    duration = make_trajectory(planned, open_space_problem).duration
    with Image.open(out) as im:
        frames = im.n_frames
        im.seek(1)
        delay = im.info["duration"]
    assert delay == 200  # 5 frames a second: one frame is 0.2 s of the motion
    assert frames == int(np.floor(duration * 5 + 1e-9)) + 1 + (duration * 5 % 1 > 1e-9)


def test_gif_keeps_the_frames_flat_colours_exact(planned: Plan, tmp_path: Path) -> None:
    """Each module keeps its own colour: a median cut alone had merged modules 1 and 3 into one colour."""
    out = planned.animate(tmp_path / "a.gif", max_frames=4)
    scene = make_scene(planned, None)
    first = next(iter(render_frames(scene, frame_states(scene, 4)[:1])))
    with Image.open(out) as im:
        gif = np.asarray(im.convert("RGB"))
    assert gif.shape == first.shape
    common = sorted(Image.fromarray(first).getcolors(1 << 24), reverse=True)[:animation.FREQUENT_COLOURS]
    flat = [rgb for count, rgb in common if count >= 50]
    assert len(flat) >= 6
    for rgb in flat:
        here = np.all(first == rgb, axis=-1)
        assert np.all(gif[here] == rgb), rgb  # every pixel of that colour stays exactly that colour
    assert np.mean(np.all(gif == first, axis=-1)) > 0.95
