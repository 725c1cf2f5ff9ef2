"""The episode-control message: which method/task the components run, published by the daemon.

The wire schema has no message saying *how* an episode is run (stream vs. wta, PointNav goal), so
the daemon publishes this small, versioned JSON document on ``{prefix}/{robot}/episode`` (and
republishes it every heartbeat, so a restarted component picks it up). It is validated with
pydantic on receipt; a bad one is counted as bad like any other payload. Not pickle, not free text.
"""

from __future__ import annotations

import logging
import threading
from typing import Literal

import zenoh
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from sparkd.bus.counters import BusCounters

log = logging.getLogger(__name__)

CONTROL_VERSION = 1


# Methods that plan with the episode's point goal (PointNav): `s1` steers the planner along a
# route on the robot's own map (`sparkd.models.egomap`), `s1_random` is its critic ablation
# (τ* = a random candidate), `s1_direct` its route ablation (the goal point straight).
POINT_METHODS = ("s1", "s1_random", "s1_direct")


class EpisodeControl(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    v: Literal[1] = 1
    seq: int = Field(default=0, ge=0)
    stamp: float = 0.0
    episode_id: str = Field(default="", max_length=128)
    active: bool = False
    task: Literal["pointnav", "vln"] = "vln"
    method: Literal["stream", "wta", "meanpool", "single", "s1", "s1_random", "s1_direct"] = (
        "stream"
    )
    latency: str = Field(default="zero", max_length=64)
    goal: tuple[float, float] | None = None  # world frame, PointNav only
    # Sim clock: the lockstep component publishing this episode's observations during its ticks
    # (the daemon's simulator; the others then use tick n − 1's at tick n, `runtime.peers`), or
    # "" when the clock's driver publishes each before its tick (benchmark, external simulator).
    obs_peer: Literal["", "simulator"] = ""
    # The planner's noise seed for the episode (the API request's `seed`); None: derived from
    # `episode_id` (the benchmark's ids are seeded).
    seed: int | None = Field(default=None, ge=0, le=2**31 - 1)


def control_key(prefix: str, robot: str) -> str:
    return f"{prefix}/{robot}/episode"


class ControlPublisher:
    def __init__(self, session: zenoh.Session, key: str, counters: BusCounters) -> None:
        self.key = key
        self._counters = counters
        self._pub = session.declare_publisher(key, congestion_control=zenoh.CongestionControl.BLOCK)
        self._seq = 0
        self._lock = threading.Lock()
        self.current = EpisodeControl()

    def put(self, ctl: EpisodeControl | None = None) -> None:
        with self._lock:
            if ctl is not None:
                self.current = ctl
            self._seq += 1
            msg = self.current.model_copy(update={"seq": self._seq})
            self._pub.put(msg.model_dump_json().encode())
        self._counters.sent(self.key)

    def close(self) -> None:
        self._pub.undeclare()  # type: ignore[no-untyped-call]


class ControlSubscriber:
    """Keeps the newest valid EpisodeControl; `latest` is the idle default before any arrives."""

    def __init__(self, session: zenoh.Session, key: str, counters: BusCounters) -> None:
        self.key = key
        self._counters = counters
        self.latest = EpisodeControl()
        self._sub = session.declare_subscriber(key, self._on_sample)

    def _on_sample(self, sample: zenoh.Sample) -> None:
        try:
            msg = EpisodeControl.model_validate_json(sample.payload.to_bytes())
        except (ValidationError, ValueError):
            self._counters.bad(self.key)
            return
        self._counters.received(self.key, msg.seq)
        self.latest = msg

    def close(self) -> None:
        self._sub.undeclare()  # type: ignore[no-untyped-call]
