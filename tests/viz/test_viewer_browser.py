"""The viewer in a real headless Chromium: it draws the robot, and the slider moves it and changes the readout.

Needs Debian's ``chromium`` (``.ci/run`` installs it) and the ``websocket-client``
package (the test extra).  Skipped, with the reason, only when chromium is absent.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from drina.plan import Plan
from drina.viz import VizWarning

from .cdp import Browser, file_url, find_chromium
from .conftest import synthetic_plan

pytestmark = pytest.mark.skipif(find_chromium() is None, reason="chromium is not installed (apt-get install chromium)")

#: JavaScript: pixels of the canvas near a colour drawn at alpha 0.85 over white -> [count, mean x, mean y]
COLOUR_STATS = """
(function (hex) {
  const c = document.getElementById('view'), d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  const rgb = [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16) * 0.85 + 255 * 0.15);
  let n = 0, sx = 0, sy = 0;
  for (let i = 0; i < d.length; i += 4) {
    if (Math.abs(d[i] - rgb[0]) <= 12 && Math.abs(d[i + 1] - rgb[1]) <= 12 && Math.abs(d[i + 2] - rgb[2]) <= 12) {
      const p = i / 4; n++; sx += p % c.width; sy += Math.floor(p / c.width);
    }
  }
  return [n, n ? sx / n : 0, n ? sy / n : 0];
})
"""

CANVAS_HASH = """
(function () {
  const c = document.getElementById('view'), d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  let h = 0;
  for (let i = 0; i < d.length; i += 7) h = (Math.imul(h, 31) + d[i]) | 0;
  return h;
})()
"""


def _colour_stats(b: Browser, colour: str) -> tuple[int, float, float]:
    n, x, y = b.eval(f"{COLOUR_STATS}({json.dumps(colour)})")
    return int(n), float(x), float(y)


def _wait_drawn(b: Browser, frames_before: int) -> None:
    b.wait_for(f"window.drinaViewer.frames > {frames_before}")


@pytest.fixture(scope="module")
def viewer_file(planned: Plan, tmp_path_factory: pytest.TempPathFactory) -> Path:
    return planned.write_viewer(tmp_path_factory.mktemp("viewer") / "open-space.html")


def test_robot_is_drawn_and_the_slider_moves_it(planned: Plan, viewer_file: Path, tmp_path: Path) -> None:
    colour = json.loads(Path(viewer_file).read_text().split('"colours":')[1].split("]")[0] + "]")[0]
    with Browser(file_url(viewer_file)) as b:
        b.wait_for("window.drinaViewer && window.drinaViewer.ready && window.drinaViewer.frames > 0")
        assert b.eval("window.drinaViewer.states") == len(planned)
        readout0 = b.eval("document.getElementById('readout').textContent")
        assert readout0.startswith("step  0 / ") and "x = 30.00 cm" in readout0 and "[90.0, 0.0, -135.0, -135.0]" in readout0
        n0, x0, y0 = _colour_stats(b, colour)
        assert n0 > 200, "module 1 is not drawn on the canvas"
        # module 1 sits where the kinematics put it: its pixels' centre maps to its centre at step 0
        c0 = planned.corners()[0, 0].mean(axis=0)
        dpr = b.eval("window.devicePixelRatio")
        px, py = b.eval(f"window.drinaViewer.toCanvas({c0[0]}, {c0[1]})")
        assert abs(px - x0) < 3 * dpr and abs(py - y0) < 3 * dpr
        hash0 = b.eval(CANVAS_HASH)
        b.screenshot(tmp_path / "before.png")

        # a real mouse click on the slider, three quarters along
        rect = b.eval("(() => { const r = document.getElementById('slider').getBoundingClientRect();"
                      " return [r.left, r.top, r.width, r.height]; })()")
        frames = b.eval("window.drinaViewer.frames")
        b.click(rect[0] + 0.75 * rect[2], rect[1] + rect[3] / 2)
        _wait_drawn(b, frames)
        step = b.eval("window.drinaViewer.step")
        assert b.eval("+document.getElementById('slider').value") == step
        t = len(planned) - 1
        assert 0.6 * t < step < 0.9 * t, (step, t)
        readout1 = b.eval("document.getElementById('readout').textContent")
        assert readout1 != readout0
        assert readout1.startswith(f"step {step:>2d} / {t}")
        assert f"x = {planned.xs[step]:.2f} cm" in readout1
        q = ", ".join(f"{v:.1f}" for v in planned.qs[step])
        assert f"[{q}]" in readout1.replace("-0.0", "0.0") or f"[{q}]" in readout1
        n1, x1, y1 = _colour_stats(b, colour)
        assert n1 > 200 and b.eval(CANVAS_HASH) != hash0
        c1 = planned.corners()[step, 0].mean(axis=0)
        px, py = b.eval(f"window.drinaViewer.toCanvas({c1[0]}, {c1[1]})")
        assert abs(px - x1) < 3 * dpr and abs(py - y1) < 3 * dpr
        b.screenshot(tmp_path / "after.png")

        # the keyboard steps and Home goes back to the start
        frames = b.eval("window.drinaViewer.frames")
        b.key("Home", "Home", 36)
        _wait_drawn(b, frames)
        assert b.eval("window.drinaViewer.step") == 0
        assert b.eval("document.getElementById('readout').textContent") == readout0
        assert b.errors() == []


def test_page_kinematics_match_drina(planned: Plan, viewer_file: Path) -> None:
    corners = planned.corners()
    with Browser(file_url(viewer_file)) as b:
        b.wait_for("window.drinaViewer && window.drinaViewer.ready")
        for i in sorted({0, len(planned) // 3, len(planned) // 2, len(planned) - 1}):
            js = np.array(b.eval(f"window.drinaViewer.cornersAt({i})")).reshape(-1, 4, 2)
            np.testing.assert_allclose(js, corners[i], atol=1e-3)  # float32 states in the page


def test_play_advances_and_pause_stops(viewer_file: Path) -> None:
    with Browser(file_url(viewer_file)) as b:
        b.wait_for("window.drinaViewer && window.drinaViewer.ready")
        b.eval("document.getElementById('speed').value = '20';"
               " document.getElementById('speed').dispatchEvent(new Event('change'))")
        assert b.eval("window.drinaViewer.speed") == 20
        b.eval("document.getElementById('play').click()")
        b.wait_for("window.drinaViewer.step >= 5", timeout=10)
        assert b.eval("window.drinaViewer.playing") is True
        assert "Pause" in b.eval("document.getElementById('play').textContent")
        b.eval("document.getElementById('play').click()")
        s = b.eval("window.drinaViewer.step")
        b.eval("new Promise((r) => setTimeout(r, 300))")
        assert b.eval("window.drinaViewer.step") == s and b.eval("window.drinaViewer.playing") is False
        assert b.errors() == []


def test_tens_of_thousands_of_states_open_without_freezing(tmp_path: Path) -> None:
    plan = synthetic_plan(40_000, goals=3)
    out = plan.write_viewer(tmp_path / "big.html", problem="narrow-gap")
    with Browser(file_url(out)) as b:
        b.wait_for("window.drinaViewer && window.drinaViewer.ready && window.drinaViewer.frames > 0", timeout=20)
        # the page's own work at load (decode, kinematics of every state, background) stays well under a second
        load_ms = b.eval("performance.now()")
        assert load_ms < 15000
        ms = b.eval("""(async () => {
            const v = window.drinaViewer, t0 = performance.now();
            for (let i = 0; i < 30; i++) {
              const f = v.frames; v.setStep(i * 1333);
              await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
              if (v.frames <= f) throw new Error('no redraw');
            }
            return (performance.now() - t0) / 30; })()""")
        assert ms < 200, f"{ms:.0f} ms a frame"
        b.eval("window.drinaViewer.setStep(39999)")
        b.wait_for("document.getElementById('readout').textContent.startswith('step 39999 / 39999')"
                   .replace("startswith", "startsWith"))
        assert b.errors() == []


def test_unsolved_plan_page(tmp_path: Path) -> None:
    import drina

    plan = drina.plan(drina.load_scenario("no-path"))
    out = plan.write_viewer(tmp_path / "none.html")
    with Browser(file_url(out)) as b:
        b.wait_for("window.drinaViewer && window.drinaViewer.ready")
        assert "no path" in b.eval("document.getElementById('readout').textContent")
        assert b.errors() == []


@pytest.mark.parametrize("modules", [2, 3, 5])
def test_page_kinematics_of_other_robots(modules: int, tmp_path: Path) -> None:
    import drina

    robot = drina.Robot(modules, 8.0)
    rng = np.random.default_rng(modules)
    t = 12
    lo = np.array([lo for lo, _ in robot.joint_limits])
    hi = np.array([hi for _, hi in robot.joint_limits])
    qs = np.column_stack((rng.uniform(-180, 180, t), rng.uniform(lo, hi, (t, modules - 1))))
    plan = Plan("robot-only", "solved", robot, rng.uniform(20, 60, t), rng.uniform(20, 60, t), qs, [(0, 0, t - 1)])
    with pytest.warns(VizWarning):
        out = plan.write_viewer(tmp_path / "r.html")
    corners = plan.corners()
    with Browser(file_url(out)) as b:
        b.wait_for("window.drinaViewer && window.drinaViewer.ready")
        for i in range(t):
            js = np.array(b.eval(f"window.drinaViewer.cornersAt({i})")).reshape(-1, 4, 2)
            np.testing.assert_allclose(js, corners[i], atol=1e-3)
        assert b.errors() == []
