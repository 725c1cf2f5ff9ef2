"""The sparkd bus: zenoh sessions, typed publishers/subscribers with counters, liveliness tokens,
and the latest-value shared-memory slot buffer between reasoner and planner (DESIGN §1-2)."""

from sparkd.bus.counters import BusCounters, KeyCounts
from sparkd.bus.feeder import ZenohSlotFeeder
from sparkd.bus.liveliness import LivelinessEvent, LivelinessWatcher, declare_alive
from sparkd.bus.pubsub import Publisher, Subscriber
from sparkd.bus.session import (
    BusConfigError,
    BusSettings,
    ZenohSettingsLike,
    make_config,
    open_session,
)
from sparkd.bus.slot_buffer import SlotBuffer, SlotBufferError, SlotRead, SlotReaderStats

__all__ = [
    "BusConfigError",
    "BusCounters",
    "BusSettings",
    "KeyCounts",
    "LivelinessEvent",
    "LivelinessWatcher",
    "Publisher",
    "SlotBuffer",
    "SlotBufferError",
    "SlotRead",
    "SlotReaderStats",
    "Subscriber",
    "ZenohSettingsLike",
    "ZenohSlotFeeder",
    "declare_alive",
    "make_config",
    "open_session",
]
