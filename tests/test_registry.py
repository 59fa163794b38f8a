"""The planner registry and its command line: lookup by name, errors, listing, comparing."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path
from typing import Any

import pytest
import yaml

from planners.cata_u import CataUFormation
from planners.greedy import GreedyNearestFormation
from sass_bt.cli import app as cli
from sass_bt.errors import PlannerError
from sass_bt.planning import registry
from sass_bt.planning.api import KINDS

ROOT = Path(__file__).resolve().parent.parent


def declared_entry_points() -> dict[str, dict[str, str]]:
    """``pyproject.toml``'s entry points, by kind."""
    data = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    groups = data["project"]["entry-points"]
    return {kind: dict(groups.get(registry.GROUP.format(kind=kind), {})) for kind in KINDS}


def fake_distribution(
    site: Path, name: str, entry_points: dict[str, str], kind: str = "formation"
) -> None:
    """A ``<name>-1.0.dist-info`` in ``site`` whose entry points of ``kind`` are given."""
    info = site / f"{name}-1.0.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(
        f"Metadata-Version: 2.1\nName: {name}\nVersion: 1.0\n", encoding="utf-8"
    )
    lines = [f"[{registry.GROUP.format(kind=kind)}]"]
    lines += [f"{key} = {value}" for key, value in entry_points.items()]
    (info / "entry_points.txt").write_text("\n".join(lines) + "\n", encoding="utf-8")


THIRD_PARTY = textwrap.dedent(
    '''
    """A planner module outside the project."""
    from planners.distance_matrix import DistanceMatrixFormation


    class Copy(DistanceMatrixFormation):
        ID = "copy"
    '''
)


