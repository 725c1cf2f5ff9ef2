"""`decode` must raise `WireError` and nothing else, whatever the bytes.

Over 10k seeded payloads: bit flips, truncations and splices of valid messages, random bytes,
random msgpack structures, and valid maps with one field swapped for a hostile value (wrong
type, wrong dtype, NaN/inf, oversized or lying array headers). Whatever still decodes must be a
valid message: it re-encodes and decodes to itself.
"""

from __future__ import annotations

from typing import Any

import msgpack
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from wire_samples import samples

from sparkd.wire import EXT_NDARRAY, WireError, WireMessage, decode, encode


def _check(data: bytes) -> bool:
    """Decode `data`; return True if it was accepted (and then must be self-consistent)."""
    try:
        msg = decode(data)
    except WireError:
        return False
    assert isinstance(msg, WireMessage)
    assert decode(encode(msg)) == msg
    return True


def _mutate(rng: np.random.Generator, data: bytes) -> bytes:
    buf = bytearray(data)
    op = rng.integers(6)
    if op == 0:  # flip a few bits
        for _ in range(rng.integers(1, 9)):
            i = rng.integers(len(buf))
            buf[i] ^= 1 << int(rng.integers(8))
    elif op == 1:  # truncate
        del buf[rng.integers(len(buf)) :]
    elif op == 2:  # overwrite a byte with a msgpack marker
        buf[rng.integers(len(buf))] = int(rng.choice([0xC1, 0xDC, 0xDD, 0xDE, 0xDF, 0xC7, 0xC9]))
    elif op == 3:  # insert random bytes
        i = rng.integers(len(buf) + 1)
        buf[i:i] = rng.bytes(int(rng.integers(1, 9)))
    elif op == 4:  # delete a span
        i = rng.integers(len(buf))
        del buf[i : i + rng.integers(1, 9)]
    else:  # append trailing bytes
        buf += rng.bytes(int(rng.integers(1, 5)))
    return bytes(buf)


def test_mutated_valid_messages() -> None:
    rng = np.random.default_rng(1234)
    bases = [encode(m) for m in samples()]
    accepted = 0
    for i in range(6000):
        accepted += _check(_mutate(rng, bases[i % len(bases)]))
    # Flipped value bits can leave a valid message; most mutations must be caught.
    assert 0 < accepted < 3000


def test_random_bytes() -> None:
    rng = np.random.default_rng(99)
    for _ in range(2000):
        assert not _check(rng.bytes(int(rng.integers(0, 64))))


def _random_obj(rng: np.random.Generator, depth: int = 0) -> Any:
    kind = rng.integers(10 if depth < 4 else 6)
    if kind == 0:
        return int(rng.integers(-(2**63), 2**63 - 1))
    if kind == 1:
        return float(rng.choice([0.5, np.nan, np.inf, -np.inf, 1e308]))
    if kind == 2:
        return rng.bytes(int(rng.integers(0, 8))).decode("latin-1")
    if kind == 3:
        return rng.bytes(int(rng.integers(0, 8)))
    if kind == 4:
        return msgpack.ExtType(int(rng.integers(0, 128)), rng.bytes(int(rng.integers(0, 24))))
    if kind == 5:
        return bool(rng.integers(2))
    if kind in (6, 7):
        return [_random_obj(rng, depth + 1) for _ in range(rng.integers(0, 4))]
    keys = ["type", "v", "seq", "stamp", "hidden", "layers", "k", "cycle"]
    return {str(rng.choice(keys)): _random_obj(rng, depth + 1) for _ in range(rng.integers(0, 6))}


def test_random_msgpack_structures() -> None:
    rng = np.random.default_rng(7)
    for _ in range(1500):
        assert not _check(msgpack.packb(_random_obj(rng), use_bin_type=True))


def _hostile_value(rng: np.random.Generator) -> Any:
    """A value no field accepts: wrong type, or an array ext that is wrong in one chosen way."""
    kind = int(rng.integers(8))
    if kind == 0:
        return [float("nan")]
    if kind == 1:
        return {"a": [1]}
    if kind == 2:
        return "x" * int(rng.integers(5000, 70000))
    if kind == 3:
        return None
    ndim = int(rng.integers(0, 10))
    shape = [int(rng.choice([0, 1, 3, 65, 1025, 2**20, 2**32 - 1])) for _ in range(ndim)]
    dtype = bytes(rng.choice([b"|u1", b"<f2", b"<f4", b"<f8"]))
    size = int(np.prod(shape, dtype=object)) * int(dtype[2:3].decode())
    lying = kind == 5 or size > 4096
    if lying:  # data shorter or longer than the header claims
        size = max(0, min(size, 4096) + int(rng.choice([-3, -1, 1, 5])))
    if kind == 4:  # a dtype no field uses
        dtype = bytes(rng.choice([b"<i8", b">f4", b"O", b"\xff\xff", b"<U8"]))
    head = dtype.ljust(4, b"\0") + bytes([ndim, 0, 0, 0])
    head += b"".join(n.to_bytes(4, "little") for n in shape)
    head += b"\0" * (-len(head) % 8)
    if kind == 6 and not lying and dtype != b"|u1":  # right length, but not finite
        body = np.full(size // int(dtype[2:3].decode()), np.nan, dtype.decode()).tobytes()
    else:
        body = rng.bytes(size)
        kind = 7
    # kind 7: a well-formed array under an unknown ext code
    return msgpack.ExtType(EXT_NDARRAY if kind != 7 else int(rng.integers(2, 128)), head + body)


def test_hostile_fields() -> None:
    rng = np.random.default_rng(5)
    maps = [msgpack.unpackb(encode(m), raw=False) for m in samples()]
    for i in range(1500):
        obj = dict(maps[i % len(maps)])
        obj[str(rng.choice(list(obj)))] = _hostile_value(rng)
        assert not _check(msgpack.packb(obj, use_bin_type=True))


@settings(max_examples=300, deadline=None)
@given(st.binary(max_size=200))
def test_hypothesis_bytes(data: bytes) -> None:
    _check(data)


def test_deep_nesting_and_huge_headers() -> None:
    bombs = [
        b"\x91" * 100_000,  # nested one-element arrays
        b"\x81\xa1a" * 50_000,  # nested maps
        b"\xdd\xff\xff\xff\xff",  # array of 2**32-1 items, no items
        b"\xdf\xff\xff\xff\xff",  # map of 2**32-1 pairs
        b"\xdb\xff\xff\xff\xff",  # str of 4 GiB
        b"\xc6\xff\xff\xff\xff",  # bin of 4 GiB
        b"\xc9\xff\xff\xff\xff\x01",  # ext of 4 GiB
        b"\xd6\xff\x00\x00\x00\x01",  # a msgpack timestamp (ext -1) instead of a map
        b"\xc7\x03\xff\x00\x00\x00",  # a malformed timestamp
        b"\x81\xa4type\xd6\xff\x00\x00\x00\x01",  # a timestamp as the type tag
    ]
    for data in bombs:
        assert not _check(data)
