"""Latest-value slot buffer in shared memory: one writer, many lock-free readers (a seqlock).

The reasoner writes the newest bridge slots (N, d) here after every token; the planner reads
whatever is newest with its version (cycle, k) and age, and never waits for the writer.

Layout of the shared block (little-endian, fields 8-byte aligned)::

    [0, 8)      seq        uint64  seqlock word, on its own 64-byte line; 0 = never written
    [64, 192)   static     magic, layout version, payload bytes, ndim, dtype, shape[8], flags
    [192, 240)  meta       cycle i64, k i64, stamp f64, available f64, checksum u64, writes u64
    [256, ...)  payload    the value, C order

Protocol. The writer bumps ``seq`` to an odd value, writes meta and payload, then bumps it to the
next even value. A reader loads ``seq`` (retry while odd), copies meta and payload, loads ``seq``
again and retries when it changed. Readers take no lock and never block: after
``max_retries`` failed attempts they return the last value they read successfully (and count it
as ``exhausted``), so a writer preempted in the middle of a write cannot stall the planner.

Why this is safe without explicit fences. ``seq`` is read and written through a numpy uint64
view of an 8-byte aligned address, which numpy performs as one aligned 64-bit load/store; on
x86-64 those are single-copy atomic. x86 is TSO: stores are not reordered with other stores and
loads are not reordered with other loads, so (writer) seq-odd → data → seq-even and (reader)
seq → data → seq are observed in program order. The compiler cannot move memory accesses across
the opaque C calls (numpy ufunc/copy, struct.pack_into) that separate the steps. On weakly ordered
CPUs (aarch64, e.g. Jetson) this argument does not hold, so the buffer offers a CRC32 checksum of
meta + payload (``checksum=True`` at creation): readers verify it and treat a mismatch like a
torn read. The tests run with the checksum on and additionally verify every payload.

Linux only for ``attach`` without the resource tracker (readers map ``/dev/shm/NAME`` directly,
so a reader process exiting never unlinks the writer's block); elsewhere it falls back to
``multiprocessing.shared_memory``.
"""

from __future__ import annotations

import logging
import mmap
import os
import struct
import sys
import zlib
from dataclasses import dataclass
from multiprocessing import resource_tracker, shared_memory
from typing import Any

import numpy as np
import numpy.typing as npt

log = logging.getLogger(__name__)

MAGIC = 0x534B5053  # "SPKS"
LAYOUT_VERSION = 1
MAX_NDIM = 8
_STATIC_OFF = 64
_STATIC = struct.Struct("<IIQI16s8qI")  # magic, version, nbytes, ndim, dtype, shape[8], flags
_META_OFF = 192
_META = struct.Struct("<qqddQQ")  # cycle, k, stamp, available, checksum, writes
_META_NOCRC = struct.Struct("<qqdd")
_PAYLOAD_OFF = 256
_FLAG_CHECKSUM = 1


class SlotBufferError(RuntimeError):
    """The shared block is missing, of another layout, or the value does not fit."""


@dataclass(frozen=True, slots=True)
class SlotRead:
    """One consistent snapshot of the slot: value (a private copy) and its version."""

    value: npt.NDArray[Any]
    cycle: int
    k: int
    stamp: float
    age: float  # now - stamp, in clock seconds
    available: float = -1.0  # virtual time the writer said the value may be used (DESIGN §3)


@dataclass(slots=True)
class SlotReaderStats:
    """Per-reader counters (readers live in other processes; these are local to each)."""

    reads: int = 0  # successful reads returning a value
    retries: int = 0  # attempts repeated because seq was odd or changed (torn read avoided)
    checksum_failures: int = 0  # seq looked consistent but the checksum did not match
    exhausted: int = 0  # max_retries reached: returned the previous value instead of waiting
    empty: int = 0  # reads before the first write


def _checksum(meta_nocrc: bytes, payload: npt.NDArray[Any]) -> int:
    return zlib.crc32(payload.data, zlib.crc32(meta_nocrc))


