"""CLI polish: the paired test of ``sass compare``, planner swaps that drop the scenario's
parameters, and ``--allow-import`` on ``sass planners list|check`` and ``sass compare``."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest
from scipy.stats import wilcoxon

from sass_bt.cli import app as cli
from sass_bt.cli import planners as cli_planners

TINY = """\
name: tiny
seed: 3
tick_limit: 600
law: Low_E
planners: {formation: cata-u}
planner_params:
  formation: {L: 1000.0}
robots:
  radius: 10
  step: 10
  battery: {distribution: normal, mean: 90, std: 10}
  positions: [[100, 100], [100, 160], [100, 220], [100, 280]]
tasks:
  - {id: 1, center: [300, 190], radius: 60, duration: 20, release: {tick: 0}}
"""
GREEDY = "planners.greedy:GreedyNearestFormation"


@pytest.fixture
def tiny(tmp_path: Path) -> Path:
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY, encoding="utf-8")
    return path


def _comparison(a: list[float], b: list[float]) -> cli_planners.Comparison:
    def side(label: str, values: list[float]) -> cli_planners.Side:
        return cli_planners.Side(label, {}, tuple({"x": v} for v in values))

    seeds = tuple(range(len(a)))
    return cli_planners.Comparison("s", "Low_E", seeds, (side("A", a), side("B", b)))


def test_paired_is_the_reports_wilcoxon_over_the_seeds() -> None:
    a = [10.0, 12.0, 9.0, 14.0, 11.0, 13.0, 10.0]
    b = [12.5, 12.0, 12.0, 18.0, 12.0, 17.5, 16.0]
    test = cli_planners.paired(_comparison(a, b), lambda s: s["x"])
    diffs = [y - x for x, y in zip(a, b, strict=True)]
    assert test.n == 7 and test.ties == 1
    assert test.diff[0] == pytest.approx(sum(diffs) / 7)
    assert test.p == pytest.approx(wilcoxon([d for d in diffs if d]).pvalue)
    assert test.p is not None and test.p < 0.05
    same = cli_planners.paired(_comparison(a, a), lambda s: s["x"])
    assert same.p is None and same.diff == (0.0, 0.0)


def test_compare_prints_one_summary_table_with_the_paired_test(
    tiny: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "c.json"
    argv = ["compare", str(tiny), "--planner", "formation=hungarian", "--seeds", "3"]
    assert cli.main([*argv, "--quiet", "--out", str(out)]) == 0
    captured = capsys.readouterr()
    lines = captured.out.splitlines()
    assert "two-sided Wilcoxon signed-rank p" in lines[0]
    head = re.split(r"\s{2,}", lines[1].strip())
    assert head == ["A: scenario's planners", "B: swapped", "B - A (paired)", "p", "n"]
    rows = {c[0]: c[1:] for c in (re.split(r"\s{2,}", ln.strip()) for ln in lines[2:-1])}
    assert len(lines) < 30, "a summary, not one line per seed"
    data = json.loads(out.read_text())
    for key, label in (("ticks", "ticks"), ("energy.total", "total")):
        a = [r[key] for r in data["sides"]["A"]["runs"]]
        b = [r[key] for r in data["sides"]["B"]["runs"]]
        diffs = [y - x for x, y in zip(a, b, strict=True)]
        nonzero = [d for d in diffs if d]
        want = wilcoxon(nonzero).pvalue if nonzero else None
        got = data["paired"][key]["p"]
        assert got == (pytest.approx(want) if want is not None else None)
        assert rows[label][-1] == "3"  # n
        p_cell = rows[label][-2]
        assert p_cell == ("equal" if want is None else f"{want:.3g}")
        assert rows[label][2].startswith(f"{sum(diffs) / 3:+.1f} ± ")
    # the scenario's formation parameters are for cata-u: the notice says so
    assert "sass: note: --planner formation=hungarian: the scenario's planner_params." in (
        captured.err
    )


def test_a_swap_that_drops_the_scenarios_parameters_says_so(
    tiny: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    base = ["run", str(tiny), "--quiet"]
    assert cli.main([*base, "--planner", "formation=distance-matrix"]) == 0
    err = capsys.readouterr().err
    assert err.strip() == (
        "sass: note: --planner formation=distance-matrix: the scenario's "
        "planner_params.formation (L) are for 'cata-u' and are not used (give parameters of "
        "'distance-matrix' with --param formation.NAME=VALUE)"
    )
    for same in ([], ["--planner", "formation=cata-u"], ["--planner", "routing=paper-stop-go"]):
        assert cli.main([*base, *same]) == 0
        assert "note" not in capsys.readouterr().err, same


def test_a_param_the_swapped_planner_lacks_is_an_error(
    tiny: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["run", str(tiny), "--quiet", "--planner", "formation=distance-matrix"]
    assert cli.main([*argv, "--param", "formation.L=5"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("sass: error: ")
    assert "'L'" in err[-1] and "--param formation" in err[-1]
    assert "Traceback" not in "".join(err)


def _one_error(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("sass: error: "), err
    return err[0]


@pytest.mark.parametrize(
    "argv",
    [
        ["planners", "list", f"formation={GREEDY}"],
        ["planners", "check", f"formation={GREEDY}"],
    ],
    ids=["list", "check"],
)
def test_planners_list_and_check_import_only_what_is_allowed(
    argv: list[str], capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("SASS_ALLOW_IMPORT", raising=False)
    assert cli.main(argv) == 2
    error = _one_error(capsys)
    assert "importing module 'planners.greedy' is not allowed" in error
    assert "allow it: --allow-import planners.greedy" in error
    assert cli.main([*argv, "--allow-import", "planners.greedy"]) == 0
    out = capsys.readouterr().out
    assert GREEDY in out
    if argv[1] == "check":
        assert out.strip().endswith("8 passed, 0 failed")
    else:
        assert "module planners.greedy, imported by name (allowed by --allow-import)" in out


def test_planners_check_fails_a_broken_planner(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("SASS_ALLOW_IMPORT", raising=False)
    argv = ["planners", "check", "formation=planners.greedy:NoSuch", "--allow-import", "planners"]
    assert cli.main(argv) == 1
    out = capsys.readouterr().out
    assert "  FAIL  meets_protocol: " in out
    assert out.strip().endswith("0 passed, 8 failed")


def test_compare_imports_only_what_is_allowed(
    tiny: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("SASS_ALLOW_IMPORT", raising=False)
    argv = ["compare", str(tiny), "--planner", f"formation={GREEDY}", "--seeds", "1", "--quiet"]
    assert cli.main(argv) == 2
    assert "importing module 'planners.greedy' is not allowed" in _one_error(capsys)
    assert cli.main([*argv, "--allow-import", "planners"]) == 0
    rows: dict[str, Any] = {}
    for line in capsys.readouterr().out.splitlines()[2:]:
        cells = re.split(r"\s{2,}", line.strip())
        rows[cells[0]] = cells[1:]
    assert rows["formation planner"] == ["cata-u", GREEDY, "swapped"]


def test_compare_takes_the_tree_from_the_current_directory(
    tiny: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    here = tmp_path / "elsewhere"
    here.mkdir()
    root = Path(__file__).resolve().parents[1]
    (here / "mine.yaml").write_text(
        (root / "trees" / "sass-no-conflict.yaml")
        .read_text()
        .replace("include: sass.yaml", f"include: {root / 'trees' / 'sass.yaml'}")
    )
    monkeypatch.chdir(here)
    argv = ["compare", str(tiny), "--planner", "formation=hungarian", "--seeds", "1"]
    assert cli.main([*argv, "--quiet", "--tree", "mine.yaml"]) == 0
    assert "runs completed" in capsys.readouterr().out
    assert cli.main([*argv, "--quiet", "--tree", "missing.yaml"]) == 2
    assert "'missing.yaml': file not found" in _one_error(capsys)


def test_the_python_api_warns_of_the_dropped_parameters(tiny: Path) -> None:
    import sass_bt

    with pytest.warns(UserWarning, match=r"planner_params\.formation \(L\) are for 'cata-u'"):
        result = sass_bt.run(tiny, planners={"formation": "distance-matrix"})
    assert result.summary["planners"]["formation"] == "distance-matrix"
