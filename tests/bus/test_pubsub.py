"""Cross-process pub/sub on loopback: the parent listens on a free port, a spawned child connects."""

from __future__ import annotations

import multiprocessing as mp
import os
import sys
import time

import numpy as np
import pytest
import zenoh

from sparkd.bus import (
    BusConfigError,
    BusCounters,
    BusSettings,
    Subscriber,
    make_config,
    open_session,
)
from sparkd.wire import BridgeSlots, KeySpace

sys.path.insert(0, os.path.dirname(__file__))
import bus_procs


def test_messages_cross_processes_in_order_and_decoded(
    listener: zenoh.Session, endpoint: str
) -> None:
    n = 200
    key = KeySpace().bridge_slots
    counters = BusCounters()
    got: list[BridgeSlots] = []
    sub = Subscriber(listener, key, callback=got.append, counters=counters, msg_type=BridgeSlots)
    ctx = mp.get_context("spawn")
    ready, go = ctx.Event(), ctx.Event()
    child = ctx.Process(target=bus_procs.zenoh_publisher, args=(endpoint, n, ready, go))
    child.start()
    try:
        assert ready.wait(30)
        time.sleep(0.5)  # our subscription reaches the child's session
        go.set()
        deadline = time.monotonic() + 15
        while len(got) < n and time.monotonic() < deadline:
            time.sleep(0.02)
        child.join(15)
        assert child.exitcode == 0
    finally:
        if child.is_alive():
            child.kill()
        sub.close()
    assert [m.seq for m in got] == list(range(1, n + 1))
    assert [m.k for m in got] == list(range(n)) and got[-1].final
    assert got[57].slots.dtype == np.float32 and np.all(got[57].slots == 57.0)
    assert counters.get(key).missed == 0 and counters.get(key).bad == 0


def test_settings_are_validated_before_zenoh() -> None:
    with pytest.raises(BusConfigError, match="'robot'"):
        make_config(BusSettings(mode="robot"))
    with pytest.raises(BusConfigError, match=r"127\.0\.0\.1:7447"):
        make_config(BusSettings(connect=["127.0.0.1:7447"]))
    cfg = make_config(BusSettings(listen=["tcp/127.0.0.1:1"], multicast_scouting=False))
    assert "tcp/127.0.0.1:1" in cfg.get_json("listen/endpoints")
    assert cfg.get_json("scouting/multicast/enabled") == "false"


def test_busy_port_is_a_clear_error(listener: zenoh.Session, endpoint: str) -> None:
    with pytest.raises(BusConfigError, match="cannot open zenoh session"):
        open_session(BusSettings(listen=[endpoint]))


def test_slot_feeder_writes_zenoh_slots_into_a_local_buffer(
    listener: zenoh.Session, endpoint: str
) -> None:
    import uuid

    from sparkd.bus import Publisher, SlotBuffer, ZenohSlotFeeder

    key = KeySpace().bridge_slots
    remote = open_session(BusSettings(connect=[endpoint]))
    feeder = ZenohSlotFeeder(remote, key, f"sparkd-test-{uuid.uuid4().hex[:8]}", (4, 8))
    reader = SlotBuffer.attach(feeder.buffer.name)
    # lossless QoS: a real-time publisher may drop on congestion (by design; it lost the last,
    # malformed message on a loaded host), and this test is about what the feeder does
    pub = Publisher(listener, key, realtime=False)
    try:
        bus_procs.wait_matched(pub)
        for k in range(1, 4):
            slots = np.full((4, 8), float(k), np.float32)
            pub.put(BridgeSlots(stamp=1.0 * k, available=1.5 * k, cycle=3, k=k, slots=slots, obs_stamp=0.5, final=False))  # fmt: skip
        pub.put(BridgeSlots(stamp=9.0, available=9.0, cycle=3, k=9, slots=np.zeros((2, 8), np.float32), obs_stamp=0.5, final=True))  # fmt: skip
        deadline = time.monotonic() + 10
        while feeder.counters.get(key).bad == 0 and time.monotonic() < deadline:
            time.sleep(0.02)
        got = reader.read(4.0)
        assert got is not None and (got.cycle, got.k, got.stamp, got.available) == (3, 3, 3.0, 4.5)
        assert np.all(got.value == 3.0) and got.age == pytest.approx(1.0)
        assert feeder.counters.get(key).bad == 1  # the (2, 8) message did not fit and was counted
    finally:  # a failure must not leave the shared memory to another test's garbage collection
        reader.close()
        feeder.close()
        pub.close()
        remote.close()


def test_a_closed_publisher_refuses_puts_and_closes_once(listener: zenoh.Session) -> None:
    """close() and put() serialise: a put racing a close either goes out or raises
    PublisherClosed, never zenoh's "Already borrowed" (a flaky clock test found that race)."""
    import threading

    from sparkd.bus.pubsub import Publisher, PublisherClosed
    from sparkd.wire import ClockAck

    keys = KeySpace()
    pub = Publisher(listener, keys.clock_ack("racer"), realtime=False)
    sent, refused, other = [0], [0], []
    going = threading.Event()

    # puts until the publisher refuses one, so the close always lands mid-stream
    def spam() -> None:
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline:
            try:
                pub.put(ClockAck(stamp=0.0, tick=sent[0], component="racer"))
                sent[0] += 1
                if sent[0] == 200:
                    going.set()
            except PublisherClosed:
                refused[0] += 1
                return
            except Exception as e:  # any other error is the bug
                other.append(e)
                return

    t = threading.Thread(target=spam)
    t.start()
    assert going.wait(30.0), "the putting thread never got going"
    pub.close()
    t.join(30.0)
    pub.close()  # a second close is a no-op
    assert not t.is_alive()
    assert not other, other[:3]
    assert sent[0] >= 200 and refused[0] == 1
    with pytest.raises(PublisherClosed, match="closed"):
        pub.put(ClockAck(stamp=0.0, tick=0, component="racer"))
