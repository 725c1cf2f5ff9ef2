"""Typed views of the daemon's websocket events (plain dicts on the wire, JSON)."""

from __future__ import annotations

from typing import Any, Literal, TypedDict


class SlotInfo(TypedDict):
    cycle: int
    k: int
    age: float | None


class TickEvent(TypedDict):
    type: Literal["tick"]
    episode: str
    tick: int
    time: float
    pose: list[float]  # x, y, yaw (world)
    pedestrians: list[list[float]]  # (P, 2)
    slot: SlotInfo
    plan_latency: float | None
    fallback: bool


class TokenEvent(TypedDict):
    type: Literal["token"]
    episode: str
    cycle: int
    k: int
    text: str
    final: bool
    available: float


class EndEvent(TypedDict):
    type: Literal["end"]
    episode: str
    status: str
    metrics: dict[str, float]
    ticks: int
    tokens: int
    plans: int
    error: str | None


def event_type(event: dict[str, Any]) -> str:
    return str(event.get("type", ""))
