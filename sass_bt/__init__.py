"""sass-bt: the Self-Adaptive Swarm System on py_trees.

``sass_bt.run(...)`` and ``sass_bt.experiment(...)`` (:mod:`sass_bt.api`) are imported on
first use, so ``import sass_bt`` stays light (no numpy, py_trees or matplotlib).
"""

from __future__ import annotations

from importlib import metadata
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .api import Result, experiment, run

try:
    __version__ = metadata.version("sass-bt")
except metadata.PackageNotFoundError:  # a source tree that is not installed
    __version__ = "0+unknown"

_API = ("run", "experiment", "Result")


def __getattr__(name: str) -> Any:
    if name in _API:
        from . import api

        return getattr(api, name)
    raise AttributeError(f"module 'sass_bt' has no attribute {name!r}")


__all__ = ["Result", "__version__", "experiment", "run"]
