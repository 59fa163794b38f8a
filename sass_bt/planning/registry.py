"""The planner registry: Python entry points, one group per kind, resolved lazily by name.

Built-in planners are registered through the same entry points as a third party's
(``pyproject.toml``, group ``sass_bt.planners.<kind>``); ``module:Class`` names an
unpublished planner directly, but only when the person running the program allowed that
module (``--allow-import MODULE``, the ``SASS_ALLOW_IMPORT`` environment variable, or
:func:`allow_imports` from Python): a data file never chooses which code runs
(``docs/security.md``). Listing reads only the installed metadata: a planner's module
is imported when a scenario, a tree node or a tool asks for it by name, so one broken plugin
cannot stop the others. Two distributions registering the same id is an error as soon as that
id is asked for (and ``sass planners list`` shows both).

Every failure is a :class:`~sass_bt.errors.PlannerError` of one line that names the planner,
the parameter and the known alternatives, so the command line can print it as it is.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib
import os
import sys
import time
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from importlib import metadata
from typing import Any

from ..errors import PlannerError, did_you_mean
from .api import KINDS, Parameter, ParameterError, check_parameters

GROUP = "sass_bt.planners.{kind}"

ALLOW_ENV = "SASS_ALLOW_IMPORT"
"""Comma-separated modules (or packages) whose ``module:Class`` names may be imported."""


def allowed_modules() -> frozenset[str]:
    """The modules ``module:Class`` names may come from (environment and :func:`allow_imports`).

    Read from the environment at every call, so worker processes inherit the permission."""
    return frozenset(m.strip() for m in os.environ.get(ALLOW_ENV, "").split(",") if m.strip())


def allow_imports(modules: Iterable[str]) -> None:
    """Allow ``module:Class`` names from ``modules`` (and their submodules), process-wide.

    Kept in the environment so that worker processes started afterwards allow them too."""
    merged = sorted(allowed_modules() | {m.strip() for m in modules if m.strip()})
    if merged:
        os.environ[ALLOW_ENV] = ",".join(merged)


@contextmanager
def allowing(*modules: str) -> Iterator[None]:
    """``with allowing("mylab.planners"):`` — :func:`allow_imports` for a block only."""
    before = os.environ.get(ALLOW_ENV)
    allow_imports(modules)
    try:
        yield
    finally:
        if before is None:
            os.environ.pop(ALLOW_ENV, None)
        else:
            os.environ[ALLOW_ENV] = before


def import_allowed(module: str) -> bool:
    """Whether ``module`` itself, or a package it belongs to, was allowed."""
    parts = module.split(".")
    allowed = allowed_modules()
    return any(".".join(parts[:i]) in allowed for i in range(1, len(parts) + 1))


def check_import(target: str, *, what: str) -> None:
    """Refuse a ``module:Class`` name whose module was not allowed; import nothing."""
    module = target.partition(":")[0].strip()
    if not import_allowed(module):
        raise PlannerError(
            f"{what}: importing module '{module}' is not allowed",
            fix=f"install it as an entry point, or allow it: --allow-import {module} "
            f"(or {ALLOW_ENV}={module})",
        )


def resolve_entry_point(group: str, name: str, *, what: str) -> Any:
    """The object ``name`` stands for: an entry point of ``group``, or ``module:Class``.

    The one rule for every name a data file gives (planners here; node types alike):
    installed entry points resolve by name, ``module:Class`` only from an allowed module.
    An unknown name is an error that lists the installed ones."""
    if ":" in name:
        check_import(name, what=what)
        return _import(name, what)
    found = [ep for ep in _entry_points(group) if ep.name == name]
    if not found:
        found = [ep for ep in _entry_points(group, fresh=True) if ep.name == name]
    if not found:
        known = sorted({ep.name for ep in _entry_points(group)})
        raise PlannerError(
            f"unknown {what} '{name}'", fix=did_you_mean(name, known) if known else "none installed"
        )
    if len({ep.value for ep in found}) > 1:
        raise PlannerError(
            f"{what} '{name}' is registered more than once: "
            + "; ".join(f"{ep.value}" for ep in found),
            fix="uninstall one of the distributions or rename its entry point",
        )
    return _import(found[0].value, f"{what} '{name}'")


@dataclasses.dataclass(frozen=True)
class PlannerSpec:
    """One installed planner as its entry point declares it (nothing imported yet)."""

    id: str
    kind: str
    entry_point: str
    """``module:Class``."""
    distribution: str | None
    version: str | None = None
    clashes: tuple[PlannerSpec, ...] = ()
    """Other installed planners of the same kind registered under the same id."""

    @property
    def group(self) -> str:
        return GROUP.format(kind=self.kind)

    @property
    def origin(self) -> str:
        """Where it comes from: distribution and entry point."""
        dist = self.distribution or "unknown distribution"
        if self.version:
            dist += f" {self.version}"
        return f"{dist}, entry point {self.group}: {self.id} = {self.entry_point}"

    def load(self) -> type:
        """The planner class (imports its module)."""
        if self.clashes:
            others = "; ".join(spec.origin for spec in (self, *self.clashes))
            raise PlannerError(
                f"{self.kind} planner id '{self.id}' is registered more than once: {others}",
                fix="uninstall one of the distributions or rename its entry point",
            )
        cls = _import(self.entry_point, f"{self.kind} planner '{self.id}' ({self.origin})")
        return _checked_class(cls, self.kind, self.id)


@dataclasses.dataclass(frozen=True)
class _EntryPoint:
    """What the registry reads of an entry point, read once per installed state."""

    name: str
    value: str
    distribution: str | None
    version: str | None


_RACY_NS = 2_000_000_000
"""A directory changed this recently may change again within its clock's granularity
without its modification time moving: its scan is not reused."""

_SCAN: list[Any] = [None, {}, None, {}]
"""What was read in the current path state: ``[path state, {group: entry points}, every
entry point of every group, {distribution: (name, version)}]``; every entry point is read
once, then each group selected from it."""


def _path_state() -> tuple[Any, ...]:
    """What ``importlib.metadata`` finds distributions by: the path entries, each one's
    modification time (installing or removing a distribution adds or removes a directory
    there), and the finders."""
    entries: list[tuple[str, str, int | None]] = []
    for entry in sys.path:
        place = entry or os.getcwd()
        try:
            entries.append((entry, place, os.stat(place).st_mtime_ns))
        except (OSError, TypeError, ValueError):
            entries.append((entry, place, None))
    return (tuple(entries), tuple(map(id, sys.meta_path)))


def _entry_points(group: str, *, fresh: bool = False) -> tuple[_EntryPoint, ...]:
    """The entry points of ``group``, in discovery order, duplicates included.

    Reading them parses every installed distribution's metadata (tens of milliseconds), so
    it is done once for every group at a time, and reused while the path entries and their
    modification times stay the same; ``fresh`` rescans, past ``importlib``'s own caches too
    (a name not found may have been installed since). Directories modified in the last two
    seconds are not trusted to show a further change."""
    state = _path_state()
    if fresh or _SCAN[0] != state:
        if fresh:
            importlib.invalidate_caches()
            metadata.MetadataPathFinder().invalidate_caches()  # not done above in 3.11
        _SCAN[:] = [None, {}, None, {}]
    scanned: dict[str, tuple[_EntryPoint, ...]] = _SCAN[1]
    if group not in scanned:
        now = time.time_ns()
        if _SCAN[2] is None:
            _SCAN[2] = metadata.entry_points()  # every group: each group selects from it
        dists: dict[int, tuple[str | None, str | None]] = _SCAN[3]  # METADATA parsed once
        found = []
        for ep in _SCAN[2].select(group=group):
            dist = ep.dist
            if id(dist) not in dists:
                dists[id(dist)] = (None, None) if dist is None else (dist.name, dist.version)
            found.append(_EntryPoint(ep.name, ep.value, *dists[id(dist)]))
        scanned[group] = tuple(found)
        mtimes = [entry[2] for entry in state[0] if entry[2] is not None]
        if all(mtime < now - _RACY_NS for mtime in mtimes):
            _SCAN[0] = state
        else:
            _SCAN[:] = [None, {}, None, {}]  # used once, not kept
            return tuple(found)
    return scanned[group]


def installed_entry_points(group: str) -> tuple[_EntryPoint, ...]:
    """The entry points of ``group`` (name, value, distribution, version), from the scan
    every group shares."""
    return _entry_points(group)


def _scan(kind: str, *, fresh: bool = False) -> list[PlannerSpec]:
    """Every entry point of ``kind``, in discovery order, duplicates included."""
    return [
        PlannerSpec(
            id=ep.name,
            kind=kind,
            entry_point=ep.value,
            distribution=ep.distribution,
            version=ep.version,
        )
        for ep in _entry_points(GROUP.format(kind=kind), fresh=fresh)
    ]


def _check_kind(kind: str) -> None:
    if kind not in KINDS:
        raise PlannerError(f"unknown planner kind '{kind}'", fix=did_you_mean(kind, KINDS))


def available(kind: str, *, fresh: bool = False) -> dict[str, PlannerSpec]:
    """Every installed planner of ``kind`` by id, sorted; nothing is imported.

    ``fresh`` reads the installed metadata again instead of the last scan's."""
    _check_kind(kind)
    by_id: dict[str, list[PlannerSpec]] = {}
    for spec in _scan(kind, fresh=fresh):
        by_id.setdefault(spec.id, []).append(spec)
    return {
        name: dataclasses.replace(specs[0], clashes=tuple(specs[1:]))
        for name, specs in sorted(by_id.items())
    }


