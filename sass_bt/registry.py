"""The planner registry: Python entry points, one group per kind, resolved lazily by name.

Built-in planners are registered through the same entry points as a third party's
(``pyproject.toml``); ``module:Class`` names an unpublished planner directly.
"""

from __future__ import annotations

import dataclasses
import importlib
from importlib import metadata
from typing import Any

from .errors import PlannerError, did_you_mean
from .planning import KINDS, Parameter

GROUP = "sass_bt.planners.{kind}"


@dataclasses.dataclass(frozen=True)
class PlannerSpec:
    id: str
    kind: str
    target: str
    distribution: str | None


def _entry_points(kind: str) -> dict[str, PlannerSpec]:
    found: dict[str, PlannerSpec] = {}
    for ep in metadata.entry_points(group=GROUP.format(kind=kind)):
        dist = ep.dist.name if ep.dist is not None else None
        if ep.name in found and found[ep.name].target != ep.value:
            raise PlannerError(
                f"planner id '{ep.name}' ({kind}) is registered twice: by "
                f"{found[ep.name].distribution} ({found[ep.name].target}) and by {dist} "
                f"({ep.value})",
                fix="uninstall one of them or rename its entry point",
            )
        found[ep.name] = PlannerSpec(ep.name, kind, ep.value, dist)
    return found


def available(kind: str) -> dict[str, PlannerSpec]:
    """Every installed planner of ``kind`` by id."""
    if kind not in KINDS:
        raise PlannerError(f"unknown planner kind '{kind}'", fix=did_you_mean(kind, KINDS))
    return _entry_points(kind)


def resolve(kind: str, name: str) -> Any:
    """The planner class named ``name`` (an entry-point id or ``module:Class``)."""
    if ":" in name:
        module, _, attr = name.partition(":")
        try:
            cls = getattr(importlib.import_module(module), attr)
        except (ImportError, AttributeError) as exc:
            raise PlannerError(
                f"cannot import planner '{name}': {exc}", fix="check the module path and class name"
            ) from None
    else:
        specs = available(kind)
        if name not in specs:
            raise PlannerError(f"unknown {kind} planner '{name}'", fix=did_you_mean(name, specs))
        cls = resolve(kind, specs[name].target)
    if not hasattr(cls, "plan") or not hasattr(cls, "PARAMETERS"):
        raise PlannerError(f"'{name}' is not a {kind} planner (it needs PARAMETERS and plan())")
    return cls


def create(kind: str, name: str, params: dict[str, Any] | None = None) -> Any:
    """Instantiate a planner with checked parameters."""
    cls = resolve(kind, name)
    params = dict(params or {})
    declared: dict[str, Parameter] = {p.name: p for p in cls.PARAMETERS}
    for key, value in params.items():
        if key not in declared:
            raise PlannerError(
                f"{kind} planner '{name}' has no parameter '{key}'",
                fix=did_you_mean(key, declared) if declared else "it takes none",
            )
        want = declared[key].type
        ok = isinstance(value, want) and not (want in (int, float) and isinstance(value, bool))
        if want is float and isinstance(value, int) and not isinstance(value, bool):
            params[key] = float(value)
            ok = True
        if not ok:
            raise PlannerError(
                f"{kind} planner '{name}': parameter '{key}' must be {want.__name__}, got "
                f"{value!r}",
                fix=f"{key}: {declared[key].description}",
            )
    try:
        return cls(**params)
    except (TypeError, ValueError) as exc:
        raise PlannerError(f"{kind} planner '{name}': {exc}") from None
