"""Key expressions of a run, named like ROS topics: ``sass/<run>/...``.

One function per key so the world, the robots and the docs agree on the spelling.
"""

from __future__ import annotations

import re

_RUN_ID = re.compile(r"^[A-Za-z0-9_-]{1,64}$")


def check_run_id(run: str) -> str:
    """A run id is one key chunk: letters, digits, ``_`` and ``-`` (no ``/``, ``*``, ``$``)."""
    if not _RUN_ID.match(run):
        raise ValueError(f"run id {run!r} must be 1-64 letters, digits, '_' or '-'")
    return run


def root(run: str) -> str:
    return f"sass/{run}"


def tick(run: str) -> str:
    """World -> robots: the tick and deliberation round to run, with the world's snapshot."""
    return f"sass/{run}/tick"


def exchange(run: str) -> str:
    """World -> robots: who takes part in this round's exchanges and who is in range."""
    return f"sass/{run}/exchange"


def control(run: str) -> str:
    """World -> robots: the run is over."""
    return f"sass/{run}/control"


def robot_state(run: str, robot: int | str) -> str:
    """Robot -> world: what the robot did in an exchange (rounds spent, what it holds)."""
    return f"sass/{run}/robot/{robot}/state"


def command(run: str, robot: int | str) -> str:
    """Robot -> world: the robot's commanded step and what its tree reported this round."""
    return f"sass/{run}/robot/{robot}/command"


def heartbeat(run: str, robot: int | str) -> str:
    """Robot -> all: alive (and, when fresh, joining or re-joining the run)."""
    return f"sass/{run}/robot/{robot}/heartbeat"


def post(run: str, robot: int | str, topic: str) -> str:
    """Robot -> neighbours: one DCM round of an exchange on ``topic``."""
    return f"sass/{run}/robot/{robot}/post/{topic}"


def robot_of(run: str, key: str) -> int | None:
    """The robot id in a ``sass/<run>/robot/<id>/...`` key, or None if it has none."""
    prefix = f"sass/{run}/robot/"
    if not key.startswith(prefix):
        return None
    head = key[len(prefix) :].split("/", 1)[0]
    return int(head) if head.isdigit() else None
