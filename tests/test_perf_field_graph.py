"""A cost field's Dijkstra runs directed over a graph whose rows list all eight neighbours,
with an infinite length where the neighbour is blocked or off the grid; its costs and
predecessors are, to the bit, those of the undirected Dijkstra over the graph of the edges
between free nodes, each stored once (the reference, built through COO here)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.sparse import coo_matrix, csr_matrix
from scipy.sparse.csgraph import dijkstra

from sass_bt.geometry import _grid_dijkstra, _grid_graph


def _through_coo(free: np.ndarray, h: float) -> csr_matrix:
    """The edges between free neighbours, each once at its lower node, COO to CSR."""
    ny, nx = free.shape
    index = np.arange(nx * ny).reshape(ny, nx)
    rows, cols, weights = [], [], []
    for (sy, sx), w in (
        ((0, 1), h),
        ((1, 0), h),
        ((1, 1), h * np.sqrt(2)),
        ((1, -1), h * np.sqrt(2)),
    ):
        ya, yb = slice(0, ny - sy), slice(sy, ny)
        xa, xb = (
            (slice(0, nx - sx), slice(sx, nx)) if sx >= 0 else (slice(-sx, nx), slice(0, nx + sx))
        )
        both = free[ya, xa] & free[yb, xb]
        rows.append(index[ya, xa][both])
        cols.append(index[yb, xb][both])
        weights.append(np.full(int(both.sum()), w))
    return coo_matrix(
        (np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))),
        shape=(nx * ny, nx * ny),
    ).tocsr()


def _same_search(free: np.ndarray, h: float, sources: list[int]) -> None:
    reference = _through_coo(free, h)
    for s in sources:
        want_cost, want_pred = dijkstra(
            reference, directed=False, indices=s, return_predecessors=True
        )
        cost, pred = _grid_dijkstra(free, h, s)
        assert cost.tobytes() == want_cost.tobytes()
        assert pred.tobytes() == want_pred.tobytes()
        assert pred.dtype == want_pred.dtype


@pytest.mark.parametrize("seed", range(40))
def test_random_masks_search_as_the_undirected_graph_does(seed: int) -> None:
    rng = np.random.default_rng(seed)
    ny, nx = (int(v) for v in rng.integers(1, 30, 2))
    free = rng.random((ny, nx)) < rng.uniform(0.3, 1.0)
    h = float(rng.uniform(0.5, 12.0))
    _same_search(free, h, np.flatnonzero(free.ravel())[:3].tolist())


@pytest.mark.parametrize("seed", range(12))
def test_grids_around_discs_search_as_the_undirected_graph_does(seed: int) -> None:
    # Mostly free grids with a few round holes, as the fields have: ties everywhere.
    rng = np.random.default_rng(100 + seed)
    ny, nx = (int(v) for v in rng.integers(20, 90, 2))
    yy, xx = np.mgrid[0:ny, 0:nx]
    free = np.ones((ny, nx), dtype=bool)
    for _ in range(int(rng.integers(1, 5))):
        cy, cx, r = rng.uniform(0, ny), rng.uniform(0, nx), rng.uniform(2, 12)
        free &= (yy - cy) ** 2 + (xx - cx) ** 2 >= r * r
    h = float(rng.choice([1.0, 2.5, 5.0, rng.uniform(0.5, 12.0)]))
    free_nodes = np.flatnonzero(free.ravel())
    _same_search(free, h, rng.choice(free_nodes, 3, replace=False).tolist())


def test_finite_entries_join_free_neighbours_only() -> None:
    free = np.array([[True, True, False], [True, False, True]])
    graph = _grid_graph(free, 2.0).tocoo()
    finite = np.isfinite(graph.data)
    edges = {
        (int(a), int(b)): float(w)
        for a, b, w in zip(graph.row[finite], graph.col[finite], graph.data[finite], strict=True)
    }
    # Row by row, right, down-left, down, down-right, up-left, up, up-right, left: 0-1, 0-3,
    # 1-3, 1-5 both ways (the blocked 2 and 4 are only left by edges nothing reaches: 2-1,
    # 2-5, 4-0, 4-1, 4-3, 4-5, which a search from a free node never scans).
    free_edges = {e: w for e, w in edges.items() if e[0] not in (2, 4)}
    d = 2.0 * np.sqrt(2)
    assert free_edges == {
        (0, 1): 2.0, (0, 3): 2.0, (1, 3): d, (1, 5): d,
        (1, 0): 2.0, (3, 0): 2.0, (3, 1): d, (5, 1): d,
    }  # fmt: skip
    assert all(b not in (2, 4) for a, b in edges)
    assert graph.shape == (6, 6) and len(graph.data) == 8 * 6


@pytest.mark.parametrize("shape", [(1, 1), (1, 5), (5, 1), (2, 2), (2, 7), (3, 3), (9, 4)])
def test_every_index_lies_in_the_grid_and_finite_ones_are_neighbours(shape: tuple) -> None:
    ny, nx = shape
    free = np.random.default_rng(ny * 31 + nx).random(shape) < 0.8
    graph = _grid_graph(free, 1.5)
    n = nx * ny
    assert np.array_equal(graph.indptr, np.arange(0, 8 * n + 1, 8))
    assert graph.indices.min() >= 0 and graph.indices.max() < n
    node = np.repeat(np.arange(n), 8)
    finite = np.isfinite(graph.data)
    dy = graph.indices[finite] // nx - node[finite] // nx
    dx = graph.indices[finite] % nx - node[finite] % nx
    assert set(zip(dy.tolist(), dx.tolist(), strict=True)) <= {
        (a, b) for a in (-1, 0, 1) for b in (-1, 0, 1) if (a, b) != (0, 0)
    }
    assert np.all(free.ravel()[graph.indices[finite]])
