"""Messages on the wire: versioned msgpack maps, checked against one schema on receipt.

Every message is a map ``{"v": 1, "kind": ..., "run": ..., <fields>}``. Payloads a tree
posts (robot data, queues, plans, proposals) travel as typed msgpack: tuples, frozensets,
numpy values and the planner API's frozen dataclasses keep their types, so a datum decoded
on a neighbour compares and hashes like the one posted, and floats stay bit for bit.
Anything that does not decode or does not fit the schema raises :class:`BadMessageError`;
receivers log it and drop the message.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import msgpack
import numpy as np

from ..planning import api

VERSION = 1

_TUPLE, _FROZENSET, _DATACLASS, _NDARRAY, _NPSCALAR, _SET = 1, 2, 3, 4, 5, 6

# The only classes a message may instantiate: the planner API's frozen value types.
_CLASSES: dict[str, type] = {
    cls.__name__: cls
    for cls in vars(api).values()
    if isinstance(cls, type) and dataclasses.is_dataclass(cls) and cls.__module__ == api.__name__
}


class BadMessageError(ValueError):
    """A payload that is not a message of this runtime's schema."""


def _default(obj: Any) -> Any:
    if isinstance(obj, tuple):
        return msgpack.ExtType(_TUPLE, _pack(list(obj)))
    if isinstance(obj, frozenset | set):
        code = _FROZENSET if isinstance(obj, frozenset) else _SET
        return msgpack.ExtType(code, _pack(sorted(obj, key=repr)))
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        name = type(obj).__name__
        if _CLASSES.get(name) is not type(obj):
            raise TypeError(f"cannot send a {type(obj).__qualname__}")
        fields = [getattr(obj, f.name) for f in dataclasses.fields(obj)]
        return msgpack.ExtType(_DATACLASS, _pack([name, *fields]))
    if isinstance(obj, np.ndarray):
        arr = np.ascontiguousarray(obj)
        return msgpack.ExtType(_NDARRAY, _pack([arr.dtype.str, list(arr.shape), arr.tobytes()]))
    if isinstance(obj, np.generic):
        return msgpack.ExtType(_NPSCALAR, _pack([obj.dtype.str, obj.tobytes()]))
    plain: tuple[type, ...] = (bool, int, float, str, bytes, list, dict)
    for base in plain:
        # Subclasses of the plain types (strict_types sends them here): as the base type.
        if isinstance(obj, base):
            return base(obj)
    raise TypeError(f"cannot send a {type(obj).__qualname__}")


def _pack(obj: Any) -> bytes:
    return msgpack.packb(obj, default=_default, strict_types=True, use_bin_type=True)


def _ext_hook(code: int, data: bytes) -> Any:
    inner = _unpack(data)
    if code == _TUPLE and isinstance(inner, list):
        return tuple(inner)
    if code == _FROZENSET and isinstance(inner, list):
        return frozenset(inner)
    if code == _SET and isinstance(inner, list):
        return set(inner)
    if code == _DATACLASS and isinstance(inner, list) and inner and isinstance(inner[0], str):
        cls = _CLASSES.get(inner[0])
        if cls is None:
            raise BadMessageError(f"unknown type {inner[0]!r}")
        try:
            return cls(*inner[1:])
        except TypeError as exc:
            raise BadMessageError(f"bad {inner[0]}: {exc}") from None
    if code == _NDARRAY and isinstance(inner, list) and len(inner) == 3:
        dtype, shape, raw = inner
        try:
            return np.frombuffer(raw, dtype=np.dtype(dtype)).reshape(shape).copy()
        except (TypeError, ValueError) as exc:
            raise BadMessageError(f"bad array: {exc}") from None
    if code == _NPSCALAR and isinstance(inner, list) and len(inner) == 2:
        try:
            return np.frombuffer(inner[1], dtype=np.dtype(inner[0]))[0]
        except (TypeError, ValueError, IndexError) as exc:
            raise BadMessageError(f"bad scalar: {exc}") from None
    raise BadMessageError(f"bad extension {code}")


def _unpack(data: bytes) -> Any:
    return msgpack.unpackb(data, ext_hook=_ext_hook, raw=False, strict_map_key=False)


# One schema: each kind's fields and their types (checked on receipt).
_NUM = (int, float)
SCHEMA: dict[str, dict[str, type | tuple[type, ...]]] = {
    "hello": {"robot": int, "pid": int, "fresh": bool},
    "heartbeat": {"robot": int, "tick": int},
    "tick": {"tick": int, "round": int, "epoch": int, "world": dict},
    "command": {"robot": int, "tick": int, "round": int, "ticked": bool, "act": dict},
    "exchange": {"tick": int, "round": int, "topics": list},
    "dcm": {
        "robot": int,
        "tick": int,
        "round": int,
        "topic": str,
        "sub": int,
        "active": bool,
        "more": bool,
        "data": list,
    },
    "state": {"robot": int, "tick": int, "round": int, "topics": dict},
    "stop": {"status": str},
    "tree_status": {"robot": int, "recording": dict},
}


def dumps(value: Any) -> bytes:
    """The typed msgpack bytes of one value (what a datum costs on the wire)."""
    return _pack(value)


def encode(kind: str, run: str, **fields: Any) -> bytes:
    """A message of ``kind`` for run ``run`` (the fields must fit :data:`SCHEMA`)."""
    return _pack({"v": VERSION, "kind": kind, "run": run, **fields})


def decode(payload: bytes, *, run: str) -> dict[str, Any]:
    """The message in ``payload``, checked; :class:`BadMessageError` says why it is not one."""
    try:
        msg = _unpack(payload)
    except BadMessageError:
        raise
    except Exception as exc:  # msgpack raises many types on garbage
        raise BadMessageError(f"not msgpack ({type(exc).__name__})") from None
    if not isinstance(msg, dict):
        raise BadMessageError("not a map")
    if msg.get("v") != VERSION:
        raise BadMessageError(f"version {msg.get('v')!r}, expected {VERSION}")
    if msg.get("run") != run:
        raise BadMessageError(f"run {msg.get('run')!r}, expected {run!r}")
    kind = msg.get("kind")
    fields = SCHEMA.get(kind) if isinstance(kind, str) else None
    if fields is None:
        raise BadMessageError(f"unknown kind {kind!r}")
    for name, typ in fields.items():
        value = msg.get(name)
        if not isinstance(value, typ) or (typ is int and isinstance(value, bool)):
            raise BadMessageError(f"{kind}: field {name!r} missing or not {_type_name(typ)}")
    return msg


def _type_name(typ: type | tuple[type, ...]) -> str:
    if isinstance(typ, tuple):
        return " or ".join(t.__name__ for t in typ)
    return typ.__name__


__all__ = ["SCHEMA", "VERSION", "BadMessageError", "decode", "dumps", "encode"]
