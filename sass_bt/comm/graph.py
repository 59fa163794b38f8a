"""The communication graph: who can hear whom, and how far information must travel.

Robots talk only to neighbours within radio range (SPEC §4). A link needs both ends to reach
each other, so the edge i–j exists iff ``|p_i - p_j| <= min(range_i, range_j)``. The hop
eccentricity of a robot is the number of DCM rounds it needs without loss, which is why it is
exposed here as the reference the DCM tests compare against.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import sparse
from scipy.sparse import csgraph
from scipy.spatial import cKDTree

if TYPE_CHECKING:
    import networkx

__all__ = [
    "as_adjacency",
    "communication_graph",
    "components",
    "eccentricities",
    "equilibrium_bound",
    "equilibrium_rounds",
    "groups",
    "to_networkx",
    "unit_disk_graph",
]


def unit_disk_graph(positions: ArrayLike, ranges: ArrayLike | float) -> sparse.csr_array:
    """Symmetric boolean adjacency of the unit-disk graph of ``positions`` (shape ``(n, d)``).

    ``ranges`` is one radio range for everyone or one per robot. A k-d tree finds the candidate
    pairs within the largest range, so the cost grows with the number of links, not with n².
    """
    points = np.asarray(positions, dtype=float)
    if points.ndim == 1:
        points = points.reshape(-1, 1) if points.size else points.reshape(0, 1)
    if points.ndim != 2:
        raise ValueError(f"positions must have shape (n, d), got {points.shape}")
    n = points.shape[0]
    radii = np.broadcast_to(np.asarray(ranges, dtype=float), (n,)) if n else np.zeros(0)
    if np.isnan(radii).any() or (radii < 0).any():
        raise ValueError("ranges must be non-negative numbers")
    if not np.isfinite(points).all():
        raise ValueError("positions must be finite")
    if n < 2:
        return sparse.csr_array((n, n), dtype=bool)
    if _fits_in_range(points, radii):
        return _complete_graph(n)

    # Query slightly beyond the largest range so that the exact test below, not the tree's own
    # rounding, decides the boundary cases.
    reach = float(radii.max())
    reach = reach * (1.0 + 1e-9) + 1e-12 if np.isfinite(reach) else np.inf
    pairs = cKDTree(points).query_pairs(r=reach, output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    distance = np.sqrt(((points[i] - points[j]) ** 2).sum(axis=1))
    keep = distance <= np.minimum(radii[i], radii[j])
    i, j = i[keep], j[keep]
    rows = np.concatenate([i, j])
    cols = np.concatenate([j, i])
    data = np.ones(rows.size, dtype=bool)
    return sparse.csr_array((data, (rows, cols)), shape=(n, n))


def _fits_in_range(points: NDArray[np.float64], radii: NDArray[np.float64]) -> bool:
    """True when every pair is linked: the bounding box's diagonal is within every range.

    Floating-point subtraction, squaring, summing and the square root are monotone, so no
    computed pair distance exceeds the computed diagonal: the shortcut is exact. Up to
    :data:`_FEW_POINTS` points it is worked out on Python floats (numpy's cost per call
    would be most of it), with the same answer to the bit.
    """
    if 0 < len(points) <= _FEW_POINTS:
        return _fits_in_range_lists(points.tolist(), radii.tolist())
    return _fits_in_range_arrays(points, radii)


def _fits_in_range_arrays(points: NDArray[np.float64], radii: NDArray[np.float64]) -> bool:
    """:func:`_fits_in_range` on arrays (for many points, and as the reference)."""
    span = points.max(axis=0) - points.min(axis=0)
    return bool(np.sqrt((span**2).sum()) <= radii.min())


def _fits_in_range_lists(points: list[list[float]], radii: list[float]) -> bool:
    """:func:`_fits_in_range_arrays` on Python floats: the same subtractions, squares, sum
    and square root in the same order (numpy squares an array ``** 2`` as ``x * x``)."""
    xs = [p[0] for p in points]
    ys = [p[1] for p in points]
    sx, sy = max(xs) - min(xs), max(ys) - min(ys)
    return math.sqrt(sx * sx + sy * sy) <= min(radii)


_FEW_POINTS = 32
"""Up to this many points, :func:`_fits_in_range_lists` answers faster than the arrays."""


def _complete_graph(n: int) -> sparse.csr_array:
    """The canonical CSR form of the complete graph on ``n`` nodes (no self-loops)."""
    indptr = np.arange(0, n * (n - 1) + 1, n - 1, dtype=np.intp)
    indices = np.nonzero(~np.eye(n, dtype=bool))[1].astype(np.intp, copy=False)
    graph = sparse.csr_array(
        (np.ones(indices.size, dtype=bool), indices, indptr), shape=(n, n), copy=False
    )
    graph.has_canonical_format = True
    return graph


def as_adjacency(adjacency: ArrayLike | sparse.sparray | sparse.spmatrix) -> sparse.csr_array:
    """Canonical boolean CSR form: sorted indices, no duplicates, no zeros, no self-loops.

    Symmetry is a precondition, not checked: checking it costs more than a DCM exchange.
    """
    graph = adjacency if isinstance(adjacency, sparse.csr_array) else sparse.csr_array(adjacency)
    if graph.ndim != 2 or graph.shape[0] != graph.shape[1]:
        raise ValueError(f"adjacency must be square, got shape {graph.shape}")
    if graph.dtype != np.bool_:
        graph = graph.astype(bool)  # drops explicit zeros' meaning; eliminated below
    copied = False
    if not graph.has_canonical_format:
        graph = graph.copy()
        copied = True
        graph.sum_duplicates()
    if graph.nnz and not graph.data.all():
        if not copied:
            graph = graph.copy()
            copied = True
        graph.eliminate_zeros()
    n = graph.shape[0]
    if graph.nnz:
        rows = np.repeat(np.arange(n), np.diff(graph.indptr))
        loops = rows == graph.indices
        if loops.any():
            keep = ~loops
            kept_rows = rows[keep]
            indptr = np.zeros(n + 1, dtype=graph.indptr.dtype)
            np.cumsum(np.bincount(kept_rows, minlength=n), out=indptr[1:])
            graph = sparse.csr_array((graph.data[keep], graph.indices[keep], indptr), shape=(n, n))
    return graph


def components(
    adjacency: ArrayLike | sparse.sparray | sparse.spmatrix, *, symmetric: bool = False
) -> NDArray[np.int32]:
    """Connected-component label of each robot (labels are 0..k-1).

    ``symmetric=True`` promises a canonical symmetric graph without self-loops (what
    ``as_adjacency`` returns for an undirected graph). It is then labelled without building the
    transpose, which is most of the cost: this runs once per DCM exchange, i.e. every tick.
    A small graph (:data:`SMALL_GRAPH`) is labelled in Python, with scipy's numbering.
    """
    graph = adjacency if isinstance(adjacency, sparse.csr_array) else sparse.csr_array(adjacency)
    n = graph.shape[0]
    if n == 0:
        return np.zeros(0, dtype=np.int32)
    if not symmetric:
        if graph.nnz == n * (n - 1) and graph.has_canonical_format and _loop_free(graph):
            return np.zeros(n, dtype=np.int32)  # every off-diagonal link, each once
    elif graph.nnz == n * (n - 1):  # complete graph: the paper's fully connected runs
        return np.zeros(n, dtype=np.int32)
    if n + graph.nnz <= SMALL_GRAPH:
        rows = np.repeat(np.arange(n), np.diff(graph.indptr)).tolist()
        cols = graph.indices.tolist()
        # scipy's strong components of a graph that breaks the promise are not its
        # components: such a graph (a caller's mistake) goes to scipy as before
        if not symmetric or _symmetric(rows, cols):
            return np.array(_labels(n, rows, cols), dtype=np.int32)
    if not symmetric:
        _, labels = csgraph.connected_components(graph, directed=False)
        return labels.astype(np.int32, copy=False)
    # On a symmetric graph the strong components are the components. A float csr_matrix is
    # what csgraph works on internally, so handing it one skips a validating copy.
    weights = sparse.csr_matrix(
        (np.ones(graph.nnz), graph.indices, graph.indptr), shape=graph.shape
    )
    _, labels = csgraph.connected_components(weights, directed=True, connection="strong")
    return labels.astype(np.int32, copy=False)


SMALL_GRAPH = 1000
"""Nodes plus stored links up to which :func:`components` labels in Python: scipy's call
costs 200–450 µs whatever the size, more than a union-find over a 20-robot fleet."""


def _labels(n: int, rows: list[int], cols: list[int]) -> list[int]:
    """Component labels by union-find over the links ``rows[k]``–``cols[k]``, numbered as
    scipy numbers them: in the order of each component's smallest member."""
    parent = list(range(n))
    for i, j in zip(rows, cols, strict=True):
        while parent[i] != i:
            parent[i] = i = parent[parent[i]]
        while parent[j] != j:
            parent[j] = j = parent[parent[j]]
        if i < j:
            parent[j] = i  # the smaller root stays: a root is its set's smallest member
        elif j < i:
            parent[i] = j
    labels = [0] * n
    count = 0
    for k in range(n):
        root = k
        while parent[root] != root:
            root = parent[root]
        if root == k:  # a root is its component's smallest member: met before the rest
            labels[k] = count
            count += 1
        else:
            labels[k] = labels[root]
    return labels


