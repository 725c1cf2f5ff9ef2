"""Which observation a component works on at a sim-clock tick (`sparkd.runtime.peers.ObsFeed`).

In an API episode the daemon's simulator publishes tick n's observation during tick n, beside
the others: they must use tick n − 1's, and wait for it when it is late (its ack of n − 1 comes
after it), else a run depends on timing. A clock driver that publishes each observation before
its tick (benchmark, external simulator) has it used in that tick, without waiting.

Real zenoh sessions on loopback; the simulator's side is played by hand so its observation can be
made to arrive late."""

from __future__ import annotations

import threading
import time
from types import SimpleNamespace
from typing import Any

import numpy as np

from sparkd.bus.counters import BusCounters
from sparkd.bus.pubsub import Publisher
from sparkd.clock import SimClock
from sparkd.runtime.control import EpisodeControl
from sparkd.runtime.peers import ObsFeed, PeerAcks
from sparkd.wire import ClockAck, ClockTick, KeySpace, Obs

DT = 0.05
KEYS = KeySpace(prefix="sparkd", robot="obsfeed")


def _component(session: Any, obs_peer: str) -> Any:
    counters = BusCounters()
    ctl = EpisodeControl(episode_id="ep", active=True, stamp=0.0, obs_peer=obs_peer)  # type: ignore[arg-type]
    return SimpleNamespace(
        session=session,
        keys=KEYS,
        counters=counters,
        args=SimpleNamespace(dt=DT),
        closing=lambda x: x,
        sim=SimClock(session, "reasoner", keys=KEYS, counters=counters),
        control=SimpleNamespace(latest=ctl),
    )


def _obs(tick: int) -> Obs:
    return Obs(
        stamp=tick * DT,
        episode_id="ep",
        frame=tick,
        rgb=np.full((8, 8, 3), tick, np.uint8),
        depth=np.ones((8, 8), np.float16),
        pose=np.zeros(3),
    )


def _wait(pred: Any, timeout: float = 5.0) -> None:
    end = time.monotonic() + timeout
    while not pred():
        assert time.monotonic() < end, "condition not reached"
        time.sleep(0.01)


def _tick(pub: Publisher, comp: Any, n: int) -> None:
    pub.put(ClockTick(stamp=n * DT, tick=n, sim_time=n * DT, dt=DT))
    _wait(lambda: comp.sim.last_tick is not None and comp.sim.last_tick.tick == n)


def test_peer_observation_of_the_previous_tick_is_waited_for(
    loopback_sessions: tuple[Any, Any],
) -> None:
    hub, session = loopback_sessions
    comp = _component(session, "simulator")
    feed = ObsFeed(comp)
    ticks = Publisher(hub, KEYS.clock, realtime=False)
    obs = Publisher(hub, KEYS.obs, realtime=False)
    acks = Publisher(hub, KEYS.clock_ack("simulator"), realtime=False)
    time.sleep(0.3)  # subscriptions propagated
    try:
        obs.put(_obs(1))
        acks.put(ClockAck(stamp=DT, tick=1, component="simulator"))
        _wait(lambda: feed.acks is not None and feed.acks.acked("simulator") == 1)
        _tick(ticks, comp, 3)  # tick 3 is here; the simulator's output of tick 2 is not yet

        def late_simulator() -> None:
            time.sleep(0.4)
            obs.put(_obs(2))
            acks.put(ClockAck(stamp=2 * DT, tick=2, component="simulator"))
            obs.put(_obs(3))  # its tick-3 observation, racing the consumer's tick 3: not used

        threading.Thread(target=late_simulator, daemon=True).start()
        t0 = time.monotonic()
        got = feed.latest(3 * DT)
        waited = time.monotonic() - t0
        assert got is not None and got.frame == 2, got  # not tick 1's, not tick 3's
        assert waited >= 0.3 and feed.timeouts == 0
        time.sleep(0.2)  # tick 3's observation has arrived since: at tick 3, still tick 2's
        again = feed.latest(3 * DT)
        assert again is not None and again.frame == 2
    finally:
        for x in (ticks, obs, acks, comp.sim):
            x.close()


def test_driver_observation_is_used_in_its_tick_without_waiting(
    loopback_sessions: tuple[Any, Any],
) -> None:
    hub, session = loopback_sessions
    comp = _component(session, "")  # the benchmark worker publishes before each tick
    feed = ObsFeed(comp)
    ticks = Publisher(hub, KEYS.clock, realtime=False)
    obs = Publisher(hub, KEYS.obs, realtime=False)
    time.sleep(0.3)
    try:
        obs.put(_obs(3))
        _tick(ticks, comp, 3)
        t0 = time.monotonic()
        got = feed.latest(3 * DT)
        assert got is not None and got.frame == 3
        assert time.monotonic() - t0 < 1.0 and feed.timeouts == 0
    finally:
        for x in (ticks, obs, comp.sim):
            x.close()


def test_a_peer_that_never_acks_times_out_and_is_counted(
    loopback_sessions: tuple[Any, Any],
) -> None:
    _, session = loopback_sessions
    comp = _component(session, "simulator")
    acks = PeerAcks(comp, ["simulator"])
    t0 = time.monotonic()
    assert acks.wait("simulator", 4, timeout=0.3) is False
    assert time.monotonic() - t0 >= 0.25 and acks.timeouts == 1
    comp.sim.close()
