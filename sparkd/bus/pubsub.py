"""Typed zenoh publishers and subscribers that speak ``sparkd.wire`` and count everything.

``Publisher`` owns the sequence number of its key (callers build messages with ``seq=0``), encodes
with msgpack (never pickle) and, for real-time keys, publishes with ``CongestionControl.DROP``,
``express=True`` (no batching) and ``Priority.REAL_TIME``: a slow subscriber loses old messages
instead of delaying new ones, and the receiver counts the gap.

``Subscriber`` decodes on zenoh's callback thread and never lets an exception escape into it: a
payload that fails ``sparkd.wire.decode`` (or is of the wrong message type) is dropped and counted
as ``bad``; sequence gaps are counted as ``missed``. With ``latest=True`` the newest message is kept
in a single reference (a lock-free latest-value slot; one pointer store under the GIL) and read
with ``.latest()``. We keep the callback instead of ``RingChannel(1)`` so every arrival — not just
the ones a consumer happens to pull — is counted, and a ring overwrite is never mistaken for a
network drop.
"""

from __future__ import annotations

import dataclasses
import logging
import threading
from collections.abc import Callable
from typing import Any

import zenoh

from sparkd.bus.counters import BusCounters
from sparkd.wire import WireError, decode, encode

log = logging.getLogger(__name__)

Message = Any  # a frozen sparkd.wire message dataclass (has v, seq, stamp)


class PublisherClosed(RuntimeError):
    """put() on a publisher that was closed."""


class Publisher:
    """Publishes wire messages on one key; replaces ``msg.seq`` with its own counter (from 1)."""

    def __init__(
        self,
        session: zenoh.Session,
        key: str,
        *,
        realtime: bool = True,
        counters: BusCounters | None = None,
    ) -> None:
        self.key = key
        self.counters = counters if counters is not None else BusCounters()
        self._seq = 0
        self._lock = threading.Lock()  # put() may be called from several tasks' threads
        self._closed = False
        if realtime:
            self._pub = session.declare_publisher(
                key,
                congestion_control=zenoh.CongestionControl.DROP,
                express=True,
                priority=zenoh.Priority.REAL_TIME,
            )
        else:
            self._pub = session.declare_publisher(
                key, congestion_control=zenoh.CongestionControl.BLOCK
            )

    @property
    def matched(self) -> bool:
        """Whether a subscriber's declaration for this key has reached the session (zenoh's
        matching status), so what is put now is routed to it."""
        status: Any = self._pub.matching_status  # a MatchingStatus (zenoh's stubs say bool)
        return bool(getattr(status, "matching", status))

    @property
    def seq(self) -> int:
        """Sequence number of the last message put (0 before the first)."""
        return self._seq

    def put(self, msg: Message) -> Message:
        """Stamp ``msg`` with the next sequence number, encode and publish it; returns the sent message."""
        with self._lock:
            if self._closed:
                raise PublisherClosed(f"publisher for {self.key!r} is closed")
            self._seq += 1
            out = dataclasses.replace(msg, seq=self._seq)
            self._pub.put(encode(out))
        self.counters.sent(self.key)
        return out

    def close(self) -> None:
        """Undeclare the publisher (once; never while a put() on another thread is under way:
        zenoh's binding refuses that with "Already borrowed")."""
        with self._lock:
            if self._closed:
                return
            self._closed = True
            self._pub.undeclare()  # type: ignore[no-untyped-call]

    def __enter__(self) -> Publisher:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class Subscriber:
    """Decodes and counts messages on one key; calls ``callback`` and/or keeps the latest value."""

    def __init__(
        self,
        session: zenoh.Session,
        key: str,
        *,
        callback: Callable[[Message], None] | None = None,
        latest: bool = False,
        counters: BusCounters | None = None,
        msg_type: type | None = None,
        direct: bool = False,
    ) -> None:
        """``direct=True`` runs decoding on zenoh's network thread itself (no hand-off to a Python
        thread: lower latency, but a slow callback then delays zenoh's receive path)."""
        if callback is None and not latest:
            raise ValueError(f"Subscriber({key!r}) needs a callback or latest=True")
        self.key = key
        self.counters = counters if counters is not None else BusCounters()
        self._callback = callback
        self._keep_latest = latest
        self._msg_type = msg_type
        self._latest: Message | None = None
        handler = zenoh.handlers.Callback(self._on_sample, indirect=not direct)
        self._sub = session.declare_subscriber(key, handler)

    def _on_sample(self, sample: zenoh.Sample) -> None:
        # Runs on zenoh's receive thread: must never raise.
        try:
            msg = decode(sample.payload.to_bytes())
        except WireError as e:
            self.counters.bad(self.key)
            log.debug("bad payload on %s: %s", self.key, e)
            return
        except Exception:  # a decoder bug must not kill zenoh's thread either
            self.counters.bad(self.key)
            log.exception("decoder failed on %s", self.key)
            return
        if self._msg_type is not None and not isinstance(msg, self._msg_type):
            self.counters.bad(self.key)
            log.debug("unexpected %s on %s", type(msg).__name__, self.key)
            return
        self.counters.received(self.key, int(msg.seq))
        if self._keep_latest:
            self._latest = msg  # single reference store: the lock-free latest slot
        if self._callback is not None:
            try:
                self._callback(msg)
            except Exception:
                log.exception("subscriber callback on %s raised", self.key)

    def latest(self) -> Message | None:
        """The newest message received (None before the first); does not consume it."""
        return self._latest

    def close(self) -> None:
        """Undeclare the subscriber."""
        self._sub.undeclare()  # type: ignore[no-untyped-call]

    def __enter__(self) -> Subscriber:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
