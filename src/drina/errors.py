"""Errors that drina reports to its users."""

from __future__ import annotations


class DrinaError(Exception):
    """Base class of every error drina raises on purpose."""


class InputError(DrinaError, ValueError):
    """Invalid user input: names the file, the field and the problem.

    ``str(err)`` is the one-line message that ``drina plan`` prints before it
    exits with code 2, formatted as ``FILE: FIELD: PROBLEM``.
    """

    def __init__(self, problem: str, *, field: str = "", file: str = "") -> None:
        self.problem = problem
        self.field = field
        self.file = file
        super().__init__(self.message)

    @property
    def message(self) -> str:
        parts = [p for p in (self.file, self.field, self.problem) if p]
        return ": ".join(parts)

    def __str__(self) -> str:  # keep the message current if file/field are set later
        return self.message

    def located(self, *, file: str | None = None, field: str | None = None) -> InputError:
        """Return this error with a file (and a field, if it had none) filled in."""
        if file is not None and not self.file:
            self.file = file
        if field is not None and not self.field:
            self.field = field
        return self


class MapWarning(UserWarning):
    """A map that drina reads, but perhaps not as its author meant (a size that differs from its image's, ...)."""
