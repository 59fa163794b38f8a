"""Ship the repository's trees and scenarios inside the wheel (``sass_bt/data/``).

Everything else is declared in ``pyproject.toml``. Setuptools' package data only covers
files inside a package, and ``trees/`` and ``scenarios/`` stay at the top of the repository
where users read and edit them; so the build copies them next to the code. An editable
install reads them from the checkout instead (``sass_bt.bundled``).
"""

from __future__ import annotations

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent
DATA = ("trees", "scenarios")


class BuildWithData(build_py):
    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):
            return
        target = Path(self.build_lib) / "sass_bt" / "data"
        for name in DATA:
            shutil.copytree(
                HERE / name,
                target / name,
                dirs_exist_ok=True,
                ignore=shutil.ignore_patterns("__pycache__", "*.pyc"),
            )


setup(cmdclass={"build_py": BuildWithData})
