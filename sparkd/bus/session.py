"""Opening zenoh sessions from explicit settings (mode, listen/connect endpoints, scouting).

Sessions are always configured explicitly: multicast scouting is off unless the settings turn it
on, and peers find each other through the listen/connect endpoints given here (or a ``zenohd``
router). Anything that looks like ``sparkd.config.ZenohSettings`` works (a Protocol, duck-typed),
so tests and the light client can pass the plain :class:`BusSettings` dataclass.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

import zenoh

log = logging.getLogger(__name__)

_MODES = ("peer", "client", "router")


class ZenohSettingsLike(Protocol):
    """The fields of ``sparkd.config.ZenohSettings`` that a session needs."""

    @property
    def mode(self) -> str: ...
    @property
    def listen(self) -> Sequence[str]: ...
    @property
    def connect(self) -> Sequence[str]: ...
    @property
    def multicast_scouting(self) -> bool: ...


@dataclass(frozen=True, slots=True)
class BusSettings:
    """Plain settings for a zenoh session (same fields as ``sparkd.config.ZenohSettings``)."""

    mode: str = "peer"
    listen: Sequence[str] = field(default_factory=tuple)
    connect: Sequence[str] = field(default_factory=tuple)
    multicast_scouting: bool = False


class BusConfigError(ValueError):
    """Session settings zenoh would reject, named with the offending value."""


def make_config(settings: ZenohSettingsLike) -> zenoh.Config:
    """Translate settings into a ``zenoh.Config`` (validated here, not deep inside zenoh)."""
    if settings.mode not in _MODES:
        raise BusConfigError(f"zenoh mode {settings.mode!r} is not one of {_MODES}")
    for ep in [*settings.listen, *settings.connect]:
        if "/" not in ep:
            raise BusConfigError(
                f"zenoh endpoint {ep!r} needs a protocol, e.g. 'tcp/127.0.0.1:7447'"
            )
    cfg = zenoh.Config()
    cfg.insert_json5("mode", json.dumps(settings.mode))
    cfg.insert_json5("scouting/multicast/enabled", json.dumps(bool(settings.multicast_scouting)))
    if settings.listen:
        cfg.insert_json5("listen/endpoints", json.dumps(list(settings.listen)))
    if settings.connect:
        cfg.insert_json5("connect/endpoints", json.dumps(list(settings.connect)))
    return cfg


def open_session(settings: ZenohSettingsLike) -> zenoh.Session:
    """Open a zenoh session; the caller owns it and must ``close()`` it."""
    cfg = make_config(settings)
    log.debug(
        "opening zenoh session mode=%s listen=%s connect=%s multicast=%s",
        settings.mode,
        list(settings.listen),
        list(settings.connect),
        settings.multicast_scouting,
    )
    try:
        return zenoh.open(cfg)
    except zenoh.ZError as e:
        raise BusConfigError(
            f"cannot open zenoh session (mode={settings.mode}, listen={list(settings.listen)}, "
            f"connect={list(settings.connect)}): {e}"
        ) from e
