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


def closest(name: str, known: Iterable[str]) -> str | None:
    """The known name most like ``name``, if one is close enough to be a typo of it.

    The one did-you-mean of the package: every message that suggests a name asks this.
    """
    close = difflib.get_close_matches(name, sorted(set(known)), n=1, cutoff=0.6)
    return close[0] if close else None


def did_you_mean(name: str, known: Iterable[str]) -> str:
    """Return ``"did you mean 'x'? known: …"`` or a list of the known names."""
    known = sorted(set(known))
    close = closest(name, known)
    if close is not None:
        return f"did you mean '{close}'? known: {', '.join(known)}"
    return f"known: {', '.join(known)}"
