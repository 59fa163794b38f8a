"""A Zenoh session for one process of a run, and the typed publish/subscribe on it.

Sessions are peers (no broker). By default they listen and connect on 127.0.0.1 only
and multicast scouting is off, so a run never leaves the machine unless endpoints say so;
peers that connect to the same world endpoint learn each other by gossip and talk directly.
"""

from __future__ import annotations

import json
import logging
import queue
import threading
from collections.abc import Callable, Sequence
from typing import Any

import zenoh

from . import codec

log = logging.getLogger("sass_bt.runtime")

LOOPBACK = "tcp/127.0.0.1:0"
"""Listen on a free loopback port (the default of every robot process)."""


def config(*, listen: Sequence[str] = (LOOPBACK,), connect: Sequence[str] = ()) -> zenoh.Config:
    """A peer configuration with explicit endpoints and multicast scouting off."""
    conf = zenoh.Config()
    conf.insert_json5("mode", '"peer"')
    conf.insert_json5("listen/endpoints", json.dumps(list(listen)))
    conf.insert_json5("connect/endpoints", json.dumps(list(connect)))
    conf.insert_json5("scouting/multicast/enabled", "false")
    return conf


class Bus:
    """Typed messages of run ``run`` over one Zenoh session.

    Every subscription decodes and checks what arrives (:func:`codec.decode`); a payload
    that is not a message of this run is logged once per key and kind of fault and dropped.
    """

    def __init__(
        self, run: str, *, listen: Sequence[str] = (LOOPBACK,), connect: Sequence[str] = ()
    ) -> None:
        self.run = run
        self.session = zenoh.open(config(listen=listen, connect=connect))
        self._subs: list[Any] = []
        self._lock = threading.Lock()
        self.dropped = 0
        self.inbox: queue.Queue[tuple[str, dict[str, Any]]] = queue.Queue()

    def subscribe(
        self, key: str, accept: Callable[[str, dict[str, Any]], bool] | None = None
    ) -> None:
        """Queue every valid message on ``key`` (a key expression) into :attr:`inbox`;
        ``accept`` filters before decoding would be wasted (e.g. non-neighbours' posts)."""

        def on_sample(sample: zenoh.Sample) -> None:
            name = str(sample.key_expr)
            try:
                msg = codec.decode(sample.payload.to_bytes(), run=self.run)
            except codec.BadMessageError as exc:
                with self._lock:
                    self.dropped += 1
                log.warning("dropped message on %s: %s", name, exc)
                return
            if accept is None or accept(name, msg):
                self.inbox.put((name, msg))

        self._subs.append(self.session.declare_subscriber(key, on_sample))

    def publish(self, key: str, kind: str, **fields: Any) -> None:
        self.session.put(
            key,
            codec.encode(kind, self.run, **fields),
            congestion_control=zenoh.CongestionControl.BLOCK,
            express=True,
        )

    def close(self) -> None:
        for sub in self._subs:
            sub.undeclare()
        self._subs.clear()
        self.session.close()
