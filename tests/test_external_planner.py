"""A researcher's planner in their own package: pip-installed, named in a run, and used.

The package is written to a temporary directory with its own ``pyproject.toml`` and an entry
point in ``sass_bt.planners.formation``, installed into this interpreter's environment with
pip (no network: ``--no-deps --no-build-isolation``), and uninstalled afterwards. Its planner
walks the priority queue from the tail, so its goals differ from the distance matrix's, and
it appends every plan it makes to a file (a test-only parameter), so the test can see that
the formations the robots executed are the ones it planned.

Two build backends are tried: setuptools (what a researcher would write; it needs the
``wheel`` package, or setuptools >= 70.1, to build a wheel offline) and a twenty-line PEP 517
backend shipped inside the package, which needs nothing but the standard library.
"""

from __future__ import annotations

import importlib
import importlib.util
import json
import subprocess
import sys
import sysconfig
import textwrap
from collections.abc import Iterator
from pathlib import Path

import pytest
import yaml

from sass_bt import testing
from sass_bt.planning import registry
from sass_bt.scenario.schema import build_scenario
from sass_bt.sim.simulation import Simulation

ROOT = Path(__file__).resolve().parent.parent
DIST = "sass-reverse-queue"
MODULE = "reverse_queue_planner"

PLANNER = textwrap.dedent(
    '''
    """A third party's formation planner: nearest free vertex, the queue walked from its tail."""

    from __future__ import annotations

    import json
    from typing import ClassVar

    import numpy as np

    from sass_bt.planning.api import FormationPlan, FormationRequest, Infeasible, Parameter


    class ReverseQueueFormation:
        """Nearest free vertex, the last robot of the queue choosing first."""

        ID: ClassVar[str] = "reverse-queue"
        KIND: ClassVar[str] = "formation"
        PARAMETERS: ClassVar[tuple[Parameter, ...]] = (
            Parameter("log", str, "", "file each plan is appended to, for tests ('' = none)"),
        )

        def __init__(self, *, log: str = "") -> None:
            self.log = log

        def plan(
            self, request: FormationRequest, *, rng: np.random.Generator
        ) -> FormationPlan | Infeasible:
            n = len(request.robots)
            if n != len(request.vertices):
                return Infeasible(f"{n} robots for {len(request.vertices)} vertices")
            robots = np.array([r.position for r in request.robots], dtype=float).reshape(n, 2)
            vertices = np.array(request.vertices, dtype=float).reshape(n, 2)
            cost = np.linalg.norm(robots[:, None, :] - vertices[None, :, :], axis=2)
            free = np.ones(n, dtype=bool)
            assignment = [0] * n
            for k in reversed(range(n)):
                assignment[k] = int(np.argmin(np.where(free, cost[k], np.inf)))
                free[assignment[k]] = False
            if self.log:
                goals = {
                    str(r.id): list(request.vertices[v])
                    for r, v in zip(request.robots, assignment)
                }
                with open(self.log, "a", encoding="utf-8") as out:
                    out.write(json.dumps({"task": request.task.id, "goals": goals}) + "\\n")
            return FormationPlan(assignment=tuple(assignment))
    '''
)

ENTRY_POINTS = f"""\
[project]
name = "{DIST}"
version = "0.1.0"
description = "A formation planner for sass-bt, outside its source tree"

[project.entry-points."sass_bt.planners.formation"]
reverse-queue = "{MODULE}:ReverseQueueFormation"
"""

SETUPTOOLS = f"""\
[build-system]
requires = ["setuptools>=61"]
build-backend = "setuptools.build_meta"

{ENTRY_POINTS}
[tool.setuptools]
packages = ["{MODULE}"]
"""

IN_TREE = f"""\
[build-system]
requires = []
build-backend = "tiny_backend"
backend-path = ["."]

{ENTRY_POINTS}
[tool.tiny-backend]
packages = ["{MODULE}"]
"""

