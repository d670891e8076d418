"""The progress line of ``drina plan``: on a terminal after a second, never in pipes or files, silenced by --quiet."""

from __future__ import annotations

import io
import os
import pty
import select
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from drina.progress import COMPILING, TerminalProgress, compiling_notice, terminal_progress
from drina.search.base import Progress


class FakeTTY(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_the_line_names_the_phase_with_its_figures() -> None:
    p = TerminalProgress(FakeTTY(), width=200)
    assert p.line(Progress(0, 0, float("inf"), 3.14, 0, phase="preparing",
                           detail="distance field of module 2 of 4, 4.0 M cells")) == \
        "goal 1  preparing: distance field of module 2 of 4, 4.0 M cells  3.1 s"
    assert p.line(Progress(1000, 9000, 12.0, 2.0)).startswith("goal 1  searching  1,000 expansions  500/s  best h 12.0")
    improving = p.line(Progress(4000, 30000, 0.0, 4.0, phase="improving", detail="best cost 412.7"))
    assert improving == "goal 1  improving  4,000 expansions  1,000/s  best cost 412.7  4.0 s"
    p.line(Progress(0, 0, float("inf"), 5.0, 1, phase="preparing", detail="x"))  # leaves the counts alone
    assert "6,000 expansions" in p.line(Progress(2000, 100, 1.0, 6.0, 1))


def test_a_long_warm_up_is_named_on_a_terminal_only() -> None:
    tty, pipe = FakeTTY(), io.StringIO()
    for stream in (tty, pipe):
        with compiling_notice(stream, after=0.01):
            time.sleep(0.2)
    assert tty.getvalue() == f"drina: {COMPILING}\n" and pipe.getvalue() == ""
    quick = FakeTTY()
    with compiling_notice(quick, after=5.0):
        pass
    time.sleep(0.05)
    assert quick.getvalue() == ""


def test_nothing_before_the_delay_then_one_line_redrawn_in_place() -> None:
    s = FakeTTY()
    p = TerminalProgress(s, width=120)
    p(Progress(100, 900, 42.0, 0.5))
    assert s.getvalue() == ""
    p(Progress(2500, 20000, 37.25, 1.25))
    out = s.getvalue()
    assert out.startswith("\r") and "\n" not in out
    assert "2,500 expansions" in out and "2,000/s" in out and "best h 37.2" in out and "1.2 s" in out
    p(Progress(5000, 40000, float("inf"), 2.5))
    last = s.getvalue().split("\r")[-1]
    assert "5,000 expansions" in last and "best h -" in last
    p.close()
    tail = s.getvalue().split("\r")
    assert tail[-1] == "" and tail[-2].strip() == ""  # the line is blanked and the cursor is back at column 0


def test_a_shorter_line_blanks_what_the_longer_one_left() -> None:
    s = FakeTTY()
    p = TerminalProgress(s, width=200)
    p(Progress(123456789, 0, 1e6, 1.5))
    long_len = len(s.getvalue()) - 1
    p(Progress(1, 0, 1.0, 1e9))  # a shorter text
    last = s.getvalue().split("\r")[-1]
    assert len(last) >= long_len


def test_expansions_add_up_over_the_goals_of_a_mission() -> None:
    s = FakeTTY()
    p = TerminalProgress(s, width=200)
    p(Progress(1000, 0, 5.0, 1.0, segment=0))
    p(Progress(300, 0, 4.0, 2.0, segment=1))
    last = s.getvalue().split("\r")[-1]
    assert "goal 2" in last and "1,300 expansions" in last and "650/s" in last


def test_never_wider_than_the_terminal() -> None:
    s = FakeTTY()
    p = TerminalProgress(s, width=30)
    p(Progress(10**9, 0, 12345.6, 3.0))
    assert len(s.getvalue().split("\r")[-1]) <= 29


def test_silent_when_not_a_terminal() -> None:
    for stream in (io.StringIO(), open(os.devnull, "w")):  # noqa: SIM115 - closed below
        p = terminal_progress(stream)
        assert not p.enabled
        p(Progress(10, 10, 1.0, 5.0))
        p.close()
        if isinstance(stream, io.StringIO):
            assert stream.getvalue() == ""
        stream.close()
    closed = open(os.devnull, "w")  # noqa: SIM115
    closed.close()
    assert not TerminalProgress(closed).enabled  # isatty() of a closed file raises: not a terminal


# -- drina plan end to end, in a pseudo-terminal ------------------------------------------
# A test engine that searches for 1.6 s (reporting progress like a real engine) and then gives up,
# so that the test does not depend on how fast the real engines are.
RUNNER = textwrap.dedent(
    """
    import sys, time
    import numpy as np
    import drina
    from drina.cli import main
    from drina.search.base import NO_PATH, Progress, SegmentResult

    class Slow:
        name = "slow-test"
        def __init__(self, **options):
            pass
        def search(self, checker, lattice, start, goal, budget, segment=0):
            k = 0
            while time.perf_counter() - budget.started < 1.6:
                k += 50
                if budget.on_progress is not None:
                    budget.on_progress(Progress(k, 8 * k, 10.0 - k / 1000, time.perf_counter() - budget.started, segment))
                time.sleep(0.1)
            return SegmentResult(NO_PATH, np.zeros((0, len(start)), dtype=np.int64), k, 8 * k, "test engine gives up")

    drina.register_engine("slow-test", Slow)
    sys.exit(main(sys.argv[1:]))
    """
)


def _run(args: list[str], *, stderr_tty: bool, tmp: Path) -> tuple[int, str, str]:
    """Run the runner with stderr on a pseudo-terminal (or a pipe); stdout always a pipe."""
    cmd = [sys.executable, "-c", RUNNER, *args]
    if not stderr_tty:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=60, cwd=tmp)
        return r.returncode, r.stdout, r.stderr
    master, slave = pty.openpty()
    proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=slave, cwd=tmp)
    os.close(slave)
    chunks = []
    end = time.monotonic() + 60
    while time.monotonic() < end:
        r, _, _ = select.select([master], [], [], 0.2)
        if r:
            try:
                data = os.read(master, 4096)
            except OSError:  # EIO: the child closed the terminal
                break
            if not data:
                break
            chunks.append(data)
        elif proc.poll() is not None:
            break
    out = proc.stdout.read().decode() if proc.stdout else ""
    proc.wait(timeout=30)
    os.close(master)
    return proc.returncode, out, b"".join(chunks).decode(errors="replace")


@pytest.mark.skipif(sys.platform == "win32", reason="needs a POSIX pseudo-terminal")
def test_drina_plan_shows_progress_on_a_terminal_only(tmp_path: Path) -> None:
    args = ["plan", "open-space", "--engine", "slow-test", "-o", "p.json"]
    code, out, err = _run(args, stderr_tty=True, tmp=tmp_path)
    assert code == 1, err
    assert "expansions" in err and "/s" in err and "best h" in err and "goal 1" in err
    assert err.endswith("\r") or err.rstrip(" ").endswith("\r")  # the line was erased at the end
    assert "best h" not in out and "\r" not in out  # the summary on stdout (a pipe) has none of it
    assert "no_path" in out
    assert "\r" not in (tmp_path / "p.json").read_text() and "/s " not in (tmp_path / "p.json").read_text()

    code, out, err = _run(args, stderr_tty=False, tmp=tmp_path)
    assert code == 1
    assert err == "" and "expansions in" in out and "best h" not in out and "\r" not in out  # piped: none

    code, out, err = _run([*args, "--quiet"], stderr_tty=True, tmp=tmp_path)
    assert code == 1
    assert err == "" and out == ""
