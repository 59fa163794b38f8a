"""Formation planners that fail on purpose, for the sweep tests (no tests in this module).

The worker processes import them by ``module:Class`` name: spawned workers inherit the
parent's ``sys.path``, which pytest has given this directory.
"""

from __future__ import annotations

import os
from typing import ClassVar

import numpy as np

from planners._base import PlannerBase
from sass_bt.planning.api import FormationPlan, FormationRequest, Parameter


class ExplodingFormation(PlannerBase):
    """Raises at the first formation request: the trial must be recorded as an error."""

    ID: ClassVar[str] = "exploding"
    KIND: ClassVar[str] = "formation"
    PARAMETERS: ClassVar[tuple[Parameter, ...]] = ()

    def plan(self, request: FormationRequest, *, rng: np.random.Generator) -> FormationPlan:
        raise RuntimeError("formation planner exploded on purpose")


class CrashingFormation(PlannerBase):
    """Kills its worker process outright, as a segfault would."""

    ID: ClassVar[str] = "crashing"
    KIND: ClassVar[str] = "formation"
    PARAMETERS: ClassVar[tuple[Parameter, ...]] = ()

    def plan(self, request: FormationRequest, *, rng: np.random.Generator) -> FormationPlan:
        os._exit(7)
