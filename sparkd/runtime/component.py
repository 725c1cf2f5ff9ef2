"""What every component process (reasoner, planner, simulator) shares: start-up and shutdown.

A component is started by the supervisor as ``python -m sparkd.runtime.<name> --config-json
JSON --clock wall|sim``. It

* asks the kernel for SIGTERM when the daemon dies (``PR_SET_PDEATHSIG``) and exits if the daemon
  is already gone, so it can never outlive the daemon;
* turns SIGTERM/SIGINT into a ``stop`` event its loop checks (and exits within a second);
* opens its own zenoh session connecting to the daemon's endpoint, declares its liveliness token
  ``{prefix}/{robot}/alive/{name}`` and publishes a heartbeat every second on the metrics key
  (``episode_id = "@{name}"``) carrying its bus counters, which the daemon shows on /metrics;
* takes time from a ``WallClock`` or a lockstep ``SimClock`` follower, never from the system wall clock directly.
"""

from __future__ import annotations

import argparse
import contextlib
import ctypes
import json
import logging
import os
import signal
import sys
import threading
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

from sparkd.bus.counters import BusCounters
from sparkd.bus.liveliness import declare_alive
from sparkd.bus.pubsub import Publisher
from sparkd.bus.session import BusSettings, open_session
from sparkd.clock import Clock, SimClock, WallClock
from sparkd.runtime.control import ControlSubscriber, control_key
from sparkd.wire import KeySpace, Metrics

log = logging.getLogger(__name__)

PR_SET_PDEATHSIG = 1
HEARTBEAT_S = 1.0


def die_with_parent() -> None:
    """SIGTERM this process when the daemon exits; exit now if it already has (Linux)."""
    parent = os.environ.get("SPARKD_PARENT_PID")
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)
    if parent is not None and parent.isdigit() and os.getppid() != int(parent):
        log.error("daemon (pid %s) is gone; exiting", parent)
        sys.exit(0)


def child_bus_settings(zenoh_cfg: dict[str, Any]) -> BusSettings:
    """A component connects to the daemon's listen endpoints (wildcard hosts → loopback)."""
    listen = [str(x) for x in zenoh_cfg.get("listen", ())]
    connect = [str(x) for x in zenoh_cfg.get("connect", ())]
    targets = [ep.replace("0.0.0.0", "127.0.0.1").replace("[::]", "[::1]") for ep in listen]
    if not targets and not connect:
        # An isolated peer would run and publish into the void: refuse, loudly.
        raise SystemExit(
            "no zenoh endpoint to reach the daemon (zenoh.listen / zenoh.connect empty)"
        )
    return BusSettings(
        mode="peer",
        listen=(),
        connect=tuple(targets or connect),
        multicast_scouting=bool(zenoh_cfg.get("multicast_scouting", False)),
    )


@dataclass
class ComponentArgs:
    config: dict[str, Any]
    clock: str
    dt: float
    extra: argparse.Namespace


def parse_args(
    name: str, argv: Sequence[str] | None, add: Callable[[argparse.ArgumentParser], None] | None
) -> ComponentArgs:
    p = argparse.ArgumentParser(prog=f"sparkd.runtime.{name}")
    p.add_argument("--config-json", default=os.environ.get("SPARKD_CONFIG_JSON", "{}"))
    p.add_argument("--clock", choices=("wall", "sim"), default="wall")
    p.add_argument("--dt", type=float, default=0.05)
    if add is not None:
        add(p)
    ns = p.parse_args(argv)
    cfg = json.loads(ns.config_json)
    if not isinstance(cfg, dict):
        p.error("--config-json must be a JSON object")
    return ComponentArgs(config=cfg, clock=ns.clock, dt=ns.dt, extra=ns)


class StartupAborted(Exception):
    """A stop signal arrived while the component was still starting (see `Component._on_signal`)."""


