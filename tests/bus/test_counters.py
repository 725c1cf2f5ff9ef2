"""Counters: sequence gaps, publisher restarts and bad payloads — unit and over real zenoh."""

from __future__ import annotations

import dataclasses
import threading
import time

import numpy as np
import zenoh
from bus_procs import wait_matched

from sparkd.bus import BusCounters, Publisher, Subscriber
from sparkd.wire import BridgeSlots, KeySpace, VlmToken, encode


def _slots(seq: int) -> BridgeSlots:
    return BridgeSlots(
        seq=seq, stamp=0.0, available=0.0, cycle=1, k=seq, slots=np.zeros((2, 4), np.float32),
        obs_stamp=0.0, final=False,
    )  # fmt: skip


def _wait(pred: object, timeout: float = 5.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if pred():  # type: ignore[operator]
            return True
        time.sleep(0.01)
    return False


def test_gap_of_n_counts_n_missed_and_restart_is_a_reset() -> None:
    c = BusCounters()
    assert [c.received("k", s) for s in (1, 2, 5)] == [0, 0, 2]
    assert c.get("k").missed == 2
    c.received("k", 1)  # publisher restarted
    c.received("k", 2)
    snap = c.snapshot()["k"]
    assert snap == {"sent": 0, "received": 5, "bad": 0, "missed": 2, "resets": 1}


def test_counters_are_thread_safe() -> None:
    c = BusCounters()

    def work() -> None:
        for _ in range(5000):
            c.sent("k")
            c.bad("k")

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert c.get("k").sent == 20000 and c.get("k").bad == 20000


def test_zenoh_gaps_and_bad_payloads_are_counted(
    listener: zenoh.Session, connector: zenoh.Session
) -> None:
    key = KeySpace().bridge_slots
    counters = BusCounters()
    seen: list[int] = []
    sub = Subscriber(connector, key, callback=lambda m: seen.append(m.seq), counters=counters, msg_type=BridgeSlots)  # fmt: skip
    raw = listener.declare_publisher(key, congestion_control=zenoh.CongestionControl.BLOCK)
    wait_matched(raw)  # the subscription has reached the listener side
    for s in (1, 2, 5):
        raw.put(encode(_slots(s)))
    raw.put(b"\x93not msgpack of a message")
    raw.put(
        encode(VlmToken(stamp=0.0, available=0.0, cycle=1, k=1, token_id=3, text="a", final=False))
    )
    raw.put(encode(_slots(6))[:-3])  # truncated
    assert _wait(lambda: counters.get(key).bad == 3 and counters.get(key).received == 3)
    assert seen == [1, 2, 5]
    assert counters.snapshot()[key] == {
        "sent": 0,
        "received": 3,
        "bad": 3,
        "missed": 2,
        "resets": 0,
    }
    sub.close()


def test_publisher_owns_seq_and_latest_subscriber(
    listener: zenoh.Session, connector: zenoh.Session
) -> None:
    key = KeySpace().bridge_slots
    counters = BusCounters()
    sub = Subscriber(connector, key, latest=True, counters=counters)
    assert sub.latest() is None
    # lossless QoS: a real-time publisher may drop on congestion (by design, when the machine
    # is loaded), and this test is about sequence numbers and the latest value, not QoS
    pub = Publisher(listener, key, counters=counters, realtime=False)
    wait_matched(pub)
    sent = [pub.put(dataclasses.replace(_slots(0), k=i)) for i in range(20)]
    assert [m.seq for m in sent] == list(range(1, 21))
    assert _wait(lambda: counters.get(key).received == 20)
    latest = sub.latest()
    assert latest is not None and (latest.seq, latest.k) == (20, 19)
    assert counters.get(key).sent == 20 and counters.get(key).missed == 0
    pub.close()
    sub.close()
