"""The radio: robots post data on a topic, DCM spreads it, each robot reads what reached it.

An exchange is synchronous: every robot that posted on a topic in this deliberation round
takes part; the medium runs DCM over the communication graph restricted to them, charges
each participant its rounds, and fills each participant's inbox with the data it now holds
(its own first, then the others by robot id).
"""

from __future__ import annotations

import bisect
import dataclasses
import math
from collections import defaultdict
from collections.abc import Iterable
from typing import Any

import numpy as np

from ..behaviours.protocol import Delivery
from ..sim.world import World
from .dcm import dcm
from .graph import _fits_in_range, components, unit_disk_graph

_SMALL_GROUP = 48
"""Up to this many participants a loss-free exchange is settled on Python lists."""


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
        for topic in sorted(self._posts):
            self._exchange(topic, self._posts[topic], delivered)
        self._posts.clear()
        return delivered

    def _exchange(
        self, topic: str, posts: dict[int, tuple[Any, float | None]], delivered: set[int]
    ) -> None:
        """One topic's exchange: DCM among its participants, then every inbox filled."""
        w = self.world
        reach = next(iter(posts.values()))[1]
        keys = sorted(k for k in posts if w.alive[k])
        if not keys:
            return
        if self._clique(topic, posts, keys, reach, delivered) or self._small(
            topic, posts, keys, reach, delivered
        ):
            return
        taking_part = self.participants(posts, next(iter(posts.values()))[1])
        if taking_part is None:
            return
        idx, adj, relays = taking_part
        res = dcm(
            adj,
            loss=self.settings.loss,
            rng=self.rng,
            max_rounds=self.settings.max_rounds,
            patience=self.settings.patience,
        )
        self._account(topic, idx, res.rounds, int(res.total_rounds), int(res.messages))
        st = self.stats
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
                items = _own_first(known, at)
            else:
                items = (pairs[row], *known)
            self._inbox[(k, topic)] = Delivery(items, bool(complete[row]), len(idx), known)
            delivered.add(k)

    def _clique(
        self,
        topic: str,
        posts: dict[int, tuple[Any, float | None]],
        keys: list[int],
        reach: float | None,
        delivered: set[int],
    ) -> bool:
        """DCM in closed form where no message can be lost and every participant hears
        every other directly: each holds everyone's datum after one round (none alone).

        The same outcome as :func:`~.dcm.dcm` on the complete graph (its own clique case),
        without building the graph, its n² knowledge matrix or one bit row per robot.
        False when the exchange is not such a clique (the general path runs instead).
        ``keys`` are the live posters, ascending.
        """
        w = self.world
        n = len(keys)
        if n > 1 and (self.settings.loss > 0.0 or self.settings.max_rounds < 1):
            return False
        idx = np.array(keys, dtype=np.int64)
        if n > 1:
            ranges = w.comm_range[idx] if reach is None else np.minimum(w.comm_range[idx], reach)
            if not _fits_in_range(w.position[idx], ranges):
                return False
        active = 1 if n > 1 else 0
        self._account(topic, idx, np.full(n, active, dtype=np.int64), active, active * n * (n - 1))
        known = tuple([(k + 1, posts[k][0]) for k in keys])
        inbox = self._inbox
        for row, k in enumerate(keys):
            inbox[(k, topic)] = Delivery(_own_first(known, row), True, n, known)
        delivered.update(keys)
        return True

    def _small(
        self,
        topic: str,
        posts: dict[int, tuple[Any, float | None]],
        keys: list[int],
        reach: float | None,
        delivered: set[int],
    ) -> bool:
        """DCM without loss over a small multi-hop group, in closed form on Python lists.

        Without loss a robot hears something new every round until it holds its whole
        component, so it is active for exactly its hop eccentricity (capped at
        ``max_rounds``, when it holds the ball of that radius and is incomplete); it hears
        each neighbour once per active round. The same outcome as :func:`~.dcm.dcm` on the
        graph :func:`~.graph.unit_disk_graph` would build (the same edge test), tested
        against it; False when the group is too big, lossy or would need relays.
        """
        w = self.world
        n = len(keys)
        if n > _SMALL_GROUP or self.settings.loss > 0.0:
            return False
        xy = w.position[keys].tolist()
        ranges = w.comm_range[keys].tolist()
        if reach is not None:
            ranges = [min(r, reach) for r in ranges]
        nbrs: list[list[int]] = [[] for _ in range(n)]
        for i in range(n):
            xi, yi = xy[i]
            for j in range(i + 1, n):
                dx, dy = xi - xy[j][0], yi - xy[j][1]
                if math.sqrt(dx * dx + dy * dy) <= min(ranges[i], ranges[j]):
                    nbrs[i].append(j)
                    nbrs[j].append(i)
        if reach is None:  # a split group is relayed by outsiders: the general path
            seen_all, stack = {0}, [0]
            while stack:
                for j in nbrs[stack.pop()]:
                    if j not in seen_all:
                        seen_all.add(j)
                        stack.append(j)
            if len(seen_all) < n:
                return False
        # Hop distances from every robot (breadth first); the ball each one ends with.
        cap = self.settings.max_rounds
        balls: list[tuple[int, ...]] = []
        rounds: list[int] = []
        complete: list[bool] = []
        for i in range(n):
            seen = {i}
            frontier = [i]
            depth = 0
            while frontier and depth < cap:
                nxt = [j for f in frontier for j in nbrs[f] if j not in seen]
                if not nxt:
                    break
                depth += 1
                nxt = sorted(set(nxt))
                seen.update(nxt)
                frontier = nxt
            whole = not any(j not in seen for f in frontier for j in nbrs[f])
            balls.append(tuple(sorted(seen)))
            rounds.append(depth)
            complete.append(whole)
        messages = sum(r * len(nb) for r, nb in zip(rounds, nbrs, strict=True))
        idx = np.array(keys, dtype=np.int64)
        self._account(topic, idx, np.array(rounds, dtype=np.int64), max(rounds), messages)
        self.stats.incomplete += complete.count(False)
        pairs = [(k + 1, posts[k][0]) for k in keys]
        held: dict[tuple[int, ...], tuple[tuple[int, Any], ...]] = {}
        inbox = self._inbox
        for row, k in enumerate(keys):
            cols = balls[row]
            known = held.get(cols)
            if known is None:
                known = held[cols] = tuple([pairs[c] for c in cols])
            inbox[(k, topic)] = Delivery(
                _own_first(known, cols.index(row)), complete[row], n, known
            )
        delivered.update(keys)
        return True

    def _account(
        self, topic: str, idx: np.ndarray, rounds: np.ndarray, total: int, messages: int
    ) -> None:
        """Charge an exchange's participants their rounds and count it."""
        if not topic.startswith(self.uncharged):
            self.world.charge_comm(idx, rounds)
        st = self.stats
        st.exchanges += 1
        st.rounds += total
        st.messages += messages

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


def _own_first(known: tuple[tuple[int, Any], ...], at: int) -> tuple[tuple[int, Any], ...]:
    """A delivery's items: the robot's own pair (``known[at]``), then the others in order."""
    return (known[at], *known[:at], *known[at + 1 :]) if at else known
