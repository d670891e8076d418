"""Progress of a running search on a terminal (stderr), silent elsewhere.

``drina plan`` hands a :class:`TerminalProgress` on stderr to the planner.  It
draws one status line, redrawn in place (carriage return, no other control
codes), only when the stream is a terminal and only once the mission has run
for ``delay`` seconds (1 s): quick plans print nothing, and nothing ever goes
into a file or a pipe.  ``--quiet`` does not create it at all.  The line reads::

    goal 1  preparing: distance field of module 2 of 4, 4.0 M cells  3.1 s
    goal 1  searching  12,345 expansions  2,461/s  best h 37.5  5.0 s
    goal 1  improving  80,112 expansions  2,380/s  best cost 412.7  20.0 s

Before it, when loading the compiled engine takes more than 3 s (compiling
on the first run after installing), :func:`compiling_notice` says so in one
line.  The status line names the phase: preparing (the engine's fields for the map and the goal,
with the step and its cells), searching, or improving (the anytime mode,
after a first path, with the best path's cost).  Expansions are counted over
the whole mission (engines report them per goal), ``best h`` is the smallest
heuristic value the search has reached so far (how far, in cost, the closest
state is from the goal), and the time is the mission's wall-clock time
(reading the map included).
"""

from __future__ import annotations

import io
import math
import os
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO

from drina.search.base import Progress


def _is_tty(stream: TextIO) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):  # no isatty, or a closed stream
        return False


class TerminalProgress:
    """A progress callback that redraws one status line, only on a TTY and after ``delay`` s."""

    def __init__(self, stream: TextIO, delay: float = 1.0, width: int | None = None) -> None:
        self.stream = stream
        self.delay = delay
        self.enabled = _is_tty(stream)
        self._width = width
        self._drawn = 0  # characters on the line now
        self._segment = 0
        self._done_before = 0  # expansions of the goals already reached
        self._last_in_segment = 0

    def _columns(self) -> int:
        if self._width is not None:
            return self._width
        try:
            columns = os.get_terminal_size(self.stream.fileno()).columns
        except (AttributeError, ValueError, OSError, io.UnsupportedOperation):
            return 80
        return columns if columns > 0 else 80  # a terminal that does not know its size says 0

    def line(self, p: Progress) -> str:
        """The status text for ``p`` (without the carriage return)."""
        if p.phase == "preparing":  # no expansions yet: the counts are left as they are
            return f"goal {p.segment + 1}  preparing: {p.detail}  {p.elapsed:.1f} s"
        if p.segment != self._segment:
            self._done_before += self._last_in_segment
            self._segment = p.segment
        self._last_in_segment = p.expansions
        total = self._done_before + p.expansions
        rate = total / p.elapsed if p.elapsed > 0 else 0.0
        if p.phase == "improving":
            return f"goal {p.segment + 1}  improving  {total:,} expansions  {rate:,.0f}/s  {p.detail}  {p.elapsed:.1f} s"
        best = f"{p.best_h:.1f}" if math.isfinite(p.best_h) else "-"
        return f"goal {p.segment + 1}  searching  {total:,} expansions  {rate:,.0f}/s  best h {best}  {p.elapsed:.1f} s"

    def __call__(self, p: Progress) -> None:
        if not self.enabled:
            return
        text = self.line(p)
        if p.elapsed < self.delay:
            return
        text = text[: max(self._columns() - 1, 10)]  # never wrap onto a second line
        pad = " " * max(self._drawn - len(text), 0)
        try:
            self.stream.write("\r" + text + pad)
            self.stream.flush()
        except (OSError, ValueError):  # the terminal went away: stop drawing
            self.enabled = False
            return
        self._drawn = len(text)

    def close(self) -> None:
        """Erase the status line (if one was drawn), leaving the cursor at the start of the line."""
        if self._drawn:
            try:
                self.stream.write("\r" + " " * self._drawn + "\r")
                self.stream.flush()
            except (OSError, ValueError):
                pass
            self._drawn = 0

    def __enter__(self) -> TerminalProgress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def terminal_progress(stream: TextIO) -> TerminalProgress:
    """The progress display ``drina plan`` uses (see the module's doc)."""
    return TerminalProgress(stream)


#: What :func:`compiling_notice` says when loading the compiled engine takes a while.
COMPILING = "compiling the fast engine (the first run after installing: about 2.5 min; cached afterwards) ..."


@contextmanager
def compiling_notice(stream: TextIO, after: float = 3.0) -> Iterator[None]:
    """Say, on a terminal only, that the engine is compiling when what runs inside takes more than ``after`` s.

    Loading the compiled kernels from numba's cache takes about a second;
    compiling them (once, after installing) minutes, before any time limit
    starts: this is the progress line's first phase.
    """
    if not _is_tty(stream):
        yield
        return
    said = threading.Event()

    def say() -> None:
        try:
            stream.write(f"drina: {COMPILING}\n")
            stream.flush()
        except (OSError, ValueError):
            return
        said.set()

    timer = threading.Timer(after, say)
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
