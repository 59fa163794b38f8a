"""DCM (Alg. 1) and the communication graph: exact round and message counts, reproducible loss."""

from __future__ import annotations

import itertools

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import sparse

from sass_bt.comm import dcm as comm_dcm
from sass_bt.comm import graph as comm_graph


def _adjacency(g: nx.Graph) -> sparse.csr_array:
    nodes = sorted(g.nodes)
    if not nodes:
        return sparse.csr_array((0, 0), dtype=bool)
    return sparse.csr_array(nx.to_scipy_sparse_array(g, nodelist=nodes, dtype=bool))


def _nx_eccentricity(g: nx.Graph) -> np.ndarray:
    ecc = np.zeros(g.number_of_nodes(), dtype=np.int64)
    for members in nx.connected_components(g):
        for node, value in nx.eccentricity(g.subgraph(members)).items():
            ecc[node] = value
    return ecc


def _component_matrix(g: nx.Graph) -> np.ndarray:
    n = g.number_of_nodes()
    same = np.zeros((n, n), dtype=bool)
    for members in nx.connected_components(g):
        idx = np.array(sorted(members))
        same[np.ix_(idx, idx)] = True
    return same


def _two_components() -> nx.Graph:
    return nx.disjoint_union(nx.path_graph(3), nx.complete_graph(3))


KNOWN_GRAPHS = {
    "single": nx.empty_graph(1),
    "path5": nx.path_graph(5),
    "star": nx.star_graph(5),
    "ring6": nx.cycle_graph(6),
    "clique6": nx.complete_graph(6),
    "two-cliques-by-path": nx.barbell_graph(4, 2),
    "two-components": _two_components(),
    "isolated-trio": nx.empty_graph(3),
}


def _reference_dcm(
    g: nx.Graph,
    *,
    loss: float,
    rng: np.random.Generator | None,
    max_rounds: int,
    expected: np.ndarray,
    patience: int | None,
) -> dict[str, object]:
    """The documented semantics, one robot and one message at a time, with sets."""
    n = g.number_of_nodes()
    neighbours = [sorted(g.neighbors(i)) for i in range(n)]
    known = [{i} for i in range(n)]
    rounds = [0] * n
    stale = [0] * n
    gave_up = [False] * n
    last_lost: dict[tuple[int, int], bool] = {}
    messages = lost = retried = 0
    for _ in range(max_rounds):
        active = [i for i in range(n) if not gave_up[i] and len(known[i]) < expected[i]]
        if not active:
            break
        links = [(j, i) for i in active for j in neighbours[i]]  # receiver, then sender
        draws = np.ones(len(links))
        if loss > 0 and links:
            assert rng is not None
            draws = rng.random(len(links))
        start = [set(k) for k in known]
        for (j, i), u in zip(links, draws, strict=True):
            messages += 1
            dropped = bool(u < loss)
            retried += last_lost.get((j, i), False)
            last_lost[(j, i)] = dropped
            lost += dropped
            if not dropped:
                known[i] |= start[j]
        for i in active:
            rounds[i] += 1
            if len(known[i]) > len(start[i]):
                stale[i] = 0
            else:
                stale[i] += 1
                gave_up[i] = patience is not None and stale[i] >= patience
    knowledge = np.zeros((n, n), dtype=bool)
    for i, k in enumerate(known):
        knowledge[i, sorted(k)] = True
    return {
        "knowledge": knowledge,
        "rounds": np.array(rounds, dtype=np.int64),
        "messages": messages,
        "lost": lost,
        "retried": retried,
    }


# -- the communication graph ---------------------------------------------------------------


def _brute_unit_disk(points: np.ndarray, ranges: np.ndarray) -> np.ndarray:
    n = len(points)
    dense = np.zeros((n, n), dtype=bool)
    for i, j in itertools.combinations(range(n), 2):
        d = np.sqrt(((points[i] - points[j]) ** 2).sum())
        dense[i, j] = dense[j, i] = d <= min(ranges[i], ranges[j])
    return dense


@pytest.mark.parametrize("seed", range(6))
def test_unit_disk_graph_matches_brute_force(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 80))
    points = rng.random((n, int(rng.integers(1, 4)))) * 10.0
    ranges = rng.random(n) * 4.0
    got = comm_graph.unit_disk_graph(points, ranges)
    assert got.shape == (n, n)
    np.testing.assert_array_equal(got.toarray(), _brute_unit_disk(points, ranges))