def specs(kind: str | None = None) -> list[PlannerSpec]:
    """The installed planners of ``kind`` (or of every kind, in ``KINDS`` order)."""
    kinds = KINDS if kind is None else (kind,)
    return [spec for k in kinds for spec in available(k).values()]


def spec(kind: str, name: str) -> PlannerSpec:
    """The installed planner ``name`` of ``kind``, or an error naming the known ones."""
    known = available(kind)
    if name not in known:
        known = available(kind, fresh=True)  # installed since the last scan?
    if name not in known:
        hint = did_you_mean(name, known) if known else "none is installed"
        raise PlannerError(f"unknown {kind} planner '{name}'", fix=hint)
    return known[name]


def resolve(kind: str, name: str) -> type:
    """The planner class named ``name``: an installed id, or ``module:Class``."""
    _check_kind(kind)
    if ":" in name:
        what = f"{kind} planner '{name}'"
        check_import(name, what=what)
        return _checked_class(_import(name, what), kind, name)
    return spec(kind, name).load()


def create(kind: str, name: str, params: dict[str, Any] | None = None) -> Any:
    """A planner instance built from checked (and, where lossless, converted) parameters."""
    cls = resolve(kind, name)
    what = f"{kind} planner '{name}'"
    values = check_params(cls, params, what=what)
    try:
        return cls(**values)
    except (TypeError, ValueError) as exc:
        raise PlannerError(f"{what}: {_without_owner(str(exc), name, cls)}") from None


