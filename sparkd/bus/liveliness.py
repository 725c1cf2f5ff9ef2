"""Component liveliness: a zenoh token per component and a watcher of appear/disappear events.

Each process declares ``sparkd/{robot}/alive/{component}`` while it runs; zenoh withdraws the token
when the session closes or the process dies (the peer's link drops), so the supervisor learns of a
crash without heartbeats of its own. The watcher subscribes with ``history=True`` so tokens that
already exist when it starts are reported as appearances.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import zenoh

log = logging.getLogger(__name__)


class AliveKeys(Protocol):
    """The part of ``sparkd.wire.KeySpace`` used here."""

    def alive(self, component: str) -> str: ...


@dataclass(frozen=True, slots=True)
class LivelinessEvent:
    """A component's token appeared (``alive=True``) or disappeared."""

    component: str
    alive: bool


def wildcard(key: str) -> str:
    """``a/b/name`` -> ``a/b/*`` (KeySpace validates names, so ``*`` cannot be passed through it)."""
    return key.rsplit("/", 1)[0] + "/*"


def declare_alive(session: zenoh.Session, keys: AliveKeys, component: str) -> zenoh.LivelinessToken:
    """Declare this process's liveliness token; keep the returned token for the process lifetime."""
    return session.liveliness().declare_token(keys.alive(component))


class LivelinessWatcher:
    """Tracks which components are alive; optional ``on_event`` runs on zenoh's thread."""

    def __init__(
        self,
        session: zenoh.Session,
        keys: AliveKeys,
        *,
        on_event: Callable[[LivelinessEvent], None] | None = None,
    ) -> None:
        self._on_event = on_event
        self._cond = threading.Condition()
        self._alive: set[str] = set()
        self.events: list[LivelinessEvent] = []
        self._sub = session.liveliness().declare_subscriber(
            wildcard(keys.alive("_")), self._on_sample, history=True
        )

    def _on_sample(self, sample: zenoh.Sample) -> None:
        component = str(sample.key_expr).rsplit("/", 1)[-1]
        ev = LivelinessEvent(component, sample.kind == zenoh.SampleKind.PUT)
        with self._cond:
            if ev.alive:
                self._alive.add(component)
            else:
                self._alive.discard(component)
            self.events.append(ev)
            self._cond.notify_all()
        if self._on_event is not None:
            try:
                self._on_event(ev)
            except Exception:
                log.exception("liveliness handler raised on %s", ev)

    def alive(self) -> frozenset[str]:
        """Components whose token is currently present."""
        with self._cond:
            return frozenset(self._alive)

    def wait_for(self, component: str, alive: bool, timeout: float) -> bool:
        """Block (a supervisor thread, not the event loop) until ``component`` is (not) alive."""
        with self._cond:
            return self._cond.wait_for(lambda: (component in self._alive) == alive, timeout)

    def close(self) -> None:
        """Undeclare the liveliness subscriber."""
        self._sub.undeclare()  # type: ignore[no-untyped-call]
