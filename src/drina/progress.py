"""Progress of a running search on a terminal (stderr), silent elsewhere."""

from __future__ import annotations

from typing import TextIO

from drina.search.base import Progress


class TerminalProgress:
    """A progress callback that redraws one status line, only on a TTY and after ``delay`` s."""

    def __init__(self, stream: TextIO, delay: float = 1.0) -> None:
        self.stream = stream
        self.delay = delay
        self.enabled = bool(getattr(stream, "isatty", lambda: False)())
        self._drawn = False

    def __call__(self, p: Progress) -> None:
        if not self.enabled or p.elapsed < self.delay:
            return
        rate = p.expansions / p.elapsed if p.elapsed > 0 else 0.0
        best = f"{p.best_h:.1f}" if p.best_h == p.best_h and p.best_h != float("inf") else "-"
        seg = f"goal {p.segment}  " if p.segment else ""
        self.stream.write(
            f"\r{seg}{p.expansions:,} expansions  {rate:,.0f}/s  best h {best}  {p.elapsed:.1f} s\x1b[K"
        )
        self.stream.flush()
        self._drawn = True

    def close(self) -> None:
        if self._drawn:
            self.stream.write("\r\x1b[K")
            self.stream.flush()
            self._drawn = False


def terminal_progress(stream: TextIO) -> TerminalProgress:
    return TerminalProgress(stream)
