"""Fan-out of episode events to websocket clients: one bounded queue per client, never blocking.

The episode publishes into a `Broadcast` with `publish()` (non-blocking, from the event loop).
Each client owns a `asyncio.Queue(maxsize)`; a client whose queue is full is a slow consumer: it
is dropped (its subscription is closed, the drop is counted) rather than slowing the episode or
the other clients. The websocket handler notices `dropped` and closes the socket with 1013.
"""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from typing import Any

Event = dict[str, Any]


class Subscription:
    """One client's view of a broadcast. `get()` returns None once the stream is over."""

    def __init__(self, owner: Broadcast, maxsize: int) -> None:
        self._owner = owner
        self.queue: asyncio.Queue[Event | None] = asyncio.Queue(maxsize)
        self.dropped = False
        self.closed = False
        self.delivered = 0

    async def get(self) -> Event | None:
        if self.dropped:
            return None
        ev = await self.queue.get()
        if ev is not None:
            self.delivered += 1
        return ev

    def close(self) -> None:
        self._owner.unsubscribe(self)


class Broadcast:
    """Events of one episode; late subscribers get `backlog` (e.g. the `end` event) first."""

    def __init__(self, *, maxsize: int = 512, on_drop: Callable[[], None] | None = None) -> None:
        self._maxsize = maxsize
        self._subs: set[Subscription] = set()
        self._on_drop = on_drop
        self.finished = False
        self.final: Event | None = None
        self.dropped = 0

    def __len__(self) -> int:
        return len(self._subs)

    def subscribe(self) -> Subscription:
        sub = Subscription(self, self._maxsize)
        if self.finished:
            if self.final is not None:
                sub.queue.put_nowait(self.final)
            sub.queue.put_nowait(None)
            sub.closed = True
        else:
            self._subs.add(sub)
        return sub

    def unsubscribe(self, sub: Subscription) -> None:
        self._subs.discard(sub)
        sub.closed = True

    def _drop(self, sub: Subscription) -> None:
        sub.dropped = True
        self._subs.discard(sub)
        sub.closed = True
        self.dropped += 1
        # Wake the reader: empty the queue so the sentinel fits.
        while not sub.queue.empty():
            sub.queue.get_nowait()
        sub.queue.put_nowait(None)
        if self._on_drop is not None:
            self._on_drop()

    def publish(self, event: Event) -> None:
        """Queue `event` for every client; drops the clients whose queue is full."""
        for sub in list(self._subs):
            try:
                sub.queue.put_nowait(event)
            except asyncio.QueueFull:
                self._drop(sub)

    def finish(self, final: Event | None) -> None:
        """Send `final` (if any) and end every stream."""
        if self.finished:
            return
        if final is not None:
            self.publish(final)
        self.final = final
        self.finished = True
        for sub in list(self._subs):
            try:
                sub.queue.put_nowait(None)
            except asyncio.QueueFull:
                self._drop(sub)
                continue
            self._subs.discard(sub)
            sub.closed = True
