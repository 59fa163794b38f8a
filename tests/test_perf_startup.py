"""What start-up and sweeps skip, and that what they skip changes nothing.

The registry reuses its scan of the installed metadata while the path entries stay as they
were, and still sees a planner installed or removed since; small graphs get their
components from a union-find, with scipy's labels.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Callable, Iterator
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from numpy.typing import NDArray
from scipy import sparse
from scipy.sparse import csgraph

from sass_bt.comm import graph as comm_graph
from sass_bt.errors import PlannerError
from sass_bt.planning import registry

ROOT = Path(__file__).resolve().parent.parent
GREEDY = "planners.greedy:GreedyNearestFormation"
LONG_AGO = 1_000_000_000_000_000_000  # 2001 in ns: a directory nobody touched since


def install(site: Path, name: str, ids: list[str], *, keep_mtime: bool = True) -> None:
    """A fake distribution ``name`` in ``site`` offering formation planners ``ids``."""
    info = site / f"{name}-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(
        f"Metadata-Version: 2.1\nName: {name}\nVersion: 1.0\n", encoding="utf-8"
    )
    lines = ["[sass_bt.planners.formation]", *(f"{i} = {GREEDY}" for i in ids)]
    (info / "entry_points.txt").write_text("\n".join(lines) + "\n", encoding="utf-8")
    if keep_mtime:
        os.utime(site, ns=(LONG_AGO, LONG_AGO))


@pytest.fixture
def site(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """The only path entry, unchanged for years as far as its modification time says."""
    import planners.greedy  # noqa: F401  (imported before sys.path is narrowed)

    monkeypatch.setattr(sys, "path", [str(tmp_path)])
    monkeypatch.setattr(registry, "_SCAN", [None, {}, None, {}])
    os.utime(tmp_path, ns=(LONG_AGO, LONG_AGO))
    return tmp_path


@pytest.fixture
def scans(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The groups ``importlib.metadata`` was asked for, in order (``""``: every group)."""
    calls: list[str] = []
    real: Callable[..., Any] = metadata.entry_points

    def counting(**kwargs: Any) -> Any:
        calls.append(kwargs.get("group", ""))
        return real(**kwargs)

    monkeypatch.setattr(metadata, "entry_points", counting)
    return calls


def test_an_unchanged_path_is_scanned_once(site: Path, scans: list[str]) -> None:
    install(site, "lab_a", ["copy-a"])
    for _ in range(3):
        assert type(registry.create("formation", "copy-a")).__name__ == "GreedyNearestFormation"
        assert list(registry.available("formation")) == ["copy-a"]
        assert list(registry.available("routing")) == []
    assert scans == [""]  # one read of the metadata for both groups


def test_a_planner_installed_later_is_found(site: Path, scans: list[str]) -> None:
    install(site, "lab_a", ["copy-a"])
    assert list(registry.available("formation")) == ["copy-a"]
    # the directory's time put back: only the miss tells the registry to look again
    install(site, "lab_b", ["copy-b"], keep_mtime=True)
    assert registry.spec("formation", "copy-b").distribution == "lab_b"
    assert list(registry.available("formation")) == ["copy-a", "copy-b"]
    install(site, "lab_c", ["copy-c"], keep_mtime=False)  # the directory's time moved
    assert list(registry.available("formation")) == ["copy-a", "copy-b", "copy-c"]


def test_a_clash_installed_later_is_an_error(site: Path) -> None:
    install(site, "lab_a", ["copy-a"])
    assert registry.create("formation", "copy-a") is not None
    install(site, "lab_b", ["copy-a"], keep_mtime=False)
    with pytest.raises(PlannerError, match="registered more than once"):
        registry.create("formation", "copy-a")


def test_a_removed_planner_is_gone(site: Path) -> None:
    install(site, "lab_a", ["copy-a"])
    install(site, "lab_b", ["copy-b"])
    assert list(registry.available("formation")) == ["copy-a", "copy-b"]
    for path in sorted((site / "lab_b-1.0.dist-info").iterdir()):
        path.unlink()
    (site / "lab_b-1.0.dist-info").rmdir()
    with pytest.raises(PlannerError, match="unknown formation planner 'copy-b'"):
        registry.create("formation", "copy-b")
    assert list(registry.available("formation")) == ["copy-a"]


