"""Entry points for the child processes of the bus and clock tests (spawned, so importable).

Kept outside the test modules so a "spawn" child imports only this light module.
"""

from __future__ import annotations

import os
import random
import socket
import time
from typing import Any

import numpy as np

SLOT_SHAPE = (8, 256)  # float64: 16 KiB per value


def free_port() -> int:
    """A TCP port on loopback that was free a moment ago."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def wait_matched(publisher: Any, timeout: float = 10.0) -> None:
    """Until a subscriber's declaration has reached `publisher` (a sparkd `Publisher` or a
    zenoh one), instead of sleeping a fixed time and hoping it has on a loaded host."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if getattr(publisher, "matched", None) or getattr(
            getattr(publisher, "matching_status", None), "matching", False
        ):
            return
        time.sleep(0.02)
    raise AssertionError(f"no subscriber matched within {timeout} s")


def slot_value(cycle: int) -> np.ndarray:
    """The payload the stress writer writes for ``cycle``: a torn mix of two cycles is detectable."""
    base = np.arange(SLOT_SHAPE[0] * SLOT_SHAPE[1], dtype=np.float64).reshape(SLOT_SHAPE)
    return base + float(cycle) * 1e6


# ----------------------------------------------------------------------------- slot buffer


def slot_writer(name: str, hz: float, stop: Any, result: Any) -> None:
    """Write at ``hz`` (busy-paced) until ``stop`` is set; report (writes, seconds)."""
    from sparkd.bus.slot_buffer import SlotBuffer

    buf = SlotBuffer.attach(name)
    base = slot_value(0)
    cycle = 0
    period = 1.0 / hz
    t0 = time.perf_counter()
    while not stop.is_set():
        for _ in range(200):
            cycle += 1
            buf.write(base + float(cycle) * 1e6, cycle, cycle % 32, float(cycle))
            while time.perf_counter() < t0 + cycle * period:
                pass
    result.put(("writer", cycle, time.perf_counter() - t0))
    buf.close()


def slot_reader(name: str, n_reads: int, result: Any) -> None:
    """Read ``n_reads`` values, verify each; report counts (never waits for the writer)."""
    from sparkd.bus.slot_buffer import SlotBuffer

    buf = SlotBuffer.attach(name, max_retries=10_000)
    base = slot_value(0)
    bad = 0
    none = 0  # reads that returned None…
    none_after = 0  # …of them after this reader had got a value once
    distinct = 0
    last_cycle = -1
    backwards = 0
    for _ in range(n_reads):
        r = buf.read(0.0)
        if r is None:
            none += 1
            none_after += last_cycle >= 0
            continue
        c = r.cycle
        if not (np.array_equal(r.value, base + float(c) * 1e6) and r.k == c % 32 and r.stamp == c):
            bad += 1
        if c != last_cycle:
            distinct += 1
            if c < last_cycle:
                backwards += 1
            last_cycle = c
    s = buf.stats
    result.put(
        (
            "reader",
            bad,
            none,
            distinct,
            backwards,
            s.reads,
            s.retries,
            s.checksum_failures,
            s.exhausted,
            none_after,
        )
    )
    buf.close()


# ----------------------------------------------------------------------------- pub/sub


def zenoh_publisher(endpoint: str, n: int, ready: Any, go: Any) -> None:
    """Connect to ``endpoint`` and publish ``n`` BridgeSlots after ``go`` is set."""
    from sparkd.bus import BusSettings, Publisher, open_session
    from sparkd.wire import BridgeSlots, KeySpace

    session = open_session(BusSettings(connect=[endpoint]))
    pub = Publisher(session, KeySpace().bridge_slots, realtime=False)
    ready.set()
    go.wait(30)
    for i in range(n):
        slots = np.full((4, 8), float(i), dtype=np.float32)
        pub.put(
            BridgeSlots(
                stamp=float(i),
                available=float(i),
                cycle=7,
                k=i,
                slots=slots,
                obs_stamp=0.0,
                final=i == n - 1,
            )
        )
    time.sleep(0.5)  # let the link drain before closing
    session.close()


def alive_component(endpoint: str, component: str) -> None:
    """Declare a liveliness token and run until killed."""
    from sparkd.bus import BusSettings, declare_alive, open_session
    from sparkd.wire import KeySpace

    session = open_session(BusSettings(connect=[endpoint]))
    _token = declare_alive(session, KeySpace(), component)
    while True:
        time.sleep(1.0)


# ----------------------------------------------------------------------------- clock


def clock_component(endpoint: str, component: str, n_ticks: int, completed: Any, out: Any) -> None:
    """Follow the lockstep clock: record (tick, component, last tick the driver completed)."""
    from sparkd.bus import BusSettings, open_session
    from sparkd.clock import SimClock

    rng = random.Random(os.getpid())
    session = open_session(BusSettings(connect=[endpoint]))
    clock = SimClock(session, component)
    try:
        for _ in range(n_ticks):
            info = clock.wait_tick(timeout=20.0)
            out.put((info.tick, component, completed.value, clock.now()))
            time.sleep(rng.random() * 0.003)  # "work", so acks arrive in varying order
            clock.ack(info.tick)
        time.sleep(0.3)
    finally:
        clock.close()
        session.close()
