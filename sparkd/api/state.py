"""The per-app daemon state built by the lifespan, and the `Depends` aliases routes use."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Any

from fastapi import Depends, Request, WebSocket

from sparkd.api.metrics import DaemonMetrics
from sparkd.runtime.episodes import EpisodeManager
from sparkd.runtime.lockstep import ClockController
from sparkd.runtime.supervisor import Supervisor


@dataclass
class Daemon:
    settings: Any  # sparkd.config.SparkdConfig
    session: Any  # zenoh.Session
    keys: Any  # sparkd.wire.KeySpace
    supervisor: Supervisor
    clock: ClockController
    episodes: EpisodeManager
    metrics: DaemonMetrics
    models_loaded: set[str]  # components that reported their models loaded
    stream_send_timeout_s: float = 2.0


def _daemon(request: Request) -> Daemon:
    d: Daemon | None = getattr(request.app.state, "daemon", None)
    if d is None:
        raise RuntimeError("daemon state missing: the app is used outside its lifespan")
    return d


def _daemon_ws(websocket: WebSocket) -> Daemon:
    d: Daemon | None = getattr(websocket.app.state, "daemon", None)
    if d is None:
        raise RuntimeError("daemon state missing: the app is used outside its lifespan")
    return d


DaemonDep = Annotated[Daemon, Depends(_daemon)]
DaemonWsDep = Annotated[Daemon, Depends(_daemon_ws)]
