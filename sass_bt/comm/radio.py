"""The radio: robots post data on a topic, DCM spreads it, each robot reads what reached it.

An exchange is synchronous: every robot that posted on a topic in this deliberation round
takes part; the medium runs DCM over the communication graph restricted to them, charges
each participant its rounds, and fills each participant's inbox with the data it now holds
(its own first, then the others by robot id).
"""

from __future__ import annotations

import bisect
import dataclasses
from collections import defaultdict
from collections.abc import Iterable
from typing import Any

import numpy as np

from ..behaviours.protocol import Delivery
from ..sim.world import World
from .dcm import dcm
from .graph import components, unit_disk_graph


@dataclasses.dataclass
class CommStats:
    exchanges: int = 0
    rounds: int = 0
    messages: int = 0
    lost: int = 0
    retried: int = 0
    incomplete: int = 0


class Medium:
    def __init__(self, world: World, *, rng: np.random.Generator) -> None:
        self.world = world
        self.rng = rng
        self.settings = world.scenario.comm
        self.stats = CommStats()
        self._posts: dict[str, dict[int, tuple[Any, float | None]]] = defaultdict(dict)
        self._inbox: dict[tuple[int, str], Delivery] = {}
        self.uncharged: tuple[str, ...] = ()
        """Topic prefixes whose exchanges the simulator charges itself (per exchange)."""

    def post(self, k: int, topic: str, datum: Any, *, reach: float | None = None) -> None:
        """Robot ``k`` offers ``datum`` on ``topic``; ``reach`` caps the link length."""
        self._posts[topic][k] = (datum, reach)

    def take(self, k: int, topic: str) -> Delivery | None:
        return self._inbox.pop((k, topic), None)

    def exchange(self) -> set[int]:
        """Run every posted exchange; return the robots that received something."""
        delivered: set[int] = set()
        w = self.world
        for topic in sorted(self._posts):
            posts = self._posts[topic]
            taking_part = self.participants(posts, next(iter(posts.values()))[1])
            if taking_part is None:
                continue
            idx, adj, relays = taking_part
            res = dcm(
                adj,
                loss=self.settings.loss,
                rng=self.rng,
                max_rounds=self.settings.max_rounds,
                patience=self.settings.patience,
            )
            if not topic.startswith(self.uncharged):
                w.charge_comm(idx, res.rounds)
            st = self.stats
            st.exchanges += 1
            st.rounds += int(res.total_rounds)
            st.messages += int(res.messages)
            st.lost += int(res.lost)
            st.retried += int(res.retried)
            st.incomplete += int(np.count_nonzero(~res.complete))
            keys = idx.tolist()
            pairs = [(k + 1, posts[k][0] if k in posts else None) for k in keys]
            knowledge = res.knowledge & ~relays[None, :]
            complete = res.complete.tolist()
            # Robots holding the same set share one tuple of it (a clique's members all do):
            # each robot's delivery is then its own pair followed by that tuple without it.
            packed = np.packbits(knowledge, axis=1)
            held: dict[bytes, tuple[list[int], tuple[tuple[int, Any], ...]]] = {}
            for row, k in enumerate(keys):
                if not w.alive[k] or relays[row]:
                    continue
                row_key = packed[row].tobytes()
                group = held.get(row_key)
                if group is None:
                    cols = np.flatnonzero(knowledge[row]).tolist()
                    group = held[row_key] = (cols, tuple([pairs[c] for c in cols]))
                cols, known = group
                at = bisect.bisect_left(cols, row)
                if at < len(cols) and cols[at] == row:
                    items = (known[at], *known[:at], *known[at + 1 :])
                else:
                    items = (pairs[row], *known)
                self._inbox[(k, topic)] = Delivery(items, bool(complete[row]), len(idx))
                delivered.add(k)
        self._posts.clear()
        return delivered

    def participants(
        self, posters: Iterable[int], reach: float | None
    ) -> tuple[np.ndarray, Any, np.ndarray] | None:
        """Who takes part in one topic's exchange: the live ``posters`` (plus relays when
        ``reach`` does not cap the links), the graph between them, and which are relays;
        ``None`` when no poster is alive. The runtime's world asks the same question."""
        w = self.world
        idx = np.array(sorted(k for k in posters if w.alive[k]), dtype=np.int64)
        if len(idx) == 0:
            return None
        ranges = w.comm_range[idx] if reach is None else np.minimum(w.comm_range[idx], reach)
        adj = unit_disk_graph(w.position[idx], ranges)
        if reach is None:
            return self.with_relays(idx, adj)
        return idx, adj, np.zeros(len(idx), dtype=bool)

    def with_relays(self, idx: np.ndarray, adj: Any) -> tuple[np.ndarray, Any, np.ndarray]:
        """Let robots outside an exchange relay it when its participants cannot hear each
        other directly (a group spread over a multi-hop network)."""
        w = self.world
        if len(idx) < 2 or components(adj).max() == 0:
            return idx, adj, np.zeros(len(idx), dtype=bool)
        alive = np.flatnonzero(w.alive)
        full = unit_disk_graph(w.position[alive], w.comm_range[alive])
        labels = components(full)
        member = np.isin(alive, idx)
        useful = np.isin(labels, np.unique(labels[member]))
        keep = alive[useful]
        sub = full[useful][:, useful]
        return keep, sub, ~np.isin(keep, idx)

    def end_tick(self) -> None:
        """Data not read by the end of a tick is stale: drop it."""
        self._inbox.clear()
