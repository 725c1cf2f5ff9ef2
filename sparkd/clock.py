"""Clocks and latency models: where every sparkd component takes its time from (DESIGN §3).

* ``WallClock`` — live operation; ``time.monotonic()`` (shared by all processes of one host).
* ``LocalSimClock`` — in-process virtual time advanced by its owner (training-data generation,
  unit tests); ``autojump=True`` makes a sleep jump the clock forward (trio's MockClock idea).
* ``SimClock`` — follower of the lockstep clock on zenoh: ``now()`` is the sim time of the newest
  tick on ``sparkd/clock``; after doing the work of a tick a component ``ack``s it on
  ``sparkd/clock/ack/{component}``.
* ``SimClockDriver`` — the owner of lockstep time: ``advance()`` publishes the next tick and
  returns only when every registered component acked it, so no component ever sees tick T+1
  before all acked T. Ticks are re-sent while acks are outstanding, so a follower whose
  subscription was not yet established (or an ack lost with a link) cannot deadlock the run.
* ``LatencyModel`` — the cost of a computation in clock seconds; outputs are stamped
  ``available = start + cost`` (``zero``, ``measured[*scale]``, ``profile:NAME`` from
  ``configs/latency/NAME.yaml``).

A follower must ack the current tick before it sleeps past it, or the driver cannot advance.
"""

from __future__ import annotations

import asyncio
import contextlib
import difflib
import logging
import math
import re
import threading
import time
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

log = logging.getLogger(__name__)

DEFAULT_LATENCY_DIR = Path(__file__).resolve().parents[1] / "configs" / "latency"
LATENCY_KINDS = ("prefill", "token", "bridge", "plan")


class Clock(Protocol):
    """What components need from time."""

    def now(self) -> float: ...
    def sleep_until(self, t: float) -> None: ...
    async def wait_until(self, t: float) -> None: ...


class ClockTimeout(TimeoutError):
    """Lockstep acks did not arrive in time; names the components that did not ack."""


class WallClock:
    """Monotonic wall time (s). The same value in every process of one host."""

    def now(self) -> float:
        return time.monotonic()

    def sleep_until(self, t: float) -> None:
        dt = t - time.monotonic()
        if dt > 0:
            time.sleep(dt)

    async def wait_until(self, t: float) -> None:
        dt = t - time.monotonic()
        if dt > 0:
            await asyncio.sleep(dt)


class _VirtualTime:
    """Virtual time shared by the sim clocks: waiters in threads and in asyncio loops."""

    def __init__(self, start: float = 0.0) -> None:
        self._t = start
        self._cond = threading.Condition(threading.RLock())
        self._async: list[tuple[float, asyncio.AbstractEventLoop, asyncio.Future[None]]] = []

    def now(self) -> float:
        return self._t

    def _set(self, t: float) -> None:
        with self._cond:
            self._t = t
            self._cond.notify_all()
            due = [w for w in self._async if w[0] <= t]
            self._async = [w for w in self._async if w[0] > t]
        for _, loop, fut in due:
            loop.call_soon_threadsafe(_resolve, fut)

    def _block_until(self, t: float, timeout: float | None) -> bool:
        with self._cond:
            return self._cond.wait_for(lambda: self._t >= t, timeout)

    async def _await_until(self, t: float) -> None:
        loop = asyncio.get_running_loop()
        fut: asyncio.Future[None] = loop.create_future()
        with self._cond:
            if self._t >= t:
                return
            self._async.append((t, loop, fut))
        await fut


def _resolve(fut: asyncio.Future[None]) -> None:
    if not fut.done():
        fut.set_result(None)


class LocalSimClock(_VirtualTime):
    """In-process virtual clock advanced by its owner in steps of ``dt``."""

    def __init__(self, dt: float = 0.05, start: float = 0.0, *, autojump: bool = False) -> None:
        if not dt > 0:
            raise ValueError(f"dt must be > 0, got {dt}")
        super().__init__(start)
        self.dt = dt
        self.autojump = autojump
        self.tick = 0

    def advance(self, ticks: int = 1) -> float:
        """Move time forward by ``ticks * dt``; wakes sleepers whose deadline passed."""
        self.tick += ticks
        self._set(self.now() + ticks * self.dt)
        return self.now()

    def sleep_until(self, t: float) -> None:
        if self.autojump and t > self.now():
            self._set(t)
        self._block_until(t, None)

    async def wait_until(self, t: float) -> None:
        if self.autojump and t > self.now():
            self._set(t)
        await self._await_until(t)


# --------------------------------------------------------------------------- lockstep over zenoh


@dataclass(frozen=True, slots=True)
class TickInfo:
    """A received lockstep tick."""

    tick: int
    sim_time: float
    dt: float