def test_unit_disk_graph_scalar_range_and_link_needs_both_ends() -> None:
    points = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 4.0]])
    scalar = comm_graph.unit_disk_graph(points, 4.0).toarray()
    np.testing.assert_array_equal(scalar, _brute_unit_disk(points, np.full(3, 4.0)))
    assert scalar[0, 1] and scalar[1, 2] and not scalar[0, 2]
    # Robot 0 reaches robot 1 but robot 1 does not reach back: no link.
    asymmetric = comm_graph.unit_disk_graph(points, np.array([10.0, 2.0, 10.0])).toarray()
    assert not asymmetric[0, 1] and not asymmetric[1, 0] and asymmetric[0, 2]


@pytest.mark.parametrize("n", [0, 1])
def test_unit_disk_graph_tiny(n: int) -> None:
    got = comm_graph.unit_disk_graph(np.zeros((n, 2)), 1.0)
    assert got.shape == (n, n) and got.nnz == 0


def test_unit_disk_graph_rejects_negative_range() -> None:
    with pytest.raises(ValueError, match="non-negative"):
        comm_graph.unit_disk_graph(np.zeros((3, 2)), np.array([1.0, -1.0, 1.0]))


@pytest.mark.parametrize("name", sorted(KNOWN_GRAPHS))
def test_eccentricities_match_networkx(name: str) -> None:
    g = KNOWN_GRAPHS[name]
    got = comm_graph.eccentricities(_adjacency(g))
    np.testing.assert_array_equal(got, _nx_eccentricity(g))


def test_components_symmetric_fast_path_agrees() -> None:
    g = nx.disjoint_union_all([nx.path_graph(4), nx.complete_graph(3), nx.empty_graph(2)])
    adj = comm_graph.as_adjacency(_adjacency(g))
    for labels in (comm_graph.components(adj), comm_graph.components(adj, symmetric=True)):
        same = labels[:, None] == labels[None, :]
        np.testing.assert_array_equal(same, _component_matrix(g))


def test_as_adjacency_drops_self_loops_and_zeros() -> None:
    dense = np.array([[1, 1, 0], [1, 0, 0], [0, 0, 1]])
    adj = comm_graph.as_adjacency(dense)
    np.testing.assert_array_equal(adj.toarray(), [[0, 1, 0], [1, 0, 0], [0, 0, 0]])


# -- DCM without loss: exact counts --------------------------------------------------------


@pytest.mark.parametrize("name", sorted(KNOWN_GRAPHS))
def test_lossless_rounds_are_eccentricities(name: str) -> None:
    g = KNOWN_GRAPHS[name]
    ecc = _nx_eccentricity(g)
    degree = np.array([g.degree(i) for i in range(g.number_of_nodes())])
    result = comm_dcm.dcm(_adjacency(g))
    np.testing.assert_array_equal(result.rounds, ecc)
    assert result.total_rounds == max(
        nx.diameter(g.subgraph(c)) for c in nx.connected_components(g)
    )
    assert result.messages == int((ecc * degree).sum())
    assert result.lost == 0 and result.retried == 0
    np.testing.assert_array_equal(result.knowledge, _component_matrix(g))
    assert result.complete.all() and result.equilibrium


def test_lossless_large_clique_closed_form() -> None:
    n = 300
    dense = ~np.eye(n, dtype=bool)
    result = comm_dcm.dcm(sparse.csr_array(dense))
    assert result.total_rounds == 1 and (result.rounds == 1).all()
    assert result.messages == n * (n - 1)
    assert result.knowledge.all() and result.equilibrium


def test_clique_fast_path_matches_round_by_round_loop() -> None:
    # A loss of 1e-300 never drops a message but forces the general loop.
    g = nx.disjoint_union_all([nx.complete_graph(5), nx.complete_graph(2), nx.empty_graph(1)])
    adj = _adjacency(g)
    for expected in (None, np.full(8, 8)):
        fast = comm_dcm.dcm(adj, expected=expected)
        slow = comm_dcm.dcm(adj, expected=expected, loss=1e-300, rng=np.random.default_rng(0))
        np.testing.assert_array_equal(fast.knowledge, slow.knowledge)
        np.testing.assert_array_equal(fast.rounds, slow.rounds)
        assert (fast.messages, fast.lost, fast.equilibrium) == (
            slow.messages,
            slow.lost,
            slow.equilibrium,
        )


