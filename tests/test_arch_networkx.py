"""The communication graph as networkx sees it, and the DCM bound computed from it."""

from __future__ import annotations

from pathlib import Path

import networkx as nx
import numpy as np
import pytest

import sass_bt
from sass_bt.comm.dcm import dcm
from sass_bt.comm.graph import (
    communication_graph,
    equilibrium_bound,
    equilibrium_rounds,
    to_networkx,
    unit_disk_graph,
)

ROOT = Path(__file__).resolve().parent.parent


def _connected_swarm(seed: int) -> tuple[np.ndarray, float]:
    """Random positions and the smallest radio range that keeps them connected."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(5, 40))
    pos = rng.uniform(0.0, 500.0, size=(n, 2))
    full = nx.Graph()
    for i in range(n):
        for j in range(i + 1, n):
            full.add_edge(i, j, weight=float(np.hypot(*(pos[i] - pos[j]))))
    longest = max(d["weight"] for _, _, d in nx.minimum_spanning_edges(full, data=True))
    return pos, longest * 1.0001


def test_to_networkx_keeps_nodes_links_and_positions() -> None:
    pos = np.array([[0.0, 0.0], [10.0, 0.0], [20.0, 0.0], [100.0, 0.0]])
    g = communication_graph(pos, 12.0, ids=[4, 5, 6, 7])
    assert sorted(g.nodes) == [4, 5, 6, 7]
    assert sorted(tuple(sorted(e)) for e in g.edges) == [(4, 5), (5, 6)]
    assert g.nodes[6]["pos"] == (20.0, 0.0)
    plain = to_networkx(unit_disk_graph(pos, 12.0))
    assert sorted(plain.nodes) == [1, 2, 3, 4] and "pos" not in plain.nodes[1]
    with pytest.raises(ValueError, match="ids"):
        to_networkx(unit_disk_graph(pos, 12.0), ids=[1, 2])


@pytest.mark.parametrize("seed", range(10))
def test_lossless_dcm_takes_exactly_the_eccentricity_bound(seed: int) -> None:
    pos, reach = _connected_swarm(seed)
    g = communication_graph(pos, reach)
    assert nx.is_connected(g)
    res = dcm(unit_disk_graph(pos, reach), max_rounds=1000)
    bound = equilibrium_rounds(g)
    assert res.equilibrium
    assert res.rounds.tolist() == [bound[k + 1] for k in range(len(pos))]
    assert res.total_rounds == equilibrium_bound(g) == nx.diameter(g)


@pytest.mark.parametrize("seed", range(5))
def test_lossy_dcm_needs_at_least_the_bound(seed: int) -> None:
    pos, reach = _connected_swarm(seed)
    g = communication_graph(pos, reach)
    rng = np.random.default_rng(seed)
    res = dcm(unit_disk_graph(pos, reach), loss=0.3, rng=rng, max_rounds=1000, patience=1000)
    bound = equilibrium_rounds(g)
    assert res.equilibrium
    assert all(res.rounds[k] >= bound[k + 1] for k in range(len(pos)))
    assert res.total_rounds >= equilibrium_bound(g)


def test_isolated_robots_need_no_round() -> None:
    g = communication_graph(np.array([[0.0, 0.0], [50.0, 0.0], [60.0, 0.0]]), 15.0)
    assert equilibrium_rounds(g) == {1: 0, 2: 1, 3: 1}
    assert equilibrium_bound(nx.Graph()) == 0


def test_a_result_gives_the_graph_of_any_recorded_tick() -> None:
    result = sass_bt.run(ROOT / "scenarios" / "static.yaml")
    first, last = result.communication_graph(tick=0), result.communication_graph()
    n = len(result.trace.positions[0])
    assert sorted(first.nodes) == list(range(1, n + 1))
    assert first.nodes[1]["pos"] == pytest.approx(tuple(result.trace.positions[0][0]))
    ref = unit_disk_graph(result.trace.positions[-1], result.scenario.comm.range)
    assert last.number_of_edges() == ref.nnz // 2
    with pytest.raises(ValueError, match="not in the trace"):
        result.communication_graph(tick=10**6)
