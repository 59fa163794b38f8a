"""The ``sass`` command line: ``main`` plus one module of sub-commands per area."""

from .app import main

__all__ = ["main"]
