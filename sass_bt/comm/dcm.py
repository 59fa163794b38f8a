"""The Distributed Communication Mechanism (paper Alg. 1), vectorised for a whole swarm.

Each robot starts with its own datum and keeps merging its neighbours' sets until it holds as
many data as it expects: *information equilibrium*. The exchange is simulated here in
synchronous rounds for all robots at once, because it runs every simulation tick and a
per-robot Python loop would dominate the tick (STYLE.md §8).

Semantics (a "pull" reading of Alg. 1):

* Robot ``i`` is *active* in round ``r`` while it holds fewer than ``expected[i]`` data, has not
  given up, and ``r <= max_rounds``. Once inactive it stays inactive, but it keeps answering.
* In a round every active robot receives one message from each neighbour carrying that
  neighbour's set as it was at the start of the round, and merges it.
* Each message is lost independently with probability ``loss``. The draws are one
  ``rng.random(m)`` call per round, one uniform per attempted message, ordered by receiver id
  and then sender id; a message is lost iff its uniform is below ``loss``. Nothing is drawn
  when ``loss == 0`` or no message is attempted, so a seed reproduces a run bit for bit.
* A robot gives up after ``patience`` consecutive active rounds in which it learned nothing;
  that is how a robot cut off from part of its roster stops instead of hanging.

Without loss robot ``i`` is active for exactly its hop eccentricity, and the exchange lasts the
component's diameter.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import sparse

from . import graph as comm_graph

__all__ = ["DCMResult", "dcm"]

_WORD = 64
_CHUNK = 1 << 14  # messages merged at once; 16k × words × 8 B stays in cache


@dataclass(frozen=True, eq=False)
class DCMResult:
    """What every robot knew when the exchange ended, and what the exchange cost.

    ``knowledge[i, j]``: robot ``i`` holds robot ``j``'s datum. ``rounds[i]``: rounds robot
    ``i`` was active (each costs it 0.01 % battery; the caller charges it). ``messages`` counts
    attempts, ``lost`` the dropped ones, ``retried`` the attempts on a link whose previous
    attempt in this exchange was lost. ``complete[i]``: robot ``i`` holds ``expected[i]`` data.
    ``equilibrium``: everyone is complete and all members of a component hold the same set.
    Arrays are read-only so a result can be shared between robots safely.
    """

    knowledge: NDArray[np.bool_]
    rounds: NDArray[np.int64]
    total_rounds: int
    messages: int
    lost: int
    retried: int
    complete: NDArray[np.bool_]
    equilibrium: bool


def dcm(
    adjacency: ArrayLike | sparse.sparray | sparse.spmatrix,
    *,
    loss: float = 0.0,
    rng: np.random.Generator | None = None,
    max_rounds: int = 50,
    expected: ArrayLike | None = None,
    patience: int | None = 3,
) -> DCMResult:
    """Run one DCM exchange over a symmetric adjacency (sparse or dense, n×n).

    ``expected`` defaults to the size of each robot's component; pass the roster size when the
    robots cannot know the graph is partitioned. ``patience=None`` never gives up, so such a
    robot runs until ``max_rounds``.
    """
    loss = float(loss)
    if not 0.0 <= loss < 1.0:
        raise ValueError(f"loss must satisfy 0 <= loss < 1, got {loss}")
    random = None
    if loss > 0.0:
        if rng is None:
            raise ValueError("loss > 0 needs an rng (numpy.random.Generator) to be reproducible")
        random = rng.random
    if int(max_rounds) != max_rounds or max_rounds < 0:
        raise ValueError(f"max_rounds must be a non-negative integer, got {max_rounds}")
    max_rounds = int(max_rounds)
    if patience is not None and (int(patience) != patience or patience < 1):
        raise ValueError(f"patience must be a positive integer or None, got {patience}")

    adj = comm_graph.as_adjacency(adjacency)
    n = adj.shape[0]
    labels = comm_graph.components(adj, symmetric=True)
    sizes = np.bincount(labels)
    need = _expected(expected, sizes[labels], n)

    indptr = adj.indptr.astype(np.int64, copy=False)
    senders = adj.indices
    degree = np.diff(indptr)
    bits = _one_hot(n)
    count = np.ones(n, dtype=np.int64)
    rounds = np.zeros(n, dtype=np.int64)

    # Closed form wherever no message can be lost: a clique without loss (everyone hears
    # everyone in round 1) and an isolated robot (it hears no one).
    short_of_clique = np.bincount(labels, weights=degree != sizes[labels] - 1)
    in_clique = short_of_clique == 0
    settled = in_clique[labels] & ((loss == 0.0) | (sizes[labels] == 1))
    messages = 0
    if settled.any():
        messages += _settle_cliques(
            settled, labels, sizes, need, bits, count, rounds, max_rounds, patience
        )

    lost = 0
    retried = 0
    if not settled.all():
        receivers = np.repeat(np.arange(n), degree)
        last_lost = np.zeros(adj.nnz, dtype=bool)
        gave_up = settled.copy()  # settled robots never take part in the loop
        stale = np.zeros(n, dtype=np.int64)
        learned = np.zeros(n, dtype=bool)
        for _ in range(max_rounds):
            active = np.flatnonzero(~gave_up & (count < need))
            if active.size == 0:
                break
            rounds[active] += 1
            edges = _ranges(indptr[active], degree[active])
            messages += edges.size
            if random is not None and edges.size:
                dropped = random(edges.size) < loss
                retried += int(np.count_nonzero(last_lost[edges]))
                last_lost[edges] = dropped
                lost += int(np.count_nonzero(dropped))
                edges = edges[~dropped]
            learned[active] = False
            if edges.size:
                to = receivers[edges]
                opens = np.empty(to.size, dtype=bool)
                opens[0] = True
                np.not_equal(to[1:], to[:-1], out=opens[1:])
                starts = np.flatnonzero(opens)
                targets = to[starts]
                # Merge only after every receiver has heard: the round is synchronous.
                bits[targets] |= _merge(bits, senders[edges], starts)
                new_count = _popcount(bits[targets])
                learned[targets] = new_count > count[targets]
                count[targets] = new_count
            if patience is not None:
                stale[active] = np.where(learned[active], 0, stale[active] + 1)
                gave_up[active] |= stale[active] >= patience

    knowledge = np.unpackbits(
        bits.astype("<u8", copy=False).view(np.uint8), axis=1, count=n, bitorder="little"
    ).view(bool)
    return _result(knowledge, rounds, messages, lost, retried, count >= need, labels, bits)


def _settle_cliques(
    settled: NDArray[np.bool_],
    labels: NDArray[np.int32],
    sizes: NDArray[np.int64],
    need: NDArray[np.int64],
    bits: NDArray[np.uint64],
    count: NDArray[np.int64],
    rounds: NDArray[np.int64],
    max_rounds: int,
    patience: int | None,
) -> int:
    """Fill in the robots of loss-free clique components in place; return their messages.

    A member of a clique of size s > 1 holds the whole clique after round 1. If it expects
    more it then learns nothing, so it gives up ``patience`` rounds later (or runs out).
    """
    who = np.flatnonzero(settled)
    size = sizes[labels[who]]
    want = need[who]
    learning = (size > 1).astype(np.int64)  # rounds in which something is learned
    wait = max_rounds if patience is None else patience
    active_for = np.where(want <= 1, 0, np.where(want <= size, 1, learning + wait))
    active_for = np.minimum(active_for, max_rounds)
    rounds[who] = active_for
    grows = who[(size > 1) & (active_for >= 1)]
    if grows.size:
        order = np.argsort(labels, kind="stable")
        offsets = np.r_[0, np.cumsum(sizes)[:-1]]
        whole = np.bitwise_or.reduceat(bits[order], offsets, axis=0)
        bits[grows] = whole[labels[grows]]
        count[grows] = sizes[labels[grows]]
    return int((active_for * (size - 1)).sum())


def _result(
    knowledge: NDArray[np.bool_],
    rounds: NDArray[np.int64],
    messages: int,
    lost: int,
    retried: int,
    complete: NDArray[np.bool_],
    labels: NDArray[np.int32],
    bits: NDArray[np.uint64],
) -> DCMResult:
    """Freeze the arrays and decide equilibrium (same set across each component)."""
    equilibrium = bool(complete.all())
    if equilibrium and labels.size:
        member = np.empty(int(labels.max()) + 1, dtype=np.int64)
        member[labels] = np.arange(labels.size)  # any one member represents its component
        equilibrium = bool((bits == bits[member[labels]]).all())
    for array in (knowledge, rounds, complete):
        array.flags.writeable = False
    return DCMResult(
        knowledge=knowledge,
        rounds=rounds,
        total_rounds=int(rounds.max()) if rounds.size else 0,
        messages=int(messages),
        lost=int(lost),
        retried=int(retried),
        complete=complete,
        equilibrium=equilibrium,
    )


def _expected(
    expected: ArrayLike | None, component_size: NDArray[np.int64], n: int
) -> NDArray[np.int64]:
    """Validate the per-robot target count; default to the component size."""
    if expected is None:
        return component_size.astype(np.int64)
    raw = np.asarray(expected)
    need = np.broadcast_to(raw, (n,)).astype(np.int64)
    if not np.array_equal(need, np.broadcast_to(raw, (n,))):
        raise ValueError("expected must hold integers")
    if (need < 1).any() or (need > n).any():
        raise ValueError(f"expected must lie in 1..{n} (a robot counts its own datum)")
    return need


def _one_hot(n: int) -> NDArray[np.uint64]:
    """Bitset rows: robot i holds only its own datum (bit i of row i)."""
    bits = np.zeros((n, (n + _WORD - 1) // _WORD), dtype=np.uint64)
    ids = np.arange(n)
    bits[ids, ids // _WORD] = np.left_shift(np.uint64(1), (ids % _WORD).astype(np.uint64))
    return bits


def _merge(
    bits: NDArray[np.uint64], heard: NDArray[np.integer], starts: NDArray[np.int64]
) -> NDArray[np.uint64]:
    """OR together the sets each receiver heard; ``starts`` opens each receiver's run.

    Dense graphs attempt up to n² messages a round; gathering their sets in cache-sized
    chunks keeps the working set small instead of materialising an n²×words array.
    """
    if heard.size <= _CHUNK:
        return np.bitwise_or.reduceat(bits[heard], starts, axis=0)
    merged = np.empty((starts.size, bits.shape[1]), dtype=np.uint64)
    cuts = np.unique(np.searchsorted(starts, np.arange(0, heard.size, _CHUNK), side="right") - 1)
    bounds = np.r_[cuts, starts.size]
    for first, last in itertools.pairwise(bounds):
        lo = starts[first]
        hi = starts[last] if last < starts.size else heard.size
        merged[first:last] = np.bitwise_or.reduceat(
            bits[heard[lo:hi]], starts[first:last] - lo, axis=0
        )
    return merged


def _ranges(starts: NDArray[np.int64], lengths: NDArray[np.int64]) -> NDArray[np.int64]:
    """Concatenate ``arange(s, s + l)`` for each pair, without a Python loop."""
    total = int(lengths.sum())
    if total == 0:
        return np.zeros(0, dtype=np.int64)
    ends = np.cumsum(lengths)
    return np.repeat(starts - (ends - lengths), lengths) + np.arange(total)


if hasattr(np, "bitwise_count"):

    def _popcount(words: NDArray[np.uint64]) -> NDArray[np.int64]:
        """Set bits per row."""
        return np.bitwise_count(words).sum(axis=1, dtype=np.int64)

else:  # numpy < 2.0
    _BYTE_COUNTS = np.array([bin(b).count("1") for b in range(256)], dtype=np.int64)

    def _popcount(words: NDArray[np.uint64]) -> NDArray[np.int64]:
        """Set bits per row."""
        as_bytes = np.ascontiguousarray(words).view(np.uint8)
        return _BYTE_COUNTS[as_bytes].sum(axis=1)
