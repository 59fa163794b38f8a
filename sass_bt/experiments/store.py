"""The results store: one JSON line per finished trial, appended and fsynced as it finishes.

A run that dies (Ctrl-C, a killed process, a power cut) loses at most the trial being
written: on opening, a torn last line is cut off. Records are keyed by trial id; when an id
appears twice (a retried error), the last record wins. A lock on the store file keeps two
runs from writing it at once.
"""

from __future__ import annotations

import fcntl
import json
import os
from pathlib import Path
from types import TracebackType
from typing import IO, Any

from ..errors import SassError

FILE = "trials.jsonl"
SPEC_FILE = "experiment.json"
"""Beside the store: the suite as checked and the log of the runs into it (:mod:`.runner`)."""


def read_records(directory: str | Path) -> dict[str, dict[str, Any]]:
    """Every intact record in ``directory``'s store, by trial id (the last one wins)."""
    return read_store(directory)[0]


def read_store(directory: str | Path) -> tuple[dict[str, dict[str, Any]], list[int]]:
    """The intact records by trial id, and the numbers of the damaged lines.

    A damaged line (not JSON, or not a trial record) is skipped: its trial counts as not
    run, so the next run runs it again; the caller says so, with the file and the line."""
    path = Path(directory) / FILE
    out: dict[str, dict[str, Any]] = {}
    damaged: list[int] = []
    if not path.exists():
        return out, damaged
    with path.open("rb") as fh:
        for number, raw in enumerate(fh, start=1):
            if not raw.endswith(b"\n"):
                break  # torn by a crash mid-write; never acknowledged as finished
            try:
                record = json.loads(raw)
            except ValueError:
                record = None
            if isinstance(record, dict) and isinstance(record.get("trial_id"), str):
                out[record["trial_id"]] = record
            elif raw.strip():
                damaged.append(number)
    return out, damaged


class TrialStore:
    """Open with ``with TrialStore(dir) as store:``; then :meth:`append` finished trials."""

    def __init__(self, directory: str | Path) -> None:
        self.directory = Path(directory)
        self.path = self.directory / FILE
        self._fh: IO[bytes] | None = None

    def __enter__(self) -> TrialStore:
        self.directory.mkdir(parents=True, exist_ok=True)
        fh = self.path.open("ab")
        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.close()
            raise SassError(
                "another 'sass experiment run' is writing to this directory",
                file=str(self.directory),
                fix="wait for it to finish, or use another --out",
            ) from None
        self._repair()
        self._fh = fh  # append mode: every write goes after the repaired end
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def close(self) -> None:
        if self._fh is not None:
            fcntl.flock(self._fh.fileno(), fcntl.LOCK_UN)
            self._fh.close()
            self._fh = None

    def _repair(self) -> None:
        """Cut a torn last line, so the next record starts on a line of its own."""
        if not self.path.exists():
            return
        with self.path.open("r+b") as fh:
            data = fh.read()
            if data and not data.endswith(b"\n"):
                fh.truncate(data.rfind(b"\n") + 1)
                fh.flush()
                os.fsync(fh.fileno())

    def records(self) -> dict[str, dict[str, Any]]:
        return read_records(self.directory)

    def append(self, record: dict[str, Any]) -> None:
        if self._fh is None:
            raise RuntimeError("the store is not open")
        line = json.dumps(record, sort_keys=True, allow_nan=True) + "\n"
        self._fh.write(line.encode("utf-8"))
        self._fh.flush()
        os.fsync(self._fh.fileno())