def _symmetric(rows: list[int], cols: list[int]) -> bool:
    links = set(zip(rows, cols, strict=True))
    return all((j, i) in links for i, j in links)


def _loop_free(graph: sparse.csr_array) -> bool:
    rows = np.repeat(np.arange(graph.shape[0]), np.diff(graph.indptr))
    return not bool((rows == graph.indices).any())


def eccentricities(adjacency: ArrayLike | sparse.sparray | sparse.spmatrix) -> NDArray[np.int64]:
    """Hop eccentricity of each robot within its own component (0 for an isolated robot).

    A clique component (every member adjacent to every other) is answered without a search,
    because the paper's runs are fully connected and n = 1000 then has a million links.
    """
    graph = as_adjacency(adjacency)
    n = graph.shape[0]
    ecc = np.zeros(n, dtype=np.int64)
    if n == 0:
        return ecc
    labels = components(graph, symmetric=True)
    sizes = np.bincount(labels)
    degree = np.diff(graph.indptr)
    is_clique = np.bincount(labels, weights=degree != sizes[labels] - 1) == 0
    for label in np.flatnonzero(sizes > 1):
        members = np.flatnonzero(labels == label)
        if is_clique[label]:
            ecc[members] = 1
            continue
        sub = graph[members][:, members]
        hops = csgraph.shortest_path(sub, directed=False, unweighted=True)
        ecc[members] = hops.max(axis=1).astype(np.int64)
    return ecc