@pytest.fixture
def site(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A directory on ``sys.path`` where tests drop fake distributions and modules."""
    monkeypatch.syspath_prepend(str(tmp_path))
    return tmp_path


def one_line_error(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert lines[0].startswith("sass: error: ")
    return lines[0]


# --------------------------------------------------------------------------- lookup


def test_built_ins_come_through_the_same_entry_points_as_a_third_party() -> None:
    for kind, declared in declared_entry_points().items():
        found = {
            spec.id: spec.entry_point
            for spec in registry.specs(kind)
            if spec.distribution == "sass-bt"
        }
        assert found == declared
        for name in declared:
            cls: Any = registry.resolve(kind, name)
            assert name == cls.ID
            assert kind == cls.KIND


def test_specs_say_where_a_planner_comes_from() -> None:
    spec = registry.spec("formation", "cata-u")
    assert spec.distribution == "sass-bt"
    assert spec.origin == (
        "sass-bt 0.1.0, entry point sass_bt.planners.formation: "
        "cata-u = planners.cata_u:CataUFormation"
    )
    assert spec.load() is CataUFormation


def test_listing_imports_no_planner_module() -> None:
    code = (
        "import sys\n"
        "from sass_bt.planning import registry\n"
        "ids = [spec.id for spec in registry.specs()]\n"
        "assert 'cata-u' in ids, ids\n"
        "print(sorted(m for m in sys.modules if m == 'planners' or m.startswith('planners.')))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    )
    assert out.stdout.strip() == "[]"


def test_an_unknown_name_is_answered_with_the_known_ones() -> None:
    with pytest.raises(PlannerError) as info:
        registry.create("formation", "cata-uu")
    message = str(info.value)
    assert message.startswith("unknown formation planner 'cata-uu' (did you mean 'cata-u'?")
    for name in declared_entry_points()["formation"]:
        assert name in message
    with pytest.raises(PlannerError, match=r"unknown planner kind 'formations' \(did you mean"):
        registry.available("formations")


def test_module_colon_class_names_an_unpublished_planner(site: Path) -> None:
    (site / "third_party_planner.py").write_text(THIRD_PARTY, encoding="utf-8")
    with registry.allowing("third_party_planner", "planners"):
        cls = registry.resolve("formation", "third_party_planner:Copy")
        assert cls.__name__ == "Copy"
        assert registry.resolve("formation", "planners.greedy:GreedyNearestFormation") is (
            GreedyNearestFormation
        )
        assert type(registry.create("formation", "third_party_planner:Copy")).__name__ == "Copy"


@pytest.mark.parametrize(
    ("kind", "name", "message"),
    [
        ("formation", "no_such_module_x:Planner", r"cannot be imported: No module named"),
        ("formation", "planners.cata_u:Nope", r"module 'planners.cata_u' has no attribute 'Nope'"),
        ("formation", "math:pi", r"'math:pi' is not a planner class but float"),
        ("formation", "pathlib:Path", r"is not a formation planner"),
        ("routing", "planners.cata_u:CataUFormation", r"is a formation planner, not a routing"),
        ("formation", "planners.cata_u:", r"is not 'module:Class'"),
    ],
)
def test_a_bad_module_path_is_one_clear_error(kind: str, name: str, message: str) -> None:
    with (
        registry.allowing("no_such_module_x", "planners", "math", "pathlib"),
        pytest.raises(PlannerError, match=message) as info,
    ):
        registry.resolve(kind, name)
    assert "\n" not in str(info.value)


def test_resolution_is_lazy_so_a_broken_plugin_stops_only_itself(site: Path) -> None:
    fake_distribution(site, "ghostly", {"ghost": "ghost_module_that_is_missing:Ghost"})
    specs = registry.available("formation")
    assert specs["ghost"].distribution == "ghostly"
    assert "cata-u" in specs
    with pytest.raises(PlannerError, match=r"'ghost' \(ghostly 1.0, .*cannot be imported"):
        registry.resolve("formation", "ghost")
    assert registry.resolve("formation", "cata-u") is CataUFormation


def test_a_duplicate_name_is_an_error(site: Path) -> None:
    (site / "third_party_planner.py").write_text(THIRD_PARTY, encoding="utf-8")
    fake_distribution(site, "alpha", {"copy": "third_party_planner:Copy"})
    fake_distribution(site, "beta", {"copy": "third_party_planner:Copy"})
    spec = registry.available("formation")["copy"]
    assert {spec.distribution, *(other.distribution for other in spec.clashes)} == {
        "alpha",
        "beta",
    }
    with pytest.raises(PlannerError, match=r"'copy' is registered more than once: .*alpha.*beta"):
        registry.create("formation", "copy")
    assert registry.resolve("formation", "distance-matrix").__name__ == "DistanceMatrixFormation"


def test_a_third_party_taking_a_built_in_id_makes_that_id_an_error(site: Path) -> None:
    (site / "third_party_planner.py").write_text(THIRD_PARTY, encoding="utf-8")
    fake_distribution(site, "squatter", {"cata-u": "third_party_planner:Copy"})
    with pytest.raises(PlannerError, match=r"'cata-u' is registered more than once"):
        registry.resolve("formation", "cata-u")


# --------------------------------------------------------------------------- parameters


@pytest.mark.parametrize(
    ("kind", "name", "params", "message"),
    [
        (
            "formation",
            "cata-u",
            {"w": "x"},
            "formation planner 'cata-u': parameter 'w' must be float, got str 'x' "
            "(w: utility penalty w in [0, 1] when a collision is predicted)",
        ),
        (
            "formation",
            "cata-u",
            {"horizn": 10},
            "formation planner 'cata-u' has no parameter 'horizn' "
            "(did you mean 'horizon'? known: L, V, horizon, w)",
        ),
        (
            "formation",
            "cata-u",
            {"horizon": True},
            "formation planner 'cata-u': parameter 'horizon' must be int, got bool True "
            "(horizon: collision look-ahead in ticks, >= 0)",
        ),
        (
            "formation",
            "cata-u",
            {"horizon": 2.5},
            "formation planner 'cata-u': parameter 'horizon' must be int, got float 2.5 "
            "(horizon: collision look-ahead in ticks, >= 0)",
        ),
        (
            "formation",
            "cata-u",
            {"w": 2},
            "formation planner 'cata-u': parameter 'w' = 2.0: expected a value in [0, 1]",
        ),
        (
            "formation",
            "distance-matrix",
            {"w": 0.5},
            "formation planner 'distance-matrix' has no parameter 'w' (it takes no parameters)",
        ),
        (
            "routing",
            "priority-stop-go",
            {"detour_slack": "far"},
            "routing planner 'priority-stop-go': parameter 'detour_slack' must be float or "
            "None, got str 'far'",
        ),
        (
            "selection",
            "linear-partition",
            {"objective": "min"},
            "selection planner 'linear-partition': parameter 'objective' = 'min': expected one "
            "of ('max', 'range')",
        ),
    ],
)
def test_a_bad_parameter_is_one_line_naming_the_fix(
    kind: str, name: str, params: dict[str, Any], message: str
) -> None:
    with pytest.raises(PlannerError) as info:
        registry.create(kind, name, params)
    assert str(info.value).startswith(message)
    assert "\n" not in str(info.value)


def test_lossless_conversions_are_made() -> None:
    cata = registry.create("formation", "cata-u", {"L": 100, "w": 0, "horizon": 5})
    assert cata.params == {"V": 1.0, "L": 100.0, "w": 0.0, "horizon": 5}
    assert isinstance(cata.params["L"], float)
    routing = registry.create(
        "routing", "priority-stop-go", {"detour_angles": [30, 60], "detour_slack": None}
    )
    assert routing.detour_angles == (30.0, 60.0)
    assert routing.detour_slack is None


# --------------------------------------------------------------------------- command line


def scenario_copy(tmp_path: Path, name: str = "static", **changes: Any) -> Path:
    data = yaml.safe_load((ROOT / "scenarios" / f"{name}.yaml").read_text(encoding="utf-8"))
    data.update(changes)
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def test_sass_run_with_a_misspelt_planner_exits_2_with_one_line(
    capsys: pytest.CaptureFixture[str],
) -> None:
    scenario = str(ROOT / "scenarios" / "static.yaml")
    assert cli.main(["run", scenario, "--planner", "formation=cata-uu", "--quiet"]) == 2
    line = one_line_error(capsys)
    assert "unknown formation planner 'cata-uu' (did you mean 'cata-u'?" in line
    assert "distance-matrix" in line


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        (
            {"planners": {"formation": "cata-u"}, "planner_params": {"formation": {"w": "x"}}},
            "formation planner 'cata-u': parameter 'w' must be float, got str 'x'",
        ),
        (
            {"planner_params": {"formation": {"w": 0.5}}},
            "formation planner 'distance-matrix' has no parameter 'w'",
        ),
        (
            {"planners": {"formation": "cata-u"}, "planner_params": {"formation": {"ww": 0.5}}},
            "formation planner 'cata-u' has no parameter 'ww' (did you mean 'w'?",
        ),
        ({"planners": {"routing": "priority-stop-og"}}, "did you mean 'priority-stop-go'?"),
    ],
)
def test_a_scenario_with_a_bad_planner_exits_2_with_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], changes: dict[str, Any], message: str
) -> None:
    scenario = scenario_copy(tmp_path, **changes)
    assert cli.main(["run", str(scenario), "--quiet"]) == 2
    assert message in one_line_error(capsys)


def test_planners_list_shows_every_installed_planner(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["planners", "list"]) == 0
    out = capsys.readouterr().out
    for spec in registry.specs():
        assert f"  {spec.id}  " in out
        assert spec.origin in out
    assert "formation planners (entry-point group sass_bt.planners.formation)" in out
    assert "w: float = 0.5" in out
    assert "utility penalty w in [0, 1]" in out
    assert "detour_slack: float or None = None" in out

    assert cli.main(["planners", "list", "--kind", "formation"]) == 0
    out = capsys.readouterr().out
    assert "cata-u" in out
    assert "linear-partition" not in out

    assert cli.main(["planners", "list", "--kind", "formaton"]) == 2
    assert "did you mean 'formation'?" in one_line_error(capsys)


def test_planners_list_reports_a_broken_plugin_and_lists_the_rest(
    site: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    fake_distribution(site, "ghostly", {"ghost": "ghost_module_that_is_missing:Ghost"})
    assert cli.main(["planners", "list", "--kind", "formation"]) == 2
    captured = capsys.readouterr()
    assert "ghost  [cannot be loaded]" in captured.out
    assert "cata-u  CataUFormation" in captured.out
    assert captured.err.strip() == (
        "sass: error: 1 installed planner(s) cannot be loaded: formation planner 'ghost' "
        "(see the listing above)"
    )


TINY = """\
name: tiny
seed: 3
tick_limit: 600
law: Low_E
robots:
  radius: 10
  step: 10
  battery: {distribution: normal, mean: 90, std: 10}
  positions: [[100, 100], [100, 160], [100, 220], [100, 280]]
tasks:
  - {id: 1, center: [300, 190], radius: 60, duration: 20, release: {tick: 0}}
"""


def test_compare_runs_both_sides_over_the_seeds(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scenario = tmp_path / "tiny.yaml"
    scenario.write_text(TINY, encoding="utf-8")
    out = tmp_path / "compare.json"
    argv = ["compare", str(scenario), "--planner", "formation=hungarian", "--seeds", "3"]
    assert cli.main([*argv, "--quiet", "--per-seed", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert text.startswith("tiny, law Low_E, seeds 3..5 (3 runs a side)")
    table = text.split("\n\n")[0].splitlines()[1:]
    rows = {cells[0]: cells[1:] for cells in (re.split(r"\s{2,}", line.strip()) for line in table)}
    assert rows["formation planner"] == ["distance-matrix", "hungarian", "swapped"]
    assert rows["runs completed"] == ["3/3", "3/3"]
    for label in ("conflicts: total", "energy (%): moving", "idle", "communication", "total"):
        assert label in rows
    # The Hungarian side is the optimum it is measured against.
    assert rows["ratio planned / optimal"][1] == "1.000 ± 0.000"

    data = json.loads(out.read_text(encoding="utf-8"))
    assert data["seeds"] == [3, 4, 5]
    assert data["sides"]["A"]["planners"]["formation"] == "distance-matrix"
    runs_b = data["sides"]["B"]["runs"]
    assert [run["seed"] for run in runs_b] == [3, 4, 5]
    assert all(run["formation_distance.ratio"] == pytest.approx(1.0) for run in runs_b)
    runs_a = data["sides"]["A"]["runs"]
    assert all(run["formation_distance.ratio"] >= 1.0 - 1e-9 for run in runs_a)
    assert all(
        a["formation_distance.optimal"] <= a["formation_distance.planned"] + 1e-6 for a in runs_a
    )


def test_compare_checks_the_planners_before_running_anything(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scenario = tmp_path / "tiny.yaml"
    scenario.write_text(TINY, encoding="utf-8")
    argv = ["compare", str(scenario), "--planner", "formation=hungarain", "--quiet"]
    assert cli.main(argv) == 2
    assert "unknown formation planner 'hungarain' (did you mean 'hungarian'?" in (
        one_line_error(capsys)
    )