def test_empty_swarm() -> None:
    result = comm_dcm.dcm(sparse.csr_array((0, 0), dtype=bool))
    assert result.knowledge.shape == (0, 0) and result.total_rounds == 0
    assert result.messages == 0 and result.equilibrium


def test_max_rounds_zero_exchanges_nothing() -> None:
    result = comm_dcm.dcm(_adjacency(nx.path_graph(4)), max_rounds=0)
    np.testing.assert_array_equal(result.knowledge, np.eye(4, dtype=bool))
    assert result.total_rounds == 0 and result.messages == 0 and not result.complete.any()


def test_max_rounds_cuts_a_long_path_short() -> None:
    result = comm_dcm.dcm(_adjacency(nx.path_graph(10)), max_rounds=4)
    np.testing.assert_array_equal(result.rounds, np.minimum(_nx_eccentricity(nx.path_graph(10)), 4))
    assert not result.equilibrium
    # Robot 0 heard exactly the robots within 4 hops.
    np.testing.assert_array_equal(result.knowledge[0], np.arange(10) <= 4)


# -- partitions: patience ------------------------------------------------------------------


def test_partition_with_roster_size_gives_up_through_patience() -> None:
    g = _two_components()
    n = g.number_of_nodes()
    ecc = _nx_eccentricity(g)
    result = comm_dcm.dcm(_adjacency(g), expected=np.full(n, n), patience=3)
    np.testing.assert_array_equal(result.rounds, ecc + 3)
    assert not result.complete.any() and not result.equilibrium
    np.testing.assert_array_equal(result.knowledge, _component_matrix(g))


def test_partition_without_patience_runs_to_max_rounds() -> None:
    g = nx.disjoint_union(nx.path_graph(3), nx.empty_graph(1))
    result = comm_dcm.dcm(_adjacency(g), expected=4, patience=None, max_rounds=7)
    np.testing.assert_array_equal(result.rounds, [7, 7, 7, 7])
    assert result.total_rounds == 7 and not result.complete.any()


# -- DCM with loss: reproducible and bounded -----------------------------------------------


def _result_tuple(result: comm_dcm.DCMResult) -> tuple[object, ...]:
    return (
        result.knowledge.tobytes(),
        result.rounds.tobytes(),
        result.total_rounds,
        result.messages,
        result.lost,
        result.retried,
    )


def test_loss_is_reproducible_for_a_seed() -> None:
    adj = _adjacency(nx.barbell_graph(5, 3))
    first = comm_dcm.dcm(adj, loss=0.3, rng=np.random.default_rng(7))
    again = comm_dcm.dcm(adj, loss=0.3, rng=np.random.default_rng(7))
    np.testing.assert_array_equal(first.knowledge, again.knowledge)
    np.testing.assert_array_equal(first.rounds, again.rounds)
    assert _result_tuple(first) == _result_tuple(again)
    others = {
        _result_tuple(comm_dcm.dcm(adj, loss=0.3, rng=np.random.default_rng(seed)))
        for seed in range(8, 14)
    }
    assert others - {_result_tuple(first)}, "different seeds should give different runs"


def test_loss_still_ends_and_counts_drops_and_retries() -> None:
    g = nx.connected_watts_strogatz_graph(40, 4, 0.2, seed=3)
    adj = _adjacency(g)
    degree = np.diff(adj.indptr)
    result = comm_dcm.dcm(adj, loss=0.3, rng=np.random.default_rng(1), max_rounds=50)
    assert result.total_rounds <= 50
    assert result.lost > 0 and result.retried > 0
    assert result.retried <= result.lost <= result.messages
    assert result.messages == int((result.rounds * degree).sum())
    assert result.total_rounds >= nx.diameter(g)


