"""Fixtures shared by the runtime tests."""

from __future__ import annotations

import socket
import time
from collections.abc import Iterator
from typing import Any

import pytest

from sparkd.bus import BusSettings, open_session


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture
def loopback_sessions() -> Iterator[tuple[Any, Any]]:
    """(hub, peer): two real zenoh sessions on a free loopback port; the hub listens (the clock
    owner: benchmark worker or daemon), the peer connects (a component process)."""
    endpoint = f"tcp/127.0.0.1:{_free_port()}"
    hub = open_session(BusSettings(listen=[endpoint]))
    peer = open_session(BusSettings(connect=[endpoint]))
    time.sleep(0.3)  # links up
    yield hub, peer
    peer.close()
    hub.close()
