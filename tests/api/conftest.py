"""Fixtures for the control-plane tests: settings on free loopback ports, the real app."""

from __future__ import annotations

import socket
from collections.abc import Iterator
from typing import Any

import pytest
from fastapi.testclient import TestClient

from sparkd.api import create_app
from sparkd.config import SparkdConfig, resolve_config


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def make_settings(**overrides: Any) -> SparkdConfig:
    base: dict[str, Any] = {
        "api.port": free_port(),
        "zenoh.listen": [f"tcp/127.0.0.1:{free_port()}"],
    }
    base.update(overrides)
    return resolve_config(None, base, env={})


@pytest.fixture(name="make_settings")
def make_settings_fixture() -> Any:
    return make_settings


@pytest.fixture
def settings() -> SparkdConfig:
    return make_settings()


@pytest.fixture
def client(settings: SparkdConfig) -> Iterator[TestClient]:
    """The real app with its lifespan (zenoh session, supervisor) but no model processes."""
    with TestClient(create_app(settings, components=())) as c:
        yield c
