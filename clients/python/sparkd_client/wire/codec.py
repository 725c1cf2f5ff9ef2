"""msgpack codec for wire messages; numpy arrays travel as an ext type, never pickle.

A message is a msgpack map: `{"type": TAG, "v": 1, "seq": ..., "stamp": ..., <fields>}`.
An array is ext type `EXT_NDARRAY` (1) whose payload is a little-endian header followed by the
raw C-order bytes:

    4 bytes  dtype str, NUL-padded (numpy `dtype.str`: "|u1", "<f2", "<f4", "<f8")
    1 byte   ndim (0..8), then 3 zero bytes
    ndim x uint32 shape, then zero padding to a multiple of 8 bytes (keeps the data aligned)
    prod(shape) * itemsize bytes of data

`decode` wraps the data with `np.frombuffer` (no copy; the array is read-only) and validates the
whole message against the schema. It raises `WireError` and nothing else, whatever the input.
"""

from __future__ import annotations

import math
import struct
from typing import Any, cast

import msgpack
import numpy as np

from sparkd_client.wire.errors import WireError
from sparkd_client.wire.fields import ArrayField
from sparkd_client.wire.schema import FIELD_SPECS, MESSAGE_TYPES, Message, WireMessage

EXT_NDARRAY = 1
MAX_MESSAGE_BYTES = 64 * 1024 * 1024
MAX_NDIM = 8
TYPE_KEY = "type"

_HEAD = struct.Struct("<4sB3x")
# The dtypes any field uses; the decoder never calls np.dtype() on bytes from the wire.
_DTYPES: dict[bytes, np.dtype[Any]] = {
    np.dtype(s).str.encode().ljust(4, b"\0"): np.dtype(s) for s in ("|u1", "<f2", "<f4", "<f8")
}
_DIMS = [struct.Struct(f"<{n}I") for n in range(MAX_NDIM + 1)]


def _pack_array(arr: np.ndarray[Any, Any]) -> msgpack.ExtType:
    ndim = arr.ndim
    head = _HEAD.pack(arr.dtype.str.encode(), ndim) + _DIMS[ndim].pack(*arr.shape)
    head += b"\0" * (-len(head) % 8)
    body = arr if arr.flags.c_contiguous else np.ascontiguousarray(arr)
    raw = body.data.cast("B") if body.size else b""  # a zero-size view cannot be cast
    return msgpack.ExtType(EXT_NDARRAY, b"".join((head, raw)))


def _unpack_array(code: int, data: bytes) -> np.ndarray[Any, Any]:
    if code != EXT_NDARRAY:
        raise WireError(f"unknown msgpack ext type {code}")
    if len(data) < _HEAD.size:
        raise WireError(f"array header truncated ({len(data)} bytes)")
    tag, ndim = _HEAD.unpack_from(data)
    dtype = _DTYPES.get(tag)
    if dtype is None:
        raise WireError(f"array dtype {tag!r} not allowed")
    if ndim > MAX_NDIM:
        raise WireError(f"array ndim {ndim} > {MAX_NDIM}")
    offset = _HEAD.size + 4 * ndim
    offset += -offset % 8
    if len(data) < offset:
        raise WireError("array shape truncated")
    shape = _DIMS[ndim].unpack_from(data, _HEAD.size)
    count = math.prod(shape)
    if len(data) - offset != count * dtype.itemsize:
        raise WireError(
            f"array {dtype.str} {shape} needs {count * dtype.itemsize} bytes, got {len(data) - offset}"
        )
    if count == 0:
        out = np.empty(shape, dtype)
        out.flags.writeable = False
        return out
    return np.frombuffer(data, dtype, count, offset).reshape(shape)


def encode(msg: Message) -> bytes:
    """Validate `msg` and pack it; raise `WireError` if it is not a valid message."""
    cls = type(msg)
    specs = FIELD_SPECS.get(cls)
    if specs is None:
        raise WireError(f"not a wire message: {cls.__name__}")
    if msg.v != cls.SCHEMA_VERSION:
        raise WireError(f"{cls.__name__}.v: {msg.v!r}, this codec writes {cls.SCHEMA_VERSION}")
    out: dict[str, Any] = {TYPE_KEY: cls.TYPE, "v": cls.SCHEMA_VERSION}
    for name, f in specs:
        value: Any = f.check(f"{cls.__name__}.{name}", getattr(msg, name))
        if isinstance(f, ArrayField):
            value = _pack_array(value)
        elif isinstance(value, tuple):
            value = list(value)
        out[name] = value
    msg.check()
    try:
        data: bytes = msgpack.packb(out, use_bin_type=True)
    except Exception as exc:  # e.g. an int beyond 64 bits slipped past a spec
        raise WireError(f"{cls.__name__}: cannot pack ({exc})") from exc
    if len(data) > MAX_MESSAGE_BYTES:
        raise WireError(f"{cls.__name__}: {len(data)} bytes > {MAX_MESSAGE_BYTES}")
    return data


def _unpack(data: bytes | bytearray | memoryview) -> object:
    try:
        size = len(data)
        if size > MAX_MESSAGE_BYTES:
            raise WireError(f"payload {size} bytes > {MAX_MESSAGE_BYTES}")
        return msgpack.unpackb(
            data,
            raw=False,
            use_list=False,
            strict_map_key=True,
            ext_hook=_unpack_array,
            max_str_len=1 << 16,
            max_bin_len=1 << 10,
            max_array_len=1 << 12,
            max_map_len=1 << 10,
            max_ext_len=MAX_MESSAGE_BYTES,
        )
    except WireError:
        raise
    except Exception as exc:  # msgpack raises many types (ValueError, TypeError, ExtraData, ...)
        raise WireError(f"not a msgpack message: {type(exc).__name__}: {exc}") from None


def _build(obj: object) -> WireMessage:
    if not isinstance(obj, dict):
        raise WireError(f"message must be a map, got {type(obj).__name__}")
    tag = obj.get(TYPE_KEY)
    cls = MESSAGE_TYPES.get(tag) if isinstance(tag, str) else None
    if cls is None:
        raise WireError(f"unknown message type {tag!r:.60}")
    v = obj.get("v")
    if type(v) is not int or v != cls.SCHEMA_VERSION:
        raise WireError(f"{cls.__name__}: unknown schema version {v!r:.30}")
    specs = FIELD_SPECS[cls]
    if len(obj) != len(specs) + 2:
        names = {TYPE_KEY, "v", *(name for name, _ in specs)}
        missing = sorted(names - obj.keys())
        extra = sorted(repr(k)[:40] for k in obj.keys() - names)
        raise WireError(f"{cls.__name__}: missing fields {missing}, unknown fields {extra}")
    kwargs: dict[str, Any] = {}
    for name, f in specs:
        if name not in obj:
            raise WireError(f"{cls.__name__}: missing field {name!r}")
        kwargs[name] = f.check(f"{cls.__name__}.{name}", obj[name])
    msg = cls(**kwargs)
    msg.check()
    return msg


def decode(data: bytes | bytearray | memoryview) -> Message:
    """Unpack and validate one message; raise `WireError` (only) for anything invalid."""
    obj = _unpack(data)
    try:
        return cast(Message, _build(obj))
    except WireError:
        raise
    except Exception as exc:  # a bug in a check must still not take a receiver down
        raise WireError(f"invalid message: {type(exc).__name__}: {exc}") from None