@pytest.mark.parametrize("chunk", [1, 3, 7])
@pytest.mark.parametrize(
    "g",
    [nx.gnp_random_graph(30, 0.5, seed=2), nx.path_graph(12), nx.cycle_graph(9)],
    ids=["gnp30", "path12", "ring9"],
)
def test_chunked_merge_matches_reference(
    monkeypatch: pytest.MonkeyPatch, chunk: int, g: nx.Graph
) -> None:
    # Dense rounds are merged in chunks; a tiny chunk makes a small graph take that path.
    n = g.number_of_nodes()
    adj = _adjacency(g)
    monkeypatch.setattr(comm_dcm, "_CHUNK", chunk)
    for loss in (0.0, 0.2):
        chunked = comm_dcm.dcm(adj, loss=loss, rng=np.random.default_rng(5))
        reference = _reference_dcm(
            g,
            loss=loss,
            rng=np.random.default_rng(5),
            max_rounds=50,
            expected=np.full(n, n),
            patience=3,
        )
        np.testing.assert_array_equal(chunked.knowledge, reference["knowledge"])
        np.testing.assert_array_equal(chunked.rounds, reference["rounds"])
        assert chunked.messages == reference["messages"]


def test_loss_with_patience_none_either_completes_or_hits_the_bound() -> None:
    adj = _adjacency(nx.path_graph(8))
    result = comm_dcm.dcm(adj, loss=0.5, rng=np.random.default_rng(0), patience=None)
    done_or_bounded = result.complete | (result.rounds == 50)
    assert done_or_bounded.all()


@settings(max_examples=60, deadline=None)
@given(
    n=st.integers(1, 9),
    data=st.data(),
    loss=st.sampled_from([0.0, 0.2, 0.5]),
    seed=st.integers(0, 2**32 - 1),
    patience=st.sampled_from([None, 1, 3]),
    roster=st.booleans(),
)
def test_matches_reference_and_knowledge_travels_along_edges(
    n: int,
    data: st.DataObject,
    loss: float,
    seed: int,
    patience: int | None,
    roster: bool,
) -> None:
    pairs = list(itertools.combinations(range(n), 2))
    chosen = data.draw(st.lists(st.booleans(), min_size=len(pairs), max_size=len(pairs)))
    g = nx.empty_graph(n)
    g.add_edges_from(p for p, keep in zip(pairs, chosen, strict=True) if keep)
    sizes = _component_matrix(g).sum(axis=1)
    expected = np.full(n, n) if roster else sizes
    max_rounds = 12

    result = comm_dcm.dcm(
        _adjacency(g),
        loss=loss,
        rng=np.random.default_rng(seed),
        max_rounds=max_rounds,
        expected=expected if roster else None,
        patience=patience,
    )
    reference = _reference_dcm(
        g,
        loss=loss,
        rng=np.random.default_rng(seed),
        max_rounds=max_rounds,
        expected=expected,
        patience=patience,
    )
    np.testing.assert_array_equal(result.knowledge, reference["knowledge"])
    np.testing.assert_array_equal(result.rounds, reference["rounds"])
    assert result.messages == reference["messages"]
    assert result.lost == reference["lost"]
    assert result.retried == reference["retried"]

    # Information only moves along edges, one hop a round.
    hops = dict(nx.all_pairs_shortest_path_length(g))
    for i, j in zip(*np.nonzero(result.knowledge), strict=True):
        assert j in hops[i] and hops[i][j] <= result.rounds[i]
    assert result.knowledge.diagonal().all()
    np.testing.assert_array_equal(result.complete, result.knowledge.sum(axis=1) >= expected)
    assert result.total_rounds <= max_rounds


# -- contract ------------------------------------------------------------------------------


def test_dense_input_and_self_loops_are_accepted() -> None:
    dense = nx.to_numpy_array(nx.path_graph(4), dtype=int) + np.eye(4, dtype=int)
    result = comm_dcm.dcm(dense)
    np.testing.assert_array_equal(result.rounds, _nx_eccentricity(nx.path_graph(4)))


def test_result_arrays_are_read_only() -> None:
    result = comm_dcm.dcm(_adjacency(nx.path_graph(3)))
    with pytest.raises(ValueError):
        result.knowledge[0, 2] = False
    with pytest.raises(ValueError):
        result.rounds[0] = 0


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"loss": 0.1}, "rng"),
        ({"loss": 1.0, "rng": np.random.default_rng(0)}, "loss"),
        ({"loss": -0.1}, "loss"),
        ({"max_rounds": -1}, "max_rounds"),
        ({"patience": 0}, "patience"),
        ({"expected": np.array([1, 2, 9])}, "expected"),
        ({"expected": np.array([0, 2, 3])}, "expected"),
        ({"expected": np.array([1.5, 2, 3])}, "integers"),
    ],
)
def test_rejects_bad_options(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        comm_dcm.dcm(_adjacency(nx.path_graph(3)), **kwargs)  # type: ignore[arg-type]
