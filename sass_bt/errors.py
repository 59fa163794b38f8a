"""One exception family whose message names the file, the place and the fix."""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class SassError(Exception):
    """An error a user can act on: ``file:line: place: problem (fix)``."""

    def __init__(
        self,
        problem: str,
        *,
        file: str | None = None,
        line: int | None = None,
        place: str | None = None,
        fix: str | None = None,
    ) -> None:
        self.problem = problem
        self.file = file
        self.line = line
        self.place = place
        self.fix = fix
        super().__init__(str(self))

    def __str__(self) -> str:
        where = ""
        if self.file:
            where = self.file if self.line is None else f"{self.file}:{self.line}"
            where += ": "
        if self.place:
            where += f"{self.place}: "
        text = f"{where}{self.problem}"
        if self.fix:
            text += f" ({self.fix})"
        return text


class ScenarioError(SassError):
    """A scenario file that cannot be run."""


class TreeError(SassError):
    """A tree file that cannot be built."""


class PlannerError(SassError):
    """An unknown planner, or a planner parameter that does not fit."""


def did_you_mean(name: str, known: Iterable[str]) -> str:
    """Return ``"did you mean 'x'?"`` or a list of the known names."""
    known = sorted(set(known))
    close = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
    if close:
        return f"did you mean '{close[0]}'? known: {', '.join(known)}"
    return f"known: {', '.join(known)}"
