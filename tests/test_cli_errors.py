"""Bad input: one clear message naming the file, the field and the fix; exit 2; no traceback."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from sass_bt.cli.app import main

ROOT = Path(__file__).resolve().parent.parent


def write(tmp_path: Path, mutate) -> Path:  # type: ignore[no-untyped-def]
    data = yaml.safe_load((ROOT / "scenarios" / "static.yaml").read_text())
    mutate(data)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def run_cli(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str]:
    code = main(["run", *args, "--quiet"])
    err = capsys.readouterr().err
    return code, err


def check(code: int, err: str, *needles: str) -> None:
    assert code == 2
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) == 1, err
    for n in needles:
        assert n in err, (n, err)


def test_too_few_robots(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    def m(d: dict) -> None:
        d["tasks"][0]["min_robots"] = 30

    code, err = run_cli(capsys, str(write(tmp_path, m)))
    check(code, err, "bad.yaml", "min_robots", "30 robots", "20")


def test_negative_battery(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    def m(d: dict) -> None:
        d["robots"]["battery"] = [-5.0] + [90.0] * 19

    code, err = run_cli(capsys, str(write(tmp_path, m)))
    check(code, err, "bad.yaml", "robots.battery", "-5", "(0, 100]")


def test_unknown_law(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    def m(d: dict) -> None:
        d["law"] = "Low-E"

    code, err = run_cli(capsys, str(write(tmp_path, m)))
    check(code, err, "bad.yaml", "law", "Low-E", "did you mean 'Low_E'")
    code, err = run_cli(capsys, str(ROOT / "scenarios" / "static.yaml"), "--law", "HighE")
    check(code, err, "HighE", "High_E")


def test_unknown_planner(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, err = run_cli(
        capsys, str(ROOT / "scenarios" / "static.yaml"), "--planner", "formation=distance-matrx"
    )
    check(code, err, "distance-matrx", "did you mean 'distance-matrix'")


def test_malformed_yaml(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "broken.yaml"
    path.write_text("name: x\nrobots:\n  count: 3\n  positions: [[1, 2], [3, 4]\ntasks: []\n")
    code, err = run_cli(capsys, str(path))
    check(code, err, "broken.yaml:", "YAML syntax error")


def test_unknown_field_is_named_with_its_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "typo.yaml"
    text = (ROOT / "scenarios" / "static.yaml").read_text().replace("tick_limit:", "tick_limt:")
    path.write_text(text)
    code, err = run_cli(capsys, str(path))
    line = next(i + 1 for i, s in enumerate(text.splitlines()) if s.startswith("tick_limt"))
    check(code, err, f"typo.yaml:{line}", "tick_limt", "did you mean 'tick_limit'")


def test_missing_file(capsys: pytest.CaptureFixture[str]) -> None:
    code, err = run_cli(capsys, "no/such/scenario.yaml")
    check(code, err, "no/such/scenario.yaml", "not found")
