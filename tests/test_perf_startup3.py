"""The ``sass`` command runs numpy's and scipy's BLAS on one thread unless the user says
otherwise: the idle threads of their two OpenBLAS pools spin for CPU at every start."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

SHOW = "import os, sass_bt.cli; print(os.environ.get('OPENBLAS_NUM_THREADS'))"


def _env_after_import(**extra: str) -> str:
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    env.update(extra)
    out = subprocess.run(
        [sys.executable, "-c", SHOW], capture_output=True, text=True, env=env, check=True
    )
    return out.stdout.strip()


def test_the_command_line_asks_for_one_blas_thread() -> None:
    assert _env_after_import() == "1"


@pytest.mark.parametrize("threads", ["2", "8"])
def test_a_users_own_setting_is_kept(threads: str) -> None:
    assert _env_after_import(OPENBLAS_NUM_THREADS=threads) == threads


def test_after_numpy_it_changes_nothing() -> None:
    """Once numpy is loaded the pools exist: the setting would only mislead the children."""
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    code = "import numpy, os, sass_bt.cli; print(os.environ.get('OPENBLAS_NUM_THREADS'))"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True
    )
    assert out.stdout.strip() == "None"
