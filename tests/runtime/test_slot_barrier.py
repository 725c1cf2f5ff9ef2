"""The planner's sim-clock slot barrier: slots released by the reasoner in tick n − 1 are used at
tick n+1 however late zenoh delivers them, because the planner waits for the reasoner's ack of
tick n − 1 (sent after those slots, on the same link and priority) before reading.

Real zenoh sessions on loopback; the reasoner's side is played by hand so its slot can be made to
arrive late (what CPU load did to a benchmark run)."""

from __future__ import annotations

import threading
import time
from types import SimpleNamespace
from typing import Any

import numpy as np

from sparkd.bus.counters import BusCounters
from sparkd.bus.pubsub import Publisher
from sparkd.clock import SimClock
from sparkd.runtime.planner import SlotSource
from sparkd.wire import BridgeSlots, ClockAck, ClockTick, KeySpace

DT = 0.05
KEYS = KeySpace(prefix="sparkd", robot="barrier")


def _planner_side(session: Any) -> tuple[SimClock, SlotSource]:
    """The planner's clock follower and slot source, on a stand-in for its `Component`."""
    counters = BusCounters()
    sim = SimClock(session, "planner", keys=KEYS, counters=counters)
    comp = SimpleNamespace(
        session=session,
        keys=KEYS,
        counters=counters,
        args=SimpleNamespace(dt=DT),
        closing=lambda x: x,
        sim=sim,
    )
    return sim, SlotSource(comp)  # type: ignore[arg-type]


def _slot(available: float) -> BridgeSlots:
    return BridgeSlots(
        stamp=available,
        available=available,
        cycle=1,
        k=1,
        slots=np.ones((8, 16), np.float32),
        obs_stamp=0.0,
        final=False,
    )


def _wait(pred: Any, timeout: float = 5.0) -> None:
    end = time.monotonic() + timeout
    while not pred():
        assert time.monotonic() < end, "condition not reached"
        time.sleep(0.01)


def test_late_slot_is_waited_for_not_missed(loopback_sessions: tuple[Any, Any]) -> None:
    hub, planner_session = loopback_sessions
    sim, src = _planner_side(planner_session)
    ticks = Publisher(hub, KEYS.clock, realtime=False)
    acks = Publisher(hub, KEYS.clock_ack("reasoner"), realtime=False)
    slots = Publisher(hub, KEYS.bridge_slots, realtime=False)
    time.sleep(0.3)  # subscriptions propagated
    try:
        acks.put(ClockAck(stamp=DT, tick=1, component="reasoner"))  # the reasoner takes part
        _wait(lambda: src._acks is not None and src._acks.acked("reasoner") == 1)
        # Tick 3 is here, but the reasoner's output of tick 2 (available at t = 0.1, usable from
        # t = 0.15 + dt) and its ack of tick 2 are still on their way.
        now = 3 * DT + 0.02
        ticks.put(ClockTick(stamp=now, tick=3, sim_time=now, dt=DT))
        _wait(lambda: sim.last_tick is not None and sim.last_tick.tick == 3)

        def late_reasoner() -> None:
            time.sleep(0.4)
            slots.put(_slot(available=2 * DT))
            acks.put(ClockAck(stamp=2 * DT, tick=2, component="reasoner"))

        threading.Thread(target=late_reasoner, daemon=True).start()
        t0 = time.monotonic()
        got = src.read(now)
        waited = time.monotonic() - t0
        assert got is not None, "the slot released in tick 2 was missed"
        assert got[1:3] == (1, 1) and waited >= 0.3
        assert src.barrier_timeouts == 0
    finally:
        for x in (ticks, acks, slots, sim):
            x.close()


def test_no_wait_without_a_reasoner_in_the_lockstep(loopback_sessions: tuple[Any, Any]) -> None:
    hub, planner_session = loopback_sessions
    sim, src = _planner_side(planner_session)
    ticks = Publisher(hub, KEYS.clock, realtime=False)
    time.sleep(0.3)
    try:
        ticks.put(ClockTick(stamp=DT, tick=5, sim_time=5 * DT, dt=DT))
        _wait(lambda: sim.last_tick is not None)
        t0 = time.monotonic()
        assert src.read(5 * DT) is None
        assert time.monotonic() - t0 < 1.0 and src.barrier_timeouts == 0
    finally:
        ticks.close()
        sim.close()