def groups(n: int, pairs: ArrayLike, *, min_size: int = 1) -> list[NDArray[np.intp]]:
    """The connected sets of at least ``min_size`` members of the graph on ``0 … n−1`` whose
    edges are ``pairs``: each set ascending, the list by smallest member.

    The one connected-components routine (:func:`components`: scipy's, or below
    :data:`SMALL_GRAPH` the same labels by union-find) for every graph given as pairs, e.g.
    conflict sets.
    """
    edges = np.asarray(pairs, dtype=np.intp).reshape(-1, 2)
    if len(edges) and (edges.min() < 0 or edges.max() >= n):
        raise ValueError(f"pair index out of range 0..{n - 1}")
    if n == 0:
        return []
    linked = edges[:, 0] != edges[:, 1]
    if n <= 2 or not linked.any():
        # No link, or two nodes (linked iff an edge joins them): the answer needs no graph,
        # and most conflict sets are this small (scipy's call costs ~100x a tiny answer).
        whole = n == 2 and bool(linked.any())
        if not whole and min_size > 1:
            return []  # only single nodes, all too small
        sets = [np.arange(n, dtype=np.intp)] if whole else [np.array([k]) for k in range(n)]
        return [members.astype(np.intp) for members in sets if len(members) >= min_size]
    if n + 2 * len(edges) <= SMALL_GRAPH:
        members: list[list[int]] = [[] for _ in range(n)]
        for k, label in enumerate(_labels(n, edges[:, 0].tolist(), edges[:, 1].tolist())):
            members[label].append(k)
        return [np.array(m, dtype=np.intp) for m in members if m and len(m) >= min_size]
    adjacency = sparse.csr_array(
        (np.ones(len(edges), dtype=bool), (edges[:, 0], edges[:, 1])), shape=(n, n)
    )
    labels = components(adjacency)
    order = np.argsort(labels, kind="stable")
    sizes = np.bincount(labels)
    sets = np.split(order, np.cumsum(sizes)[:-1])
    # scipy numbers components in order of their smallest member; say so, not assume it.
    sets.sort(key=lambda members: int(members[0]))
    return [members for members in sets if len(members) >= min_size]


