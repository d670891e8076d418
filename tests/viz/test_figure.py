"""``drina plot`` and Plan.plot: PNG, SVG and PDF figures of a plan over its map."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import drina
from drina.cli import main
from drina.plan import Plan
from drina.viz import VizWarning
from drina.viz.figure import footprint_states
from drina.viz.scene import MODULE_COLOURS, OBSTACLE_COLOUR, make_scene

from .conftest import synthetic_plan


def _rgb(hex_colour: str) -> np.ndarray:
    return np.array([int(hex_colour[i : i + 2], 16) for i in (1, 3, 5)], dtype=float)


def colour_pixels(png: Path, hex_colour: str, alpha: float = 1.0, tol: float = 18.0) -> int:
    """How many pixels of the image have ``hex_colour`` drawn at ``alpha`` over white (within ``tol``)."""
    img = np.asarray(Image.open(png).convert("RGB"), dtype=float)
    want = alpha * _rgb(hex_colour) + (1 - alpha) * 255.0
    return int((np.abs(img - want).max(axis=-1) <= tol).sum())


def test_png_shows_map_modules_and_title(planned: Plan, tmp_path: Path) -> None:
    out = planned.plot(tmp_path / "fig.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    w, h = Image.open(out).size
    assert 800 < w < 1600 and 500 < h < 1600
    assert colour_pixels(out, OBSTACLE_COLOUR) > 20000  # the obstacle and the walls
    for colour in MODULE_COLOURS[:4]:  # each module at the start and the goal (drawn at alpha 0.6)
        assert colour_pixels(out, colour, alpha=0.6, tol=12) > 500, colour


def test_png_without_a_map_still_draws_the_robot(planned: Plan, tmp_path: Path) -> None:
    d = planned.to_dict()
    d["source"], d["scenario"] = "/nowhere.yaml", "nowhere"
    with pytest.warns(VizWarning):
        out = Plan.from_dict(d).plot(tmp_path / "robot.png")
    assert colour_pixels(out, OBSTACLE_COLOUR, tol=6) < 2000  # no obstacle, no wall (a map gives > 20,000)
    assert colour_pixels(out, MODULE_COLOURS[0], alpha=0.6, tol=12) > 500


def test_svg_and_pdf(planned: Plan, tmp_path: Path) -> None:
    svg = planned.plot(tmp_path / "fig.svg")
    text = svg.read_text()
    assert text.lstrip().startswith("<?xml") and "<svg" in text
    assert MODULE_COLOURS[0].lower() in text.lower()  # module 1's colour is in the drawing
    assert "open-space: solved" in text or "open-space" in text
    pdf = planned.plot(tmp_path / "fig.pdf")
    data = pdf.read_bytes()
    assert data[:5] == b"%PDF-" and b"%%EOF" in data[-64:]


def test_unknown_format_is_refused(planned: Plan, tmp_path: Path) -> None:
    with pytest.raises(drina.InputError, match="png, svg, pdf"):
        planned.plot(tmp_path / "fig.bmp")


def test_unsolved_plan_shows_the_poses_asked_for(tmp_path: Path) -> None:
    problem = drina.load_scenario("no-path")
    plan = drina.plan(problem)
    assert plan.status == "no_path" and len(plan) == 0
    out = plan.plot(tmp_path / "nopath.png")
    assert colour_pixels(out, OBSTACLE_COLOUR) > 1000
    assert colour_pixels(out, MODULE_COLOURS[0], alpha=0.35, tol=12) > 200


def test_footprints_between_waypoints() -> None:
    scene = make_scene(synthetic_plan(200, goals=2))
    steps = footprint_states(scene)
    wps = set(scene.waypoint_states())
    assert steps and not (set(steps) & wps)
    assert steps == sorted(steps)
    assert 5 <= len(steps) <= 40
    denser = footprint_states(scene, spacing=1.0)
    assert len(denser) > len(steps)


def test_cli_plot_formats_and_errors(plan_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for ext in ("png", "svg", "pdf"):
        out = tmp_path / f"cli.{ext}"
        assert main(["plot", str(plan_file), "-o", str(out)]) == 0
        assert out.stat().st_size > 1000
    assert "wrote" in capsys.readouterr().out
    # the default output name sits next to the plan file
    assert main(["plot", str(plan_file), "--scenario", "open-space", "-q"]) == 0
    assert (plan_file.parent / "open-space.png").is_file()
    assert capsys.readouterr().out == ""
    assert main(["plot", str(tmp_path / "missing.json"), "-o", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "missing.json" in err
    assert main(["plot", str(plan_file), "-o", str(tmp_path / "x.gif")]) == 2
    assert "png, svg, pdf" in capsys.readouterr().err


def test_cli_warns_when_no_map(planned: Plan, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    d = planned.to_dict()
    d["source"], d["scenario"] = "/nowhere.yaml", "nowhere"
    f = tmp_path / "lost.plan.json"
    Plan.from_dict(d).save(f)
    assert main(["plot", str(f), "-o", str(tmp_path / "lost.png")]) == 0
    err = capsys.readouterr().err
    assert err.startswith("drina: warning: no map found") and err.count("\n") == 1
    assert (tmp_path / "lost.png").is_file()