class SlotBuffer:
    """Seqlock slot buffer over a named shared-memory block. See the module docstring."""

    def __init__(
        self,
        buf: memoryview,
        name: str,
        *,
        owner: bool,
        closer: Any,
        max_retries: int = 1000,
    ) -> None:
        self._buf = buf
        self.name = name
        self._owner = owner
        self._closer = closer
        self.max_retries = max_retries
        magic, version, nbytes, ndim, dtype_raw, *rest = _STATIC.unpack_from(buf, _STATIC_OFF)
        if magic != MAGIC or version != LAYOUT_VERSION:
            raise SlotBufferError(
                f"shared block {name!r} is not a sparkd slot buffer v{LAYOUT_VERSION} "
                f"(magic {magic:#x}, version {version})"
            )
        shape_all, flags = rest[:MAX_NDIM], rest[MAX_NDIM]
        self.shape: tuple[int, ...] = tuple(int(x) for x in shape_all[:ndim])
        self.dtype = np.dtype(dtype_raw.rstrip(b"\0").decode())
        self.nbytes = int(nbytes)
        self.checksum = bool(flags & _FLAG_CHECKSUM)
        self._seq = np.frombuffer(buf, dtype=np.uint64, count=1, offset=0)  # the seqlock word
        self._payload = np.frombuffer(buf, dtype=self.dtype, count=self.nbytes // self.dtype.itemsize, offset=_PAYLOAD_OFF).reshape(self.shape)  # fmt: skip
        self._writes = 0
        self._last: SlotRead | None = None
        self.stats = SlotReaderStats()

    # ----------------------------------------------------------------- lifecycle
    @classmethod
    def create(
        cls,
        name: str,
        shape: tuple[int, ...],
        dtype: npt.DTypeLike,
        *,
        checksum: bool = False,
    ) -> SlotBuffer:
        """Create the named block (the writer's side); it is unlinked by ``close()``."""
        dt = np.dtype(dtype)
        if len(shape) > MAX_NDIM or any(d < 0 for d in shape):
            raise SlotBufferError(f"shape {shape} must have at most {MAX_NDIM} non-negative dims")
        if dt.hasobject or len(dt.str) > 16:
            raise SlotBufferError(f"dtype {dt} cannot live in shared memory")
        nbytes = int(np.prod(shape, dtype=np.int64)) * dt.itemsize
        shm = shared_memory.SharedMemory(name=name, create=True, size=_PAYLOAD_OFF + max(nbytes, 1))
        assert shm.buf is not None
        dims = list(shape) + [0] * (MAX_NDIM - len(shape))
        flags = _FLAG_CHECKSUM if checksum else 0
        _STATIC.pack_into(
            shm.buf, _STATIC_OFF, MAGIC, LAYOUT_VERSION, nbytes, len(shape), dt.str.encode(), *dims, flags
        )  # fmt: skip
        return cls(shm.buf, name, owner=True, closer=shm)

    @classmethod
    def attach(cls, name: str, *, max_retries: int = 1000) -> SlotBuffer:
        """Map an existing block for reading (any process on this host)."""
        path = f"/dev/shm/{name.lstrip('/')}"
        if sys.platform.startswith("linux"):
            try:
                fd = os.open(path, os.O_RDWR)
            except FileNotFoundError as e:
                raise SlotBufferError(f"no slot buffer named {name!r} ({path})") from e
            try:
                mm = mmap.mmap(fd, 0)
            finally:
                os.close(fd)
            return cls(memoryview(mm), name, owner=False, closer=mm, max_retries=max_retries)
        try:  # pragma: no cover - non-Linux fallback
            shm = shared_memory.SharedMemory(name=name, create=False)
        except FileNotFoundError as e:  # pragma: no cover
            raise SlotBufferError(f"no slot buffer named {name!r}") from e
        resource_tracker.unregister(shm._name, "shared_memory")  # pragma: no cover
        assert shm.buf is not None  # pragma: no cover
        return cls(
            shm.buf, name, owner=False, closer=shm, max_retries=max_retries
        )  # pragma: no cover

    def close(self) -> None:
        """Release the mapping; the creator also unlinks the block."""
        # numpy views hold buffer exports; drop them before the mmap can close.
        del self._seq, self._payload
        self._buf.release()
        if isinstance(self._closer, shared_memory.SharedMemory):
            self._closer.close()
            if self._owner:
                self._closer.unlink()
        else:
            self._closer.close()

    def __enter__(self) -> SlotBuffer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ----------------------------------------------------------------- writer
    def write(
        self, value: npt.ArrayLike, cycle: int, k: int, stamp: float, available: float | None = None
    ) -> None:
        """Publish ``value`` (shape/dtype of the buffer) as the newest slot. Single writer only.

        ``available`` (default ``stamp``) is stored for readers that honour DESIGN §3 delivery.
        """
        avail = stamp if available is None else available
        arr = np.ascontiguousarray(value, dtype=self.dtype)
        if arr.shape != self.shape:
            raise SlotBufferError(f"value shape {arr.shape} != slot buffer shape {self.shape}")
        self._writes += 1
        crc = 0
        if self.checksum:
            crc = _checksum(_META_NOCRC.pack(cycle, k, stamp, avail), arr)
        s = int(self._seq[0])
        self._seq[0] = s + 1  # odd: write in progress
        _META.pack_into(self._buf, _META_OFF, cycle, k, stamp, avail, crc, self._writes)
        np.copyto(self._payload, arr)
        self._seq[0] = s + 2  # even: consistent

    @property
    def writes(self) -> int:
        """Number of writes published (0 before the first; read from the block)."""
        return int(self._seq[0]) // 2

    def version(self) -> int:
        """The raw sequence word (even = stable): a cheap poll for "has anything new arrived"."""
        return int(self._seq[0])

    # ----------------------------------------------------------------- readers
    def read(self, now: float) -> SlotRead | None:
        """Newest consistent value, or None before the first write. Never blocks."""
        stats = self.stats
        seq = self._seq
        for _ in range(self.max_retries):
            s1 = int(seq[0])
            if s1 == 0:
                stats.empty += 1
                return None
            if s1 & 1:
                stats.retries += 1
                continue
            meta = bytes(self._buf[_META_OFF : _META_OFF + _META.size])
            value = self._payload.copy()
            if int(seq[0]) != s1:
                stats.retries += 1
                continue
            cycle, k, stamp, avail, crc, _writes = _META.unpack(meta)
            if self.checksum and crc != _checksum(meta[: _META_NOCRC.size], value):
                stats.checksum_failures += 1
                stats.retries += 1
                continue
            stats.reads += 1
            self._last = SlotRead(value, int(cycle), int(k), stamp, now - stamp, avail)
            return self._last
        stats.exhausted += 1
        last = self._last
        if last is None:
            return None
        return SlotRead(
            last.value, last.cycle, last.k, last.stamp, now - last.stamp, last.available
        )
