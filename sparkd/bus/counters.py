"""Per-key message counters: sent, received, bad payloads, and missed messages (sequence gaps).

Nothing on the bus drops silently: a publisher counts what it sends, a subscriber counts what it
receives, what it could not decode, and every sequence number it never saw. These feed
``sparkd_bad_messages_total{key}`` / ``sparkd_missed_messages_total{key}`` on ``/metrics``.

Gap accounting assumes one publisher per key (sparkd's layout: each key has one owner). A gap from
seq ``a`` to ``b > a + 1`` counts ``b - a - 1`` missed. A sequence number that does not advance
(``b <= a``) means the publisher restarted (its counter starts again at 1): that is counted as a
``reset``, not as missed messages, and tracking continues from ``b``.

Thread-safe: zenoh callbacks run on zenoh's threads while the control plane reads snapshots.
"""

from __future__ import annotations

import threading
from dataclasses import asdict, dataclass


@dataclass(slots=True)
class KeyCounts:
    """Counts for one key."""

    sent: int = 0
    received: int = 0
    bad: int = 0
    missed: int = 0
    resets: int = 0
    last_seq: int | None = None


class BusCounters:
    """Thread-safe counters keyed by zenoh key expression."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._keys: dict[str, KeyCounts] = {}

    def _get(self, key: str) -> KeyCounts:
        c = self._keys.get(key)
        if c is None:
            c = self._keys[key] = KeyCounts()
        return c

    def sent(self, key: str, n: int = 1) -> None:
        """A publisher put ``n`` messages on ``key``."""
        with self._lock:
            self._get(key).sent += n

    def bad(self, key: str) -> None:
        """A payload on ``key`` failed to decode or validate and was dropped."""
        with self._lock:
            self._get(key).bad += 1

    def received(self, key: str, seq: int) -> int:
        """A valid message with sequence number ``seq`` arrived; returns how many were missed."""
        with self._lock:
            c = self._get(key)
            c.received += 1
            gap = 0
            if c.last_seq is not None:
                if seq > c.last_seq + 1:
                    gap = seq - c.last_seq - 1
                    c.missed += gap
                elif seq <= c.last_seq:
                    c.resets += 1
            c.last_seq = seq
            return gap

    def get(self, key: str) -> KeyCounts:
        """A copy of the counts for ``key`` (zeros if never seen)."""
        with self._lock:
            c = self._keys.get(key, KeyCounts())
            return KeyCounts(c.sent, c.received, c.bad, c.missed, c.resets, c.last_seq)

    def snapshot(self) -> dict[str, dict[str, int]]:
        """``{key: {sent, received, bad, missed, resets}}`` — a consistent copy."""
        with self._lock:
            out: dict[str, dict[str, int]] = {}
            for key, c in self._keys.items():
                d = asdict(c)
                d.pop("last_seq")
                out[key] = d
            return out
