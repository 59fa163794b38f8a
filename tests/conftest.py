"""Shared fixtures: a clean py_trees blackboard per test, type-checked port writes."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import py_trees
import pytest
from hypothesis import settings

# Property tests draw the same examples on every machine: a green run stays green.
settings.register_profile("sass", derandomize=True, print_blob=True)
settings.load_profile("sass")

ROOT = Path(__file__).resolve().parent.parent
os.environ.setdefault("SASS_CHECK_PORTS", "1")


@pytest.fixture(autouse=True)
def clean_blackboard() -> Iterator[None]:
    py_trees.blackboard.Blackboard.enable_activity_stream(maximum_size=0)
    py_trees.blackboard.Blackboard.disable_activity_stream()
    py_trees.blackboard.Blackboard.clear()
    yield
    py_trees.blackboard.Blackboard.clear()


@pytest.fixture
def root() -> Path:
    return ROOT