def check_params(cls: type, params: dict[str, Any] | None, *, what: str) -> dict[str, Any]:
    """``params`` checked against ``cls.PARAMETERS``, as a :class:`PlannerError`."""
    try:
        return check_parameters(what, tuple(getattr(cls, "PARAMETERS", ())), params)
    except ParameterError as exc:
        raise PlannerError(exc.problem, fix=exc.fix) from None


def describe_type(parameter: Parameter) -> str:
    """``float``, or ``float or None`` when ``None`` is the default."""
    return parameter.type_name


def _without_owner(message: str, name: str, cls: type) -> str:
    """Drop a leading ``planner 'id': `` or ``id: `` the planner already put in its message."""
    ids = {name, str(getattr(cls, "ID", name))}
    for owner in ids:
        for prefix in (f"planner '{owner}': ", f"{owner}: "):
            if message.startswith(prefix):
                return message[len(prefix) :]
    return message


def _import(target: str, what: str) -> Any:
    module, _, attr = target.partition(":")
    module, attr = module.strip(), attr.split("[", 1)[0].strip()
    if not module or not attr:
        raise PlannerError(f"{what}: '{target}' is not 'module:Class'")
    try:
        return functools.reduce(getattr, attr.split("."), importlib.import_module(module))
    except ImportError as exc:
        raise PlannerError(
            f"{what} cannot be imported: {exc}", fix="check the module path"
        ) from None
    except AttributeError:
        raise PlannerError(
            f"{what}: module '{module}' has no attribute '{attr}'", fix="check the class name"
        ) from None


def _checked_class(obj: Any, kind: str, name: str) -> type:
    what = f"'{name}'"
    if not isinstance(obj, type):
        raise PlannerError(f"{what} is not a planner class but {type(obj).__name__} {obj!r}")
    declared = getattr(obj, "PARAMETERS", None)
    if not callable(getattr(obj, "plan", None)) or not isinstance(declared, tuple):
        raise PlannerError(
            f"{what} ({obj.__module__}.{obj.__qualname__}) is not a {kind} planner",
            fix="a planner class has a PARAMETERS tuple and a plan(request, *, rng) method",
        )
    if not all(isinstance(p, Parameter) for p in declared):
        raise PlannerError(f"{what}: PARAMETERS must hold sass_bt.planning.Parameter entries")
    own_kind = getattr(obj, "KIND", kind)
    if own_kind != kind:
        raise PlannerError(f"{what} is a {own_kind} planner, not a {kind} planner")
    return obj