class SimClock(_VirtualTime):
    """Follower of the zenoh lockstep clock for one component."""

    def __init__(
        self, session: Any, component: str, *, keys: Any = None, counters: Any = None
    ) -> None:
        from sparkd.bus.pubsub import Publisher, Subscriber
        from sparkd.wire import ClockTick, KeySpace

        super().__init__(0.0)
        self.component = component
        self._keys = keys if keys is not None else KeySpace()
        self._ticks: list[TickInfo] = []  # every distinct tick seen, in order
        self._read = 0  # ticks handed out by wait_tick()
        self._acked = -1
        self._ack_pub = Publisher(session, self._keys.clock_ack(component), realtime=False, counters=counters)  # fmt: skip
        self._sub = Subscriber(session, self._keys.clock, callback=self._on_tick, counters=counters, msg_type=ClockTick)  # fmt: skip

    def _on_tick(self, msg: Any) -> None:
        with self._cond:  # an RLock: _set re-enters it, so time moves before wait_tick wakes
            last = self._ticks[-1].tick if self._ticks else -1
            if msg.tick <= last:
                resend = msg.tick <= self._acked
            else:
                self._set(max(self.now(), float(msg.sim_time)))
                self._ticks.append(TickInfo(int(msg.tick), float(msg.sim_time), float(msg.dt)))
                resend = False
        if resend:  # the driver re-sent a tick we acked: our ack was lost or early
            from sparkd.bus.pubsub import PublisherClosed

            # a resend arriving while this follower closes needs no answer any more
            with contextlib.suppress(PublisherClosed):
                self._send_ack(int(msg.tick))

    @property
    def last_tick(self) -> TickInfo | None:
        """Newest tick received (None before the first)."""
        with self._cond:
            return self._ticks[-1] if self._ticks else None

    def wait_tick(self, timeout: float | None = None) -> TickInfo:
        """Block for the next tick not yet returned by this method (ticks are never skipped)."""
        with self._cond:
            if not self._cond.wait_for(lambda: len(self._ticks) > self._read, timeout):
                raise ClockTimeout(f"{self.component}: no clock tick within {timeout} s")
            info = self._ticks[self._read]
            self._read += 1
            return info

    tick = wait_tick  # contract name (docs/contracts.md)

    def ack(self, tick: int) -> None:
        """Tell the driver this component finished the work of ``tick``."""
        with self._cond:
            self._acked = max(self._acked, tick)
        self._send_ack(tick)

    def _send_ack(self, tick: int) -> None:
        from sparkd.wire import ClockAck

        self._ack_pub.put(ClockAck(stamp=self.now(), tick=tick, component=self.component))

    def sleep_until(self, t: float) -> None:
        self._block_until(t, None)

    async def wait_until(self, t: float) -> None:
        await self._await_until(t)

    def close(self) -> None:
        self._sub.close()
        self._ack_pub.close()


class SimClockDriver(_VirtualTime):
    """Owner of lockstep time: publishes ticks and waits for every component's ack."""

    def __init__(
        self,
        session: Any,
        components: Iterable[str],
        dt: float = 0.05,
        *,
        keys: Any = None,
        start: float = 0.0,
        ack_timeout: float = 10.0,
        resend_s: float = 0.1,
        counters: Any = None,
    ) -> None:
        from sparkd.bus.liveliness import wildcard
        from sparkd.bus.pubsub import Publisher, Subscriber
        from sparkd.wire import ClockAck, KeySpace

        if not dt > 0:
            raise ValueError(f"dt must be > 0, got {dt}")
        super().__init__(start)
        self.components = frozenset(components)
        self.dt = dt
        self.ack_timeout = ack_timeout
        self.resend_s = resend_s
        self.tick = 0
        self._keys = keys if keys is not None else KeySpace()
        self._acks: set[str] = set()
        self._tick_pub = Publisher(session, self._keys.clock, realtime=False, counters=counters)
        self._ack_sub = Subscriber(session, wildcard(self._keys.clock_ack("_")), callback=self._on_ack, counters=counters, msg_type=ClockAck)  # fmt: skip

    def _on_ack(self, msg: Any) -> None:
        with self._cond:
            if msg.tick == self.tick and msg.component in self.components:
                self._acks.add(msg.component)
                self._cond.notify_all()

    def advance(self, ticks: int = 1) -> float:
        """Run ``ticks`` lockstep ticks; returns the new sim time. Raises ``ClockTimeout``."""
        from sparkd.wire import ClockTick

        for _ in range(ticks):
            with self._cond:
                self.tick += 1
                self._acks = set()
                t = self.now() + self.dt
            self._set(t)
            msg = ClockTick(stamp=t, tick=self.tick, sim_time=t, dt=self.dt)
            deadline = time.monotonic() + self.ack_timeout
            while True:
                self._tick_pub.put(msg)
                with self._cond:
                    left = deadline - time.monotonic()
                    done = self._cond.wait_for(
                        lambda: self._acks >= self.components, max(0.0, min(self.resend_s, left))
                    )
                    if done:
                        break
                    if left <= 0:
                        missing = sorted(self.components - self._acks)
                        raise ClockTimeout(
                            f"tick {self.tick} (t={t:.3f}): no ack within {self.ack_timeout} s "
                            f"from {missing} (acked: {sorted(self._acks)})"
                        )
        return self.now()

    def sleep_until(self, t: float) -> None:
        self._block_until(t, None)

    async def wait_until(self, t: float) -> None:
        await self._await_until(t)

    def close(self) -> None:
        self._ack_sub.close()
        self._tick_pub.close()


