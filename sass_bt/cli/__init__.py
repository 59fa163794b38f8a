"""The ``sass`` command line: ``main`` plus one module of sub-commands per area."""

import os
import sys

if "numpy" not in sys.modules:
    # One BLAS thread unless the user asked for more: the simulator's arrays are far too
    # small for threaded BLAS, and the idle threads of numpy's and scipy's two OpenBLAS
    # pools spin for CPU at every start (0.2-0.3 s of a `sass run`). Worker and robot
    # processes inherit the setting.
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from .app import main

__all__ = ["main"]
