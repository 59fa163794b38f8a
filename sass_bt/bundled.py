"""The trees and scenarios that ship with sass-bt, found from any directory.

A checkout (or an editable install) keeps them at the top of the repository, ``trees/``
and ``scenarios/``; a wheel carries a copy inside the package, ``sass_bt/data/`` (the
build copies them, see ``setup.py``). A path that exists where the user stands always
wins; only a relative path that names nothing there is looked up among the shipped files.
"""

from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent
INSTALLED = _PACKAGE / "data"
CHECKOUT = _PACKAGE.parent


def data_root() -> Path:
    """Where the shipped ``trees/`` and ``scenarios/`` are: the wheel's copy, else the checkout."""
    return INSTALLED if (INSTALLED / "trees").is_dir() else CHECKOUT


def bundled(path: str | Path) -> Path | None:
    """The shipped file a relative path names (``trees/sass.yaml``), if there is one."""
    p = Path(path)
    if p.is_absolute():
        return None
    found = data_root() / p
    return found if found.is_file() else None


def scenario_path(name: str) -> str:
    """What ``sass run NAME`` runs: ``NAME`` if it exists here, else the shipped scenario it
    names, as a path (``scenarios/static.yaml``) or by name (``static``,
    ``faults/lossy-20``); else ``NAME`` itself (so the error names what the user typed)."""
    if Path(name).exists():
        return name
    for candidate in (name, f"scenarios/{name}", f"scenarios/{name}.yaml"):
        found = bundled(candidate)
        if found is not None:
            return str(found)
    return name


def scenario_names() -> list[str]:
    """Names of the shipped scenarios (``static``, ``faults/lossy-20``, ...)."""
    root = data_root() / "scenarios"
    return sorted(str(p.relative_to(root).with_suffix("")) for p in root.rglob("*.yaml"))


__all__ = ["bundled", "data_root", "scenario_names", "scenario_path"]
