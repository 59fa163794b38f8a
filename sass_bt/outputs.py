"""Writing outputs safely: checked before the work, complete or absent, never stale.

Every output file is written under a temporary name beside its final one and renamed into
place when complete, so an interrupted run leaves no truncated file under a final name.
Directories are checked before a long computation starts, not after it.
"""

from __future__ import annotations

import contextlib
import os
import uuid
from collections.abc import Iterator
from pathlib import Path

from .errors import SassError


def output_dir(path: str | Path, *, option: str = "--out") -> Path:
    """``path`` as a writable directory, created if needed; one clear error otherwise."""
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise SassError(f"'{out}' is a file, not a directory", place=option, fix="give a directory")
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / f".sass-write-test-{uuid.uuid4().hex}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise SassError(
            f"cannot write to '{out}': {exc.strerror or exc}",
            place=option,
            fix="choose a directory you can write to",
        ) from None
    return out


def output_file(path: str | Path, *, option: str = "-o") -> Path:
    """``path`` as a file that can be written: not a directory, in an existing directory."""
    out = Path(path)
    if out.is_dir():
        raise SassError(f"'{out}' is a directory", place=option, fix="give a file name")
    parent = out.parent if str(out.parent) else Path(".")
    if not parent.is_dir():
        raise SassError(
            f"directory '{parent}' does not exist",
            place=option,
            fix=f"create it: mkdir -p {parent}",
        )
    if not os.access(parent, os.W_OK):
        raise SassError(f"cannot write to directory '{parent}'", place=option)
    return out


@contextlib.contextmanager
def atomic(path: str | Path) -> Iterator[Path]:
    """``with atomic(p) as tmp: write(tmp)``: ``p`` appears only once ``tmp`` is complete.

    The temporary name keeps the suffixes, so writers that choose a format by suffix
    (matplotlib, gzip) still do."""
    final = Path(path)
    tmp = final.with_name(f".{final.stem.split('.')[0]}.partial-{uuid.uuid4().hex[:8]}")
    tmp = tmp.with_name(tmp.name + "".join(final.suffixes))
    try:
        yield tmp
        os.replace(tmp, final)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise


def write_text(path: str | Path, text: str) -> None:
    with atomic(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def write_bytes(path: str | Path, data: bytes) -> None:
    with atomic(path) as tmp:
        tmp.write_bytes(data)
