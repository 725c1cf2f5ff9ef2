"""The daemon's clock: wall time, or a lockstep sim clock it drives (the clock hook, DESIGN §3).

In `sim` mode the daemon owns a `SimClockDriver`; `advance()` runs the blocking driver in a
worker thread (never on the event loop) and returns once every registered component acked every
tick. One advance runs at a time. Switching mode is a daemon-wide change: the component
processes are restarted with the new `--clock` (they take time from one clock object for their
whole life, which keeps them simple and deterministic); `on_mode_change` does that.
"""

from __future__ import annotations

import asyncio
from collections.abc import Awaitable, Callable
from typing import Any, Literal

from sparkd.bus.counters import BusCounters
from sparkd.clock import SimClockDriver, WallClock

ClockMode = Literal["wall", "sim"]


class ClockBusy(RuntimeError):
    """The clock is driven by something else (an API episode) right now."""


class ClockController:
    def __init__(
        self,
        session: Any,
        keys: Any,
        counters: BusCounters,
        components: set[str],
        *,
        mode: ClockMode = "wall",
        dt: float = 0.05,
        ack_timeout: float = 15.0,
        on_mode_change: Callable[[ClockMode, float], Awaitable[None]] | None = None,
    ) -> None:
        self._session = session
        self._keys = keys
        self._counters = counters
        self.components = set(components)
        self.mode: ClockMode = mode
        self.dt = dt
        self.ack_timeout = ack_timeout
        self._wall = WallClock()
        self._driver: SimClockDriver | None = None
        self._lock = asyncio.Lock()
        self._on_mode_change = on_mode_change
        self.owner: str | None = None  # an episode id while an API episode drives the clock
        if mode == "sim":
            self._driver = self._new_driver()

    def _new_driver(self) -> SimClockDriver:
        return SimClockDriver(
            self._session,
            self.components,
            self.dt,
            keys=self._keys,
            ack_timeout=self.ack_timeout,
            counters=self._counters,
        )

    def now(self) -> float:
        return self._driver.now() if self._driver is not None else self._wall.now()

    @property
    def tick(self) -> int:
        return self._driver.tick if self._driver is not None else 0

    def set_components(self, components: set[str]) -> None:
        self.components = set(components)
        if self._driver is not None:
            self._driver.components = frozenset(components)

    async def set_mode(self, mode: ClockMode, dt: float) -> None:
        async with self._lock:
            if self.owner is not None:
                raise ClockBusy(f"episode {self.owner} is running; stop it first")
            if mode == self.mode and (mode == "wall" or dt == self.dt):
                return
            if self._driver is not None:
                self._driver.close()
                self._driver = None
            self.mode, self.dt = mode, dt
            if mode == "sim":
                self._driver = self._new_driver()
            if self._on_mode_change is not None:
                await self._on_mode_change(mode, dt)

    async def advance(self, ticks: int, *, owner: str | None = None) -> float:
        """Run `ticks` lockstep ticks; returns sim time. Raises ClockBusy / ClockTimeout."""
        if self._driver is None:
            raise ClockBusy('the clock is in wall mode; PUT /v1/clock {"mode": "sim"} first')
        if self.owner is not None and owner != self.owner:
            raise ClockBusy(f"episode {self.owner} drives the clock")
        async with self._lock:
            driver = self._driver
            return await asyncio.to_thread(driver.advance, ticks)

    def close(self) -> None:
        if self._driver is not None:
            self._driver.close()
            self._driver = None
