"""A wheel works anywhere: build it, install it into a fresh virtual environment, run a
paper scenario from a directory that holds no tree and no scenario.

No network: the wheel is built without build isolation from this environment's setuptools,
installed with ``--no-deps --no-index``, and the fresh environment borrows this one's
site-packages (numpy, scipy, py_trees ...) through a ``.pth`` line, which does not run the
editable install's hooks, so ``sass_bt`` is imported from the wheel.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SOURCES = ("pyproject.toml", "setup.py", "MANIFEST.in", "README.md")
PACKAGES = ("sass_bt", "planners", "trees", "scenarios")


def _run(*args: str | Path, cwd: Path) -> subprocess.CompletedProcess[str]:
    done = subprocess.run(
        [str(a) for a in args], cwd=cwd, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, f"{args}: {done.stdout}\n{done.stderr}"
    return done


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A fresh virtual environment with the wheel installed; returns its ``bin``."""
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "src"
    src.mkdir()
    for name in SOURCES:
        shutil.copy2(ROOT / name, src / name)
    for name in PACKAGES:
        shutil.copytree(ROOT / name, src / name, ignore=shutil.ignore_patterns("__pycache__"))
    py = sys.executable
    _run(py, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation", "--no-index",
         "-w", tmp / "dist", src, cwd=tmp)  # fmt: skip
    (wheel,) = (tmp / "dist").glob("sass_bt-*.whl")
    _run(py, "-m", "venv", "--without-pip", tmp / "venv", cwd=tmp)
    vpy = tmp / "venv" / "bin" / "python"
    _run(py, "-m", "pip", "--python", vpy, "install", "-q", "--no-deps", "--no-index", wheel,
         cwd=tmp)  # fmt: skip
    site = _run(vpy, "-c", "import sysconfig; print(sysconfig.get_path('purelib'))", cwd=tmp)
    Path(site.stdout.strip(), "borrowed.pth").write_text(sysconfig.get_path("purelib") + "\n")
    return tmp / "venv" / "bin"


def test_the_wheel_carries_the_trees_and_scenarios(installed: Path, tmp_path: Path) -> None:
    code = "import sass_bt.bundled as b; print(b.__file__); print(b.data_root())"
    out = _run(installed / "python", "-c", code, cwd=tmp_path).stdout.split()
    assert not out[0].startswith(str(ROOT)), "sass_bt came from the checkout, not the wheel"
    assert Path(out[1], "trees", "sass.yaml").is_file()
    assert Path(out[1], "scenarios", "static.yaml").is_file()


@pytest.mark.parametrize("name", ["static", "scenarios/r5-t1.yaml"])
def test_a_paper_scenario_runs_from_any_directory(
    installed: Path, tmp_path: Path, name: str
) -> None:
    done = _run(installed / "sass", "run", name, "--quiet", "--out", "out", cwd=tmp_path)
    assert "completed" in done.stdout
    assert (tmp_path / "out" / "results.json").is_file()
    assert not (tmp_path / "trees").exists() and not (tmp_path / "scenarios").exists()


def test_a_path_that_exists_here_wins(installed: Path, tmp_path: Path) -> None:
    (tmp_path / "static").write_text("not: a scenario\n")
    done = subprocess.run(
        [str(installed / "sass"), "run", "static", "--quiet"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
    )
    # the local file was read (and refused), not the shipped scenario of that name
    assert done.returncode == 2 and "static:1: not: unknown field" in done.stderr, done.stderr