# --------------------------------------------------------------------------- networkx


def to_networkx(
    adjacency: ArrayLike | sparse.sparray | sparse.spmatrix,
    *,
    positions: ArrayLike | None = None,
    ids: Sequence[int] | None = None,
) -> networkx.Graph:
    """The graph as a :class:`networkx.Graph`, for analysis and drawing.

    Row ``k`` of ``adjacency`` is node ``ids[k]`` (robot ids ``1 … n`` by default), with
    its ``pos`` attribute where ``positions`` are given (``networkx.draw`` takes them as
    ``pos=nx.get_node_attributes(g, "pos")``); one edge per link.
    """
    import networkx as nx

    graph = as_adjacency(adjacency)
    n = graph.shape[0]
    names = list(range(1, n + 1)) if ids is None else [int(i) for i in ids]
    if len(names) != n:
        raise ValueError(f"{len(names)} ids for {n} nodes")
    g = nx.Graph()
    if positions is None:
        g.add_nodes_from(names)
    else:
        pts = np.asarray(positions, dtype=float).reshape(n, -1)
        g.add_nodes_from(
            (name, {"pos": tuple(float(x) for x in pts[k])}) for k, name in enumerate(names)
        )
    upper = sparse.triu(graph, k=1).tocoo()
    g.add_edges_from(
        (names[i], names[j]) for i, j in zip(upper.row.tolist(), upper.col.tolist(), strict=True)
    )
    return g


def communication_graph(
    positions: ArrayLike, ranges: ArrayLike | float, *, ids: Sequence[int] | None = None
) -> networkx.Graph:
    """Who can hear whom (:func:`unit_disk_graph`) as a :class:`networkx.Graph`."""
    return to_networkx(unit_disk_graph(positions, ranges), positions=positions, ids=ids)


def equilibrium_rounds(g: networkx.Graph) -> dict[Hashable, int]:
    """DCM rounds each robot needs to reach information equilibrium without loss: its hop
    eccentricity within its component (0 for a robot alone).

    Each round carries a datum one hop further, so the datum of the farthest robot arrives
    after exactly that many rounds; with loss a robot needs at least as many.
    """
    import networkx as nx

    out: dict[Hashable, int] = {}
    for nodes in nx.connected_components(g):
        if len(nodes) == 1:
            out[next(iter(nodes))] = 0
        else:
            out.update(nx.eccentricity(g.subgraph(nodes)))
    return out


def equilibrium_bound(g: networkx.Graph) -> int:
    """Rounds a lossless DCM exchange over ``g`` lasts: the largest component diameter."""
    return max(equilibrium_rounds(g).values(), default=0)
