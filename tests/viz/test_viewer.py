"""``drina view`` and Plan.write_viewer: the HTML file itself (the browser test is in test_viewer_browser.py)."""

from __future__ import annotations

import base64
import json
import re
import time
from pathlib import Path

import numpy as np
import pytest

from drina.cli import main
from drina.plan import Plan

from .conftest import synthetic_plan


def page_data(html: str) -> dict:
    m = re.search(r'<script id="plan-data" type="application/json">(.*?)</script>', html, re.S)
    assert m, "no plan data in the page"
    return json.loads(m.group(1))


def floats(b64: str) -> np.ndarray:
    return np.frombuffer(base64.b64decode(b64), dtype="<f4")


def test_page_is_self_contained_and_holds_the_states(planned: Plan, tmp_path: Path) -> None:
    out = planned.write_viewer(tmp_path / "v.html")
    html = out.read_text()
    assert html.startswith("<!DOCTYPE html>")
    # nothing is loaded from anywhere: no external scripts, styles, images or fonts
    assert not re.search(r"""<(script|link|img|iframe)[^>]+(src|href)=""", html)
    assert "http://" not in html and "https://" not in html and "@import" not in html
    d = page_data(html)
    n = planned.robot.modules
    xyq = floats(d["states"]["xyq"]).reshape(-1, n + 2)
    assert d["states"]["count"] == len(planned) == len(xyq)
    np.testing.assert_allclose(xyq[:, 0], planned.xs, atol=1e-4)
    np.testing.assert_allclose(xyq[:, 2:], planned.qs, atol=1e-4)
    travel = floats(d["states"]["travel"])
    assert travel[-1] == pytest.approx(planned.cost["module_travel"], rel=1e-5)
    assert d["map"]["width"] == 120 and len(d["map"]["obstacles"]) == 1
    assert d["robot"]["kinds"] == ["adjacent", "adjacent", "diagonal", "adjacent"]
    assert [p["label"] for p in d["poses"]] == ["start", "goal"]


def test_big_plans_stay_compact(tmp_path: Path) -> None:
    plan = synthetic_plan(50_000, goals=3)
    t0 = time.perf_counter()
    out = plan.write_viewer(tmp_path / "big.html")
    assert time.perf_counter() - t0 < 10
    size = out.stat().st_size
    # 50,000 states x (6 + 2) float32 = 1.6 MB, base64 2.13 MB, plus the map and the page
    assert size < 2.5e6, size


def test_page_text_cannot_break_out_of_its_script(planned: Plan, tmp_path: Path) -> None:
    d = planned.to_dict()
    d["scenario"] = "</script><script>alert(1)</script>"
    d["message"] = "<b>"
    out = Plan.from_dict(d).write_viewer(tmp_path / "x.html", problem="open-space")
    html = out.read_text()
    assert "<script>alert(1)" not in html
    assert page_data(html)["title"].startswith("</script>")


def test_cli_view(plan_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "cli.html"
    assert main(["view", str(plan_file), "-o", str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    assert page_data(out.read_text())["states"]["count"] > 1
    assert main(["view", str(plan_file), "-o", str(tmp_path / "v.txt")]) == 2
    assert "html" in capsys.readouterr().err


def test_trajectory_page_holds_each_states_time(planned: Plan, open_space_problem, tmp_path: Path) -> None:  # noqa: ANN001
    from drina.trajectory.model import make_trajectory

    out = planned.write_viewer(tmp_path / "t.html", problem=open_space_problem, trajectory=True)
    html = out.read_text()
    data = page_data(html)
    times = np.array(data["times"])
    assert len(times) == data["states"]["count"] > len(planned) / 2
    assert times[0] == 0 and np.all(np.diff(times) > 0)
    assert times[-1] == pytest.approx(make_trajectory(planned, open_space_problem).duration, abs=1e-4)
    assert np.diff(times)[:-1] == pytest.approx(0.05, abs=1e-4)  # 20 samples a second
    assert "x real time" in html  # the speed menu is a multiple of real time
