"""Shared fixtures: a pair of zenoh sessions on loopback with explicit endpoints."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator

import pytest
import zenoh

sys.path.insert(0, os.path.dirname(__file__))
from bus_procs import free_port

from sparkd.bus import BusSettings, open_session


@pytest.fixture
def endpoint() -> str:
    return f"tcp/127.0.0.1:{free_port()}"


@pytest.fixture
def listener(endpoint: str) -> Iterator[zenoh.Session]:
    s = open_session(BusSettings(listen=[endpoint]))
    yield s
    s.close()


@pytest.fixture
def connector(listener: zenoh.Session, endpoint: str) -> Iterator[zenoh.Session]:
    s = open_session(BusSettings(connect=[endpoint]))
    yield s
    s.close()