def test_a_directory_modified_just_now_is_scanned_again(site: Path, scans: list[str]) -> None:
    install(site, "lab_a", ["copy-a"], keep_mtime=False)
    for _ in range(3):
        assert list(registry.available("formation")) == ["copy-a"]
    assert len(scans) == 3  # its next change might not move its time: not trusted yet


def test_entry_points_of_other_groups_are_reused_too(site: Path, scans: list[str]) -> None:
    install(site, "lab_a", ["copy-a"])
    group = "sass_bt.planners.formation"
    for _ in range(2):
        assert registry.resolve_entry_point(group, "copy-a", what="node").__name__ == (
            "GreedyNearestFormation"
        )
    assert registry.installed_entry_points("sass_bt.nodes") == ()
    assert scans == [""]
    with pytest.raises(PlannerError, match="unknown node 'copy-z'"):
        registry.resolve_entry_point(group, "copy-z", what="node")


# --------------------------------------------------------------------------- components


def random_graphs(count: int) -> Iterator[tuple[str, sparse.csr_array]]:
    """Small graphs of every kind ``components`` is given: directed or not, with self-loops,
    explicit zeros, empty and complete."""
    rng = np.random.default_rng(12)
    for k in range(count):
        n = int(rng.integers(1, 45))
        dense = rng.random((n, n)) < rng.uniform(0.0, 0.35)
        kind = ["directed", "undirected", "undirected, loop-free"][k % 3]
        if kind != "directed":
            dense |= dense.T
        if kind == "undirected, loop-free":
            np.fill_diagonal(dense, False)
        graph = sparse.csr_array(dense)
        if k % 7 == 0 and graph.nnz:
            graph.data[rng.integers(graph.nnz)] = False  # an explicit zero is still a link
        yield kind, graph
    yield "complete", comm_graph.unit_disk_graph(rng.uniform(0, 10, (8, 2)), 100.0)
    yield "empty", sparse.csr_array((5, 5), dtype=bool)


def scipy_labels(graph: sparse.csr_array, *, symmetric: bool) -> NDArray[np.int32]:
    """What :func:`components` returned before it had a small-graph path."""
    if symmetric:
        weights = sparse.csr_matrix(
            (np.ones(graph.nnz), graph.indices, graph.indptr), shape=graph.shape
        )
        _, labels = csgraph.connected_components(weights, directed=True, connection="strong")
    else:
        _, labels = csgraph.connected_components(graph, directed=False)
    return labels.astype(np.int32)


def test_small_graphs_get_scipys_labels_in_scipys_numbering() -> None:
    checked = 0
    for kind, graph in random_graphs(600):
        got = comm_graph.components(graph)
        assert got.dtype == np.int32
        np.testing.assert_array_equal(got, scipy_labels(graph, symmetric=False), err_msg=kind)
        canonical = comm_graph.as_adjacency(graph)
        symmetric = comm_graph.components(canonical, symmetric=True)
        # a graph that breaks the symmetry promise, too, is labelled as scipy labels it
        np.testing.assert_array_equal(symmetric, scipy_labels(canonical, symmetric=True))
        checked += graph.shape[0] + graph.nnz <= comm_graph.SMALL_GRAPH
    assert checked > 500


def test_groups_of_small_and_large_graphs_are_the_same_arrays(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    rng = np.random.default_rng(5)
    cases = [(int(n), rng.integers(0, n, (int(rng.integers(0, 40)), 2))) for n in range(1, 60)]
    small = [comm_graph.groups(n, pairs, min_size=1 + n % 2) for n, pairs in cases]
    monkeypatch.setattr(comm_graph, "SMALL_GRAPH", 0)  # every graph through scipy
    large = [comm_graph.groups(n, pairs, min_size=1 + n % 2) for n, pairs in cases]
    assert sum(len(sets) for sets in small) > 200
    for got, want in zip(small, large, strict=True):
        assert [(s.tolist(), s.dtype) for s in got] == [(s.tolist(), s.dtype) for s in want]


# --------------------------------------------------------------------------- imports


def imported_after(code: str) -> set[str]:
    """The top-level packages a fresh interpreter holds after running ``code``."""
    probe = f"{code}\nimport sys\nprint(' '.join(sorted({{m.split('.')[0] for m in sys.modules}})))"
    done = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True, cwd=ROOT
    )
    return set(done.stdout.split())


