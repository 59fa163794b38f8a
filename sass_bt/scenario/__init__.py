"""Scenario files: the schema every field is checked against, loading and layouts."""

from .schema import (
    DEFAULT_PLANNERS,
    PROJECT_ROOT,
    Charger,
    CommSettings,
    EnergyCosts,
    Failure,
    NegotiationSettings,
    Scenario,
    TaskSpec,
    build_scenario,
    load_scenario,
    resolve_path,
)

__all__ = [
    "DEFAULT_PLANNERS",
    "PROJECT_ROOT",
    "Charger",
    "CommSettings",
    "EnergyCosts",
    "Failure",
    "NegotiationSettings",
    "Scenario",
    "TaskSpec",
    "build_scenario",
    "load_scenario",
    "resolve_path",
]
