"""Lockstep ordering between component processes under the sim clock.

A lockstep component publishes what it computed in tick n before it acks n, lossless and at the
acks' priority (`Component.publisher`), so a process that has received its ack of n — on a direct
(zenoh network thread) subscriber — has also stored everything it put on the bus during n.
`PeerAcks` waits for such acks; `ObsFeed` uses it to pick the observation a component works on at
a tick the same way under any CPU load.

Who publishes the observations decides which one that is. A clock driver that plays the simulator
(the benchmark worker, an external simulator, docs/benchmark.md) publishes the observation of tick
n *before* sending tick n: it is used at tick n. The daemon's own simulator is a lockstep peer that
publishes during tick n, concurrently with the others (its `EpisodeControl.obs_peer` names it): at
tick n the others use its observation of tick n − 1, after its ack of n − 1 came. Taking whichever
had arrived made API episodes depend on timing (docs/performance.md).
"""

from __future__ import annotations

import logging
import threading
from collections import deque
from collections.abc import Iterable
from functools import partial
from typing import Any

from sparkd.bus.pubsub import Subscriber
from sparkd.wire import ClockAck, Obs

log = logging.getLogger(__name__)

BARRIER_TIMEOUT_S = 5.0  # longest wait for a peer's ack (it acks within its own tick's work)
EPS = 1e-9


class PeerAcks:
    """The newest tick each named peer component acked (sim clock), and waits for them."""

    def __init__(self, comp: Any, peers: Iterable[str]) -> None:
        self._acked = {str(p): -1 for p in peers}
        self._cond = threading.Condition()
        self.timeouts = 0
        for peer in self._acked:
            comp.closing(
                Subscriber(
                    comp.session,
                    comp.keys.clock_ack(peer),
                    callback=partial(self._on_ack, peer),
                    counters=comp.counters,
                    msg_type=ClockAck,
                    direct=True,  # stored before anything the peer sent after it is handled
                )
            )

    def _on_ack(self, peer: str, msg: ClockAck) -> None:
        with self._cond:
            self._acked[peer] = max(self._acked[peer], int(msg.tick))
            self._cond.notify_all()

    def acked(self, peer: str) -> int:
        with self._cond:
            return self._acked[peer]

    def wait(self, peer: str, tick: int, timeout: float = BARRIER_TIMEOUT_S) -> bool:
        """Block until `peer` acked `tick` (True) or `timeout` wall seconds passed (False,
        counted in `timeouts` and logged: what the peer sent in that tick may then be late)."""
        with self._cond:
            if self._cond.wait_for(lambda: self._acked[peer] >= tick, timeout):
                return True
            self.timeouts += 1
        log.warning("no ack of tick %d from %s within %.1f s", tick, peer, timeout)
        return False


class ObsFeed:
    """The observation a component works on at clock time `now` (see the module docstring)."""

    def __init__(self, comp: Any, peers: Iterable[str] = ("simulator",)) -> None:
        self._comp = comp
        self._lock = threading.Lock()
        self._history: deque[Obs] = deque(maxlen=8)
        self._sub = comp.closing(
            Subscriber(
                comp.session,
                comp.keys.obs,
                callback=self._keep,
                latest=True,
                counters=comp.counters,
                msg_type=Obs,
                direct=True,  # stored before a later clock tick (or peer ack) is handled
            )
        )
        self.acks = PeerAcks(comp, peers) if comp.sim is not None else None

    def _keep(self, msg: Obs) -> None:
        with self._lock:
            self._history.append(msg)

    def latest(self, now: float) -> Obs | None:
        comp = self._comp
        info = comp.sim.last_tick if comp.sim is not None else None
        ctl = comp.control.latest if comp.control is not None else None
        if info is None or ctl is None or not ctl.active or not ctl.obs_peer or self.acks is None:
            return self._sub.latest()  # type: ignore[no-any-return]
        peer = ctl.obs_peer
        previous = now - info.dt  # the clock time of tick n − 1
        if previous > ctl.stamp + EPS:  # the peer has been in the lockstep since that tick
            self.acks.wait(peer, info.tick - 1)
        with self._lock:
            for msg in reversed(self._history):
                if msg.stamp <= previous + EPS:
                    return msg
        return None

    @property
    def timeouts(self) -> int:
        return self.acks.timeouts if self.acks is not None else 0