# --------------------------------------------------------------------------- latency models


@dataclass(frozen=True, slots=True)
class LatencyProfile:
    """Per-operation costs of a model on some hardware (s)."""

    name: str
    prefill_s: float
    token_s: float
    bridge_s: float
    plan_s: float
    description: str = ""


def available_profiles(directory: Path | None = None) -> list[str]:
    """Names of the latency profiles in ``directory`` (default ``configs/latency``)."""
    d = directory or DEFAULT_LATENCY_DIR
    return sorted(p.stem for p in d.glob("*.yaml"))


def load_profile(name: str, directory: Path | None = None) -> LatencyProfile:
    """Load ``NAME.yaml``; an unknown name lists the available ones ("did you mean ...")."""
    import yaml

    d = directory or DEFAULT_LATENCY_DIR
    path = d / f"{name}.yaml"
    if not path.is_file():
        names = available_profiles(d)
        close = difflib.get_close_matches(name, names, n=3, cutoff=0.4)
        hint = f"; did you mean {', '.join(close)}?" if close else ""
        raise ValueError(f"unknown latency profile {name!r} (available: {names}){hint}")
    raw = yaml.safe_load(path.read_text())
    if not isinstance(raw, dict):
        raise ValueError(f"latency profile {path} must be a mapping, got {type(raw).__name__}")
    values: dict[str, float] = {}
    for key in ("prefill_s", "token_s", "bridge_s", "plan_s"):
        v = raw.get(key)
        if not isinstance(v, int | float) or isinstance(v, bool) or not math.isfinite(v) or v < 0:
            raise ValueError(f"latency profile {path}: {key} must be a number >= 0, got {v!r}")
        values[key] = float(v)
    return LatencyProfile(name=name, description=str(raw.get("description", "")), **values)


_MEASURED_RE = re.compile(r"measured(?:\s*\*\s*([0-9]*\.?[0-9]+))?")


@dataclass(frozen=True, slots=True)
class LatencyModel:
    """Cost of a computation in clock seconds; outputs are stamped ``available = start + cost``."""

    mode: str  # "zero" | "measured" | "profile"
    scale: float = 1.0
    profile: LatencyProfile | None = None

    @classmethod
    def from_spec(cls, spec: str, directory: Path | None = None) -> LatencyModel:
        """``"zero"``, ``"measured"``, ``"measured*1.5"`` or ``"profile:NAME"``."""
        s = spec.strip()
        if s == "zero":
            return cls("zero")
        m = _MEASURED_RE.fullmatch(s)
        if m:
            scale = float(m.group(1)) if m.group(1) else 1.0
            return cls("measured", scale=scale)
        if s.startswith("profile:"):
            return cls("profile", profile=load_profile(s.removeprefix("profile:"), directory))
        raise ValueError(
            f"unknown latency spec {spec!r}: use 'zero', 'measured', 'measured*SCALE' or "
            f"'profile:NAME' (profiles: {available_profiles(directory)})"
        )

    @property
    def spec(self) -> str:
        """The spec string this model was built from (for result metadata)."""
        if self.mode == "profile" and self.profile is not None:
            return f"profile:{self.profile.name}"
        if self.mode == "measured" and self.scale != 1.0:
            return f"measured*{self.scale:g}"
        return self.mode

    def cost(self, kind: str, measured_s: float = 0.0, **counts: int) -> float:
        """Cost (s) of one ``kind`` operation; ``tokens=n`` for a ``token`` cost of n tokens."""
        if kind not in LATENCY_KINDS:
            raise ValueError(f"unknown latency kind {kind!r}; kinds: {LATENCY_KINDS}")
        unknown = set(counts) - {"tokens"}
        if unknown:
            raise ValueError(f"unknown latency counts {sorted(unknown)}; only 'tokens' is known")
        if self.mode == "zero":
            return 0.0
        if self.mode == "measured":
            return max(0.0, measured_s) * self.scale
        p = self.profile
        assert p is not None
        if kind == "prefill":
            return p.prefill_s
        if kind == "token":
            return p.token_s * counts.get("tokens", 1)
        if kind == "bridge":
            return p.bridge_s
        return p.plan_s

    def available(self, start: float, kind: str, measured_s: float = 0.0, **counts: int) -> float:
        """``start + cost(kind, ...)``: the virtual time an output may be delivered."""
        return start + self.cost(kind, measured_s, **counts)