def test_plot_and_report_command_lines_and_figures_import_no_simulator() -> None:
    for command in ("plot", "report"):
        code = (
            "from sass_bt.cli import app\n"
            f"args = app.build_parser(['experiment', '{command}', 'out']).parse_args("
            f"['experiment', '{command}', 'out'])\n"
            "assert args.func.__name__ == 'cmd_" + command + "'\n"
            "from sass_bt.experiments import results, plot\n"
        )
        loaded = imported_after(code)
        assert "matplotlib" in loaded  # the figures' own module did import
        assert not loaded & {"scipy", "py_trees", "networkx", "dask"}, sorted(loaded)


def test_each_command_still_finds_its_sub_commands(capsys: pytest.CaptureFixture[str]) -> None:
    from sass_bt.cli import app

    for argv in (["experiment", "check", "f.yaml"], ["tree", "validate", "t.yaml"]):
        assert app.build_parser(argv).parse_args(argv).command == argv[0]
    with pytest.raises(SystemExit):
        app.build_parser(["--help"]).parse_args(["--help"])
    listed = capsys.readouterr().out
    for command in ("run", "experiment", "tree", "nodes", "planners", "compare", "replay"):
        assert command in listed
    with pytest.raises(SystemExit):
        app.build_parser(["run", "--help"]).parse_args(["run", "--help"])
    assert "priority law: Low_E" in capsys.readouterr().out.replace("\n", " ")


# --------------------------------------------------------------------------- figures


def test_figures_drawn_by_two_processes_are_the_same_files(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from test_replay_figures import _fig, _results

    from sass_bt.experiments import plot as xplot

    draw = xplot._draw
    pids = tmp_path / "pids"

    def noting_the_process(*args: Any) -> list[Path]:
        with pids.open("a", encoding="utf-8") as fh:
            fh.write(f"{os.getpid()}\n")
        return draw(*args)

    monkeypatch.setattr(xplot, "_draw", noting_the_process)

    figures = [
        _fig("conflicts", ["conflicts.total"]),
        _fig("waits", ["routing_waits"]),
        _fig("energy", ["energy.total", "conflicts.total"]),
    ]
    _results(tmp_path, figures)
    alone = xplot.plot_directory(tmp_path, workers=1)
    first = {p.name: p.read_bytes() for p in alone}
    for path in alone:
        path.unlink()
    pids.unlink()
    # Forking needs a process without other threads, which a long test session may not be
    # (its earlier tests leave some running): the two workers draw from a fresh interpreter.
    code = f"""
import os
from pathlib import Path
from sass_bt.experiments import plot as xplot
draw = xplot._draw
def noting(*args):
    with open({str(pids)!r}, "a", encoding="utf-8") as fh:
        fh.write(f"{{os.getpid()}}\\n")
    return draw(*args)
xplot._draw = noting
shared = xplot.plot_directory(Path({str(tmp_path)!r}), workers=2)
print(os.getpid())
print("\\n".join(str(p) for p in shared))
"""
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=300
    ).stdout.split()
    parent, shared = out[0], [Path(p) for p in out[1:]]
    drawn_by = pids.read_text(encoding="utf-8").split()
    assert len(drawn_by) == 3 and parent not in drawn_by
    assert shared == alone  # the same files, in the same order
    assert {p.name: p.read_bytes() for p in shared} == first
    assert len(first) == 6 and all(data for data in first.values())


def test_the_report_needs_no_plotting_library() -> None:
    loaded = imported_after("from sass_bt.experiments import report")
    assert "matplotlib" not in loaded, sorted(loaded)


def test_a_plain_run_imports_neither_matplotlib_nor_the_python_api(tmp_path: Path) -> None:
    code = (
        "from sass_bt.cli import app\n"
        "assert app.main(['run', 'scenarios/r5-t1.yaml', '--quiet']) == 0\n"
    )
    probe = f"{code}import sys\nprint(' '.join(sorted(sys.modules)))"
    done = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True, cwd=ROOT
    )
    loaded = set(done.stdout.split())  # the summary, then every module's name
    assert "sass_bt.sim.simulation" in loaded  # it did run
    assert not loaded & {"matplotlib", "sass_bt.api", "networkx", "dask", "scipy.stats"}
