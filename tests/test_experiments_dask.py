"""The Dask backend (a local cluster on 127.0.0.1) writes the local backend's table."""

from __future__ import annotations

from pathlib import Path

import pytest

from sass_bt.errors import SassError
from sass_bt.experiments import load_suite, run_suite
from sass_bt.experiments.backends import DaskBackend, LocalBackend, make_backend
from sass_bt.planning import registry

pytest.importorskip("dask.distributed")

SWEEP = """\
format: 1
name: dask
scenario: scenarios/r5-t1.yaml
seeds: [1, 2, 3]
overrides: {tick_limit: 60}
sweep:
  - {law: [Low_E, High_E]}
  - {law: Low_E, formation: 'test_experiments_planners:ExplodingFormation', label: boom}
metrics: [conflicts.total, routing_waits, energy.total, consumed.max, trace_sha256]
"""


@pytest.fixture(autouse=True)
def allow_test_planners(monkeypatch: pytest.MonkeyPatch) -> None:
    """The sweeps name planners of tests/test_experiments_planners.py by module:Class."""
    monkeypatch.setenv(registry.ALLOW_ENV, "test_experiments_planners")


def test_dask_local_cluster_gives_the_local_table(tmp_path: Path) -> None:
    path = tmp_path / "dask.yaml"
    path.write_text(SWEEP, encoding="utf-8")
    suite = load_suite(path)
    local = run_suite(suite, tmp_path / "local", backend=LocalBackend(workers=2), progress=False)
    dask = run_suite(suite, tmp_path / "dask", backend=DaskBackend(workers=2), progress=False)
    assert (local.ran, local.errors) == (dask.ran, dask.errors) == (9, 3)
    for name in ("results.csv", "results.jsonl"):
        assert (tmp_path / "dask" / name).read_bytes() == (tmp_path / "local" / name).read_bytes()


def test_backend_options_are_checked() -> None:
    with pytest.raises(SassError, match="--scheduler needs --backend dask"):
        make_backend("local", scheduler="tcp://127.0.0.1:8786")
    with pytest.raises(SassError, match="need at least one worker"):
        make_backend("dask", workers=0)
    assert make_backend("dask", scheduler="tcp://127.0.0.1:8786").name == "dask"


def test_an_unreachable_scheduler_is_a_clear_error(tmp_path: Path) -> None:
    path = tmp_path / "dask.yaml"
    path.write_text(SWEEP, encoding="utf-8")
    backend = DaskBackend(
        scheduler="tcp://127.0.0.1:9", connect_timeout=1
    )  # nothing listens on port 9
    with pytest.raises(SassError, match="cannot reach the Dask scheduler"):
        run_suite(
            load_suite(path).first_trials(1), tmp_path / "out", backend=backend, progress=False
        )


def test_a_running_scheduler_is_used_by_address(tmp_path: Path) -> None:
    from dask.distributed import LocalCluster

    path = tmp_path / "dask.yaml"
    path.write_text(SWEEP, encoding="utf-8")
    suite = load_suite(path).first_trials(1)
    with LocalCluster(
        host="127.0.0.1",
        n_workers=1,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
    ) as cluster:
        backend = make_backend("dask", scheduler=cluster.scheduler_address)
        remote = run_suite(suite, tmp_path / "remote", backend=backend, progress=False)
    local = run_suite(suite, tmp_path / "local", backend=LocalBackend(workers=1), progress=False)
    assert remote.ran == local.ran == 3
    assert (tmp_path / "remote" / "results.csv").read_bytes() == (
        tmp_path / "local" / "results.csv"
    ).read_bytes()