TINY_BACKEND = textwrap.dedent(
    '''
    """A PEP 517 backend for a pure-Python package, standard library only."""

    import base64
    import hashlib
    import pathlib
    import tomllib
    import zipfile


    def get_requires_for_build_wheel(config_settings=None):
        return []


    def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
        config = tomllib.loads(pathlib.Path("pyproject.toml").read_text(encoding="utf-8"))
        project = config["project"]
        dist = project["name"].replace("-", "_")
        info = f"{dist}-{project['version']}.dist-info"
        files = {
            path.as_posix(): path.read_bytes()
            for package in config["tool"]["tiny-backend"]["packages"]
            for path in sorted(pathlib.Path(package).rglob("*.py"))
        }
        files[f"{info}/METADATA"] = (
            f"Metadata-Version: 2.1\\nName: {project['name']}\\n"
            f"Version: {project['version']}\\n"
        ).encode()
        files[f"{info}/WHEEL"] = (
            b"Wheel-Version: 1.0\\nGenerator: tiny_backend\\nRoot-Is-Purelib: true\\n"
            b"Tag: py3-none-any\\n"
        )
        groups = project.get("entry-points", {})
        files[f"{info}/entry_points.txt"] = "".join(
            f"[{group}]\\n" + "".join(f"{k} = {v}\\n" for k, v in eps.items()) + "\\n"
            for group, eps in groups.items()
        ).encode()
        record = []
        for name, data in files.items():
            digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=")
            record.append(f"{name},sha256={digest.decode()},{len(data)}")
        record.append(f"{info}/RECORD,,")
        files[f"{info}/RECORD"] = ("\\n".join(record) + "\\n").encode()
        wheel = f"{dist}-{project['version']}-py3-none-any.whl"
        with zipfile.ZipFile(pathlib.Path(wheel_directory) / wheel, "w") as archive:
            for name, data in files.items():
                archive.writestr(name, data)
        return wheel
    '''
)


def setuptools_builds_wheels() -> bool:
    import setuptools

    major, minor = (int(part) for part in setuptools.__version__.split(".")[:2])
    return importlib.util.find_spec("wheel") is not None or (major, minor) >= (70, 1)


def write_package(root: Path, backend: str) -> Path:
    package = root / DIST
    (package / MODULE).mkdir(parents=True)
    (package / MODULE / "__init__.py").write_text(PLANNER, encoding="utf-8")
    if backend == "setuptools":
        (package / "pyproject.toml").write_text(SETUPTOOLS, encoding="utf-8")
    else:
        (package / "pyproject.toml").write_text(IN_TREE, encoding="utf-8")
        (package / "tiny_backend.py").write_text(TINY_BACKEND, encoding="utf-8")
    return package


def pip(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "pip", *args, "--disable-pip-version-check"],
        capture_output=True,
        text=True,
        check=False,
    )


def forget_module() -> None:
    for name in [m for m in sys.modules if m == MODULE or m.startswith(f"{MODULE}.")]:
        del sys.modules[name]
    importlib.invalidate_caches()


@pytest.fixture(params=["setuptools", "in-tree-backend"])
def installed(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[Path]:
    """The package installed into this environment (and removed again afterwards)."""
    if request.param == "setuptools" and not setuptools_builds_wheels():
        pytest.skip("setuptools < 70.1 without the 'wheel' package cannot build a wheel offline")
    assert pip("show", DIST).returncode != 0, f"{DIST} is already installed"
    package = write_package(tmp_path, request.param)
    try:
        done = pip("install", "--no-deps", "--no-build-isolation", str(package))
        assert done.returncode == 0, done.stdout + done.stderr
        importlib.invalidate_caches()
        yield package
    finally:
        undone = pip("uninstall", "--yes", DIST)
        forget_module()
        assert undone.returncode == 0, undone.stdout + undone.stderr
    assert "reverse-queue" not in registry.available("formation")


def run_r5_t1(formation: str, params: dict[str, object] | None = None) -> dict:
    path = ROOT / "scenarios" / "r5-t1.yaml"
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    if params:
        data["planner_params"] = {"formation": params}
    scenario = build_scenario(data, path=str(path), planners={"formation": formation})
    result = Simulation(scenario).run()
    assert result.status == "completed"
    return result.summary


def test_an_installed_planner_runs_a_paper_scenario_by_name(
    installed: Path, tmp_path: Path
) -> None:
    spec = registry.available("formation")["reverse-queue"]
    assert spec.distribution == DIST
    assert spec.entry_point == f"{MODULE}:ReverseQueueFormation"
    assert registry.resolve("formation", "reverse-queue").__name__ == "ReverseQueueFormation"
    site_packages = Path(sysconfig.get_paths()["purelib"]).resolve()
    assert Path(sys.modules[MODULE].__file__ or "").resolve().is_relative_to(site_packages)
    assert testing.failures("reverse-queue", "formation") == {}

    log = tmp_path / "plans.jsonl"
    summary = run_r5_t1("reverse-queue", {"log": str(log)})
    assert summary["planners"]["formation"] == "reverse-queue"
    plans = [json.loads(line) for line in log.read_text(encoding="utf-8").splitlines()]
    assert plans, "the installed planner was never called"
    assert summary["formations"]
    for formation in summary["formations"]:
        executed = {
            str(member): goal
            for member, goal in zip(formation["members"], formation["goals"], strict=True)
        }
        planned = [p["goals"] for p in plans if p["task"] == formation["task"]]
        assert executed in planned, (executed, planned)

    # The paper's planner on the same instance puts the robots elsewhere.
    default = run_r5_t1("distance-matrix")
    assert [f["goals"] for f in default["formations"]] != [
        f["goals"] for f in summary["formations"]
    ]
