"""A cost field's grid graph is built straight into CSR form: the very matrix (indices,
pointers, weights) that the same edges give through a COO matrix and ``tocsr()``, so every
Dijkstra over it, costs and predecessors, comes out the same."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.sparse import coo_matrix, csr_matrix
from scipy.sparse.csgraph import dijkstra

from sass_bt.geometry import _grid_graph


def _through_coo(free: np.ndarray, h: float) -> csr_matrix:
    """The graph as it was built before: each direction's edges, then COO to CSR."""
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


@pytest.mark.parametrize("seed", range(40))
def test_the_graph_is_the_coo_built_one(seed: int) -> None:
    rng = np.random.default_rng(seed)
    ny, nx = (int(v) for v in rng.integers(1, 30, 2))
    free = rng.random((ny, nx)) < rng.uniform(0.3, 1.0)
    h = float(rng.uniform(0.5, 12.0))
    want, got = _through_coo(free, h), _grid_graph(free, h)
    assert got.shape == want.shape
    for field in ("indptr", "indices", "data"):
        assert np.array_equal(getattr(got, field), getattr(want, field)), field
        assert getattr(got, field).dtype == getattr(want, field).dtype, field
    sources = np.flatnonzero(free.ravel())[:3]
    for s in sources.tolist():
        c1, p1 = dijkstra(want, directed=False, indices=s, return_predecessors=True)
        c2, p2 = dijkstra(got, directed=False, indices=s, return_predecessors=True)
        assert np.array_equal(c1, c2)
        assert np.array_equal(p1, p2)


def test_edges_join_free_neighbours_only() -> None:
    free = np.array([[True, True, False], [True, False, True]])
    graph = _grid_graph(free, 2.0).tocoo()
    edges = {
        (int(a), int(b)): float(w) for a, b, w in zip(graph.row, graph.col, graph.data, strict=True)
    }
    # 0-1 right, 0-3 down, 1-5 down-right; 1-3 down-left; nothing touches the blocked 2 and 4
    assert edges == {(0, 1): 2.0, (0, 3): 2.0, (1, 3): 2.0 * np.sqrt(2), (1, 5): 2.0 * np.sqrt(2)}