class Component:
    """The shared runtime of one component process; use as a context manager."""

    def __init__(self, name: str, args: ComponentArgs) -> None:
        self.name = name
        self.args = args
        self.cfg = args.config
        self.stop = threading.Event()
        self._signalled = False
        # True from the end of `__enter__` until the first `ticks()`: the component's own
        # start-up (imports, model loading: seconds, a GPU model far longer), which a stop signal
        # aborts at once instead of after it
        self._starting = False
        self.counters = BusCounters()
        robot = self.cfg.get("robot", {})
        self.keys = KeySpace(
            prefix=str(robot.get("key_prefix", "sparkd")), robot=str(robot.get("id", "robot0"))
        )
        self._stack = contextlib.ExitStack()
        self.session: Any = None
        self.clock: Clock = WallClock()
        self.sim: SimClock | None = None
        self.control: ControlSubscriber | None = None
        self.extra_values: Callable[[], dict[str, float]] = dict

    def __enter__(self) -> Component:
        die_with_parent()
        for sig in (signal.SIGTERM, signal.SIGINT):
            signal.signal(sig, self._on_signal)
        st = self._stack
        self.session = open_session(child_bus_settings(self.cfg.get("zenoh", {})))
        st.callback(self.session.close)
        if self.args.clock == "sim":
            self.sim = SimClock(self.session, self.name, keys=self.keys, counters=self.counters)
            st.callback(self.sim.close)
            self.clock = self.sim
        self.control = ControlSubscriber(
            self.session, control_key(self.keys.prefix, self.keys.robot), self.counters
        )
        st.callback(self.control.close)
        hb = Publisher(self.session, self.keys.metrics, realtime=False, counters=self.counters)
        st.callback(hb.close)
        thread = threading.Thread(target=self._heartbeat, args=(hb,), name="heartbeat", daemon=True)
        thread.start()
        st.callback(thread.join, 2.0)
        st.callback(self.stop.set)  # runs first: ends the heartbeat thread
        token = declare_alive(self.session, self.keys, self.name)
        st.callback(token.undeclare)
        log.info("%s up (clock %s, pid %d)", self.name, self.args.clock, os.getpid())
        self._starting = True
        return self

    def _on_signal(self, *_: object) -> None:
        # Runs on the main thread between bytecodes, possibly while an earlier handler is inside
        # `stop.set()` holding the event's lock (SIGTERM from the supervisor and from
        # PR_SET_PDEATHSIG arrive together): only the first signal may touch the lock, or the
        # process deadlocks on itself and outlives the daemon.
        if self._signalled:
            return
        self._signalled = True
        self.stop.set()
        if self._starting:  # still loading: unwind it now; `__exit__` closes what is open
            self._starting = False
            raise StartupAborted

    def __exit__(self, *exc: object) -> None:
        self._starting = False  # a signal during clean-up must not abort the clean-up
        self.stop.set()
        self._stack.close()

    def publisher(self, key: str, *, realtime: bool = True) -> Publisher:
        """A counted publisher closed with the component. Under the sim clock every publisher is
        lossless and in order with the clock acks (BLOCK, the acks' priority): a lockstep run must
        not drop an output under CPU load (the real-time DROP policy would, silently, and the run
        would no longer be reproducible), and a consumer that sees a component's ack of a tick has
        then also received everything it published during that tick."""
        realtime = realtime and self.sim is None
        pub = Publisher(self.session, key, realtime=realtime, counters=self.counters)
        self._stack.callback(pub.close)
        return pub

    def closing(self, obj: Any) -> Any:
        """Close `obj` (anything with close()) when the component exits."""
        self._stack.callback(obj.close)
        return obj

    def _heartbeat(self, pub: Publisher) -> None:
        while not self.stop.wait(HEARTBEAT_S):
            values: dict[str, float] = {"pid": float(os.getpid())}
            for key, counts in self.counters.snapshot().items():
                short = key.removeprefix(self.keys.prefix + "/")
                for kind in ("sent", "received", "bad", "missed"):
                    name = f"{kind}|{short}"
                    if len(name) <= 64:
                        values[name] = float(counts[kind])
            with contextlib.suppress(Exception):
                values.update(self.extra_values())
            try:
                pub.put(Metrics(stamp=self.clock.now(), episode_id=f"@{self.name}", values=values))
            except Exception:  # a closing session must not kill the heartbeat with a traceback
                log.debug("heartbeat publish failed", exc_info=True)

    def ticks(self, period_s: float) -> Iterator[float]:
        """Yield clock times to work at until stopped.

        Wall clock: every `period_s`. Sim clock: every lockstep tick (the caller decides whether
        work is due); the tick is acked when the caller asks for the next one, so the work of a
        tick always happens before its ack. The first call ends the start-up (see `_on_signal`).
        """
        self._starting = False
        if self.sim is None:
            t = self.clock.now()
            while not self.stop.is_set():
                yield t
                t = max(t + period_s, self.clock.now())
                self.stop.wait(max(0.0, t - self.clock.now()))
            return
        pending: int | None = None
        try:
            while not self.stop.is_set():
                if pending is not None:
                    self.sim.ack(pending)
                    pending = None
                try:
                    info = self.sim.wait_tick(timeout=0.5)
                except TimeoutError:
                    continue
                pending = info.tick
                yield info.sim_time
        finally:  # also when the caller breaks out: its last tick's work is done
            if pending is not None:
                self.sim.ack(pending)


def run_component(
    main: Callable[[Component], None],
    name: str,
    argv: Sequence[str] | None = None,
    add_args: Callable[[argparse.ArgumentParser], None] | None = None,
) -> int:
    """Entry point shared by the component modules."""
    logging.basicConfig(
        level=os.environ.get("SPARKD_LOG_LEVEL", "INFO"),
        format=f"%(asctime)s %(levelname)s {name}[%(process)d] %(name)s: %(message)s",
    )
    args = parse_args(name, argv, add_args)
    try:
        with Component(name, args) as comp:
            main(comp)
    except StartupAborted:
        log.info("%s stopped while starting", name)
    return 0
