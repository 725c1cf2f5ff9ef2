"""Feeds a local slot buffer from ``bridge/slots`` on zenoh, for a planner on another host.

On the reasoner's host the planner reads the shared-memory slot buffer the reasoner writes. On any
other host this feeder subscribes to ``sparkd/{robot}/bridge/slots`` and writes every valid
``BridgeSlots`` into a local :class:`SlotBuffer` under the same name, so the planner code is
identical on both sides. Messages of another shape are dropped and counted as bad.
"""

from __future__ import annotations

import logging
from typing import Any

import numpy as np
import zenoh

from sparkd.bus.counters import BusCounters
from sparkd.bus.pubsub import Subscriber
from sparkd.bus.slot_buffer import SlotBuffer

log = logging.getLogger(__name__)


class ZenohSlotFeeder:
    """Subscriber on ``bridge/slots`` that writes a local ``SlotBuffer`` (the feeder owns it)."""

    def __init__(
        self,
        session: zenoh.Session,
        key: str,
        buffer_name: str,
        shape: tuple[int, int],
        *,
        counters: BusCounters | None = None,
        checksum: bool = False,
    ) -> None:
        from sparkd.wire import BridgeSlots

        self.key = key
        self.counters = counters if counters is not None else BusCounters()
        self.buffer = SlotBuffer.create(buffer_name, shape, np.float32, checksum=checksum)
        self._sub = Subscriber(
            session, key, callback=self._on_slots, counters=self.counters, msg_type=BridgeSlots
        )

    def _on_slots(self, msg: Any) -> None:
        slots = msg.slots
        if slots.shape != self.buffer.shape:
            self.counters.bad(self.key)
            log.warning(
                "slots of shape %s on %s, buffer holds %s", slots.shape, self.key, self.buffer.shape
            )
            return
        self.buffer.write(slots, int(msg.cycle), int(msg.k), float(msg.stamp), float(msg.available))

    def close(self) -> None:
        """Stop feeding and unlink the buffer."""
        self._sub.close()
        self.buffer.close()
