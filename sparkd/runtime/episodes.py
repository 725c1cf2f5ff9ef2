"""Episodes started over the API: the daemon side (records, simulator process, events).

One episode runs at a time per robot (the reasoner and planner serve one robot). Starting one
publishes the episode control (method, task, goal) to the components, spawns the built-in
simulator (`sparkd.runtime.simulator`, a bus client like a real robot) as a one-shot supervised
process and, when the clock is in `sim` mode, drives the lockstep clock as fast as every component
acks. What the components publish comes back over zenoh: the simulator's per-tick `metrics`
become `tick` events, `vlm/token` become `token` events, and the simulator's final metrics the
`end` event, fanned out to websocket clients through a `Broadcast` (slow clients are dropped).
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import logging
import uuid
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from sparkd.clock import ClockTimeout
from sparkd.runtime.control import ControlPublisher, EpisodeControl
from sparkd.runtime.fanout import Broadcast, Event
from sparkd.runtime.lockstep import ClockController
from sparkd.runtime.supervisor import ProcessSpec, Supervisor

log = logging.getLogger(__name__)

SIMULATOR = "simulator"
TERMINAL = frozenset({"finished", "stopped", "failed"})


class EpisodeConflict(RuntimeError):
    """Another episode is running."""


class EpisodeNotFound(KeyError):
    pass


@dataclass
class Episode:
    id: str
    request: dict[str, Any]
    latency: str
    created: float
    broadcast: Broadcast
    status: str = "pending"
    started: float | None = None
    ended: float | None = None
    sim_time: float = 0.0
    ticks: int = 0
    tokens: int = 0
    plans: int = 0
    metrics: dict[str, float] = field(default_factory=dict)
    error: str | None = None
    done: asyncio.Event = field(default_factory=asyncio.Event)
    stop_requested: bool = False
    last_plan: dict[str, float] = field(default_factory=dict)


def tick_event(ep: Episode, values: dict[str, float]) -> Event:
    """The `tick` event from the simulator's per-tick metrics (`ped.i.x`, `ped.i.y`, ...)."""
    peds: list[list[float]] = []
    i = 0
    while f"ped.{i}.x" in values:
        peds.append([values[f"ped.{i}.x"], values[f"ped.{i}.y"]])
        i += 1
    return {
        "type": "tick",
        "episode": ep.id,
        "tick": int(values.get("tick", ep.ticks)),
        "time": values.get("time", 0.0),
        "pose": [values.get("x", 0.0), values.get("y", 0.0), values.get("yaw", 0.0)],
        "pedestrians": peds,
        "slot": {
            "cycle": int(ep.last_plan.get("slot_cycle", -1)),
            "k": int(ep.last_plan.get("slot_k", -1)),
            "age": ep.last_plan.get("slot_age"),
        },
        "plan_latency": ep.last_plan.get("compute_s"),
        "fallback": bool(ep.last_plan.get("fallback", 0.0)),
    }


class EpisodeManager:
    """Owns the episode records; all methods run on the event loop (zenoh hands over)."""

    def __init__(
        self,
        *,
        loop: asyncio.AbstractEventLoop,
        tg: asyncio.TaskGroup,
        supervisor: Supervisor,
        clock: ClockController,
        control: ControlPublisher,
        component_spec: Callable[[str, list[str], bool], ProcessSpec],
        stream_queue: int = 512,
        on_drop: Callable[[], None] | None = None,
        on_end: Callable[[str], None] | None = None,
        max_history: int = 100,
    ) -> None:
        self._loop = loop
        self._tg = tg
        self._sup = supervisor
        self._clock = clock
        self._control = control
        self._spec = component_spec
        self._queue = stream_queue
        self._on_drop = on_drop
        self._on_end = on_end
        self._max_history = max_history
        self.episodes: dict[str, Episode] = {}
        self.current: Episode | None = None

    # -- API side --------------------------------------------------------------------------

    def create(self, request: dict[str, Any], latency: str) -> Episode:
        if self.current is not None and self.current.status not in TERMINAL:
            raise EpisodeConflict(f"episode {self.current.id} is {self.current.status}")
        ep = Episode(
            id=uuid.uuid4().hex[:12],
            request=request,
            latency=latency,
            created=self._clock.now(),
            broadcast=Broadcast(maxsize=self._queue, on_drop=self._on_drop),
        )
        self.episodes[ep.id] = ep
        self.current = ep
        self._trim()
        self._tg.create_task(self._run(ep), name=f"episode-{ep.id}")
        return ep

    def get(self, episode_id: str) -> Episode:
        try:
            return self.episodes[episode_id]
        except KeyError:
            raise EpisodeNotFound(episode_id) from None

    def stop(self, episode_id: str) -> Episode:
        ep = self.get(episode_id)
        if ep.status not in TERMINAL:
            ep.stop_requested = True
            ep.done.set()
        return ep

    def _trim(self) -> None:
        old = [e for e in self.episodes.values() if e.status in TERMINAL]
        for e in old[: max(0, len(self.episodes) - self._max_history)]:
            del self.episodes[e.id]

    # -- bus side (called from zenoh threads) ----------------------------------------------

    def on_metrics(self, msg: Any) -> None:
        self._loop.call_soon_threadsafe(self._metrics, msg.episode_id, dict(msg.values))

    def on_token(self, msg: Any) -> None:
        self._loop.call_soon_threadsafe(
            self._token, msg.cycle, msg.k, msg.text, msg.final, msg.available
        )

    def on_plan(self, msg: Any) -> None:
        self._loop.call_soon_threadsafe(
            self._plan,
            {
                "slot_cycle": float(msg.slot_cycle),
                "slot_k": float(msg.slot_k),
                "slot_age": float(msg.slot_age),
                "compute_s": float(msg.compute_s),
                "fallback": float(msg.fallback),
            },
        )

    def _active(self) -> Episode | None:
        ep = self.current
        return ep if ep is not None and ep.status == "running" else None

    def _metrics(self, episode_id: str, values: dict[str, float]) -> None:
        ep = self._active()
        if ep is None or episode_id != ep.id:
            return
        if values.get("final", 0.0) > 0.0:
            ep.metrics = {k: v for k, v in values.items() if not k.startswith("ped.")}
            ep.done.set()
            return
        ep.ticks += 1
        ep.sim_time = values.get("time", ep.sim_time)
        ep.broadcast.publish(tick_event(ep, values))

    def _token(self, cycle: int, k: int, text: str, final: bool, available: float) -> None:
        ep = self._active()
        if ep is None:
            return
        ep.tokens += 1
        ep.broadcast.publish(
            {
                "type": "token",
                "episode": ep.id,
                "cycle": cycle,
                "k": k,
                "text": text,
                "final": final,
                "available": available,
            }
        )

    def _plan(self, info: dict[str, float]) -> None:
        ep = self._active()
        if ep is None:
            return
        ep.plans += 1
        ep.last_plan = info

    # -- the episode task ------------------------------------------------------------------

    async def _run(self, ep: Episode) -> None:
        req = ep.request
        ctl = EpisodeControl(
            episode_id=ep.id,
            active=True,
            task=req["task"],
            method=req["method"],
            latency=ep.latency,
            goal=req.get("goal"),
            stamp=self._clock.now(),
            obs_peer="simulator" if self._clock.mode == "sim" else "",
            seed=int(req.get("seed", 0)),
        )
        spec = {**req, "id": ep.id, "latency": ep.latency}
        sim_mode = self._clock.mode == "sim"
        try:
            if ctl.task == "pointnav" and ctl.goal is None:
                # the planner needs the goal the simulator will pick: the same seeded spec
                from sparkd.runtime.simulator import build_spec

                built = await asyncio.to_thread(build_spec, {**req, "id": ep.id})
                goal = (float(built.goal[0]), float(built.goal[1]))
                ctl = ctl.model_copy(update={"goal": goal})
                req["goal"] = list(goal)  # the episode's view shows it
            # Stamped now: under the sim clock the simulator is a lockstep member from the next
            # tick on (nothing awaits between here and `_drive`), which `runtime.peers` relies on.
            self._control.put(ctl.model_copy(update={"stamp": self._clock.now()}))
            self._sup.start(self._spec(SIMULATOR, ["--episode-json", json.dumps(spec)], False))
            ep.status = "running"
            ep.started = self._clock.now()
            if sim_mode:
                await self._drive(ep)
            else:
                await self._wait_wall(ep)
            if ep.stop_requested:
                ep.status = "stopped"
            elif ep.error is not None:
                ep.status = "failed"
            else:
                ep.status = "finished"
        except Exception as e:  # an episode failure must not take the daemon down
            log.exception("episode %s failed", ep.id)
            ep.error = f"{type(e).__name__}: {e}"
            ep.status = "failed"
        finally:
            self._clock.owner = None
            if sim_mode:
                self._clock.set_components(self._clock.components - {SIMULATOR})
            with contextlib.suppress(Exception):
                await self._sup.stop(SIMULATOR)
            with contextlib.suppress(Exception):
                self._control.put(EpisodeControl(stamp=self._clock.now()))
            ep.ended = self._clock.now()
            ep.broadcast.finish(
                {
                    "type": "end",
                    "episode": ep.id,
                    "status": ep.status,
                    "metrics": ep.metrics,
                    "ticks": ep.ticks,
                    "tokens": ep.tokens,
                    "plans": ep.plans,
                    "error": ep.error,
                }
            )
            if self._on_end is not None:
                self._on_end(ep.status)

    def _simulator_gone(self) -> bool:
        mp = self._sup.get(SIMULATOR)
        return (
            mp is None
            or mp.exited.is_set()
            or (mp.proc is not None and mp.proc.returncode is not None)
        )

    async def _drive(self, ep: Episode) -> None:
        """Sim clock: advance tick by tick (each returns after all acks) until the episode ends."""
        self._clock.owner = ep.id
        self._clock.set_components(self._clock.components | {SIMULATOR})
        limit = float(ep.request["max_duration_s"])
        t0 = self._clock.now()
        while not ep.done.is_set():
            if self._simulator_gone():
                await asyncio.sleep(0.2)  # let its final metrics arrive
                if not ep.done.is_set():
                    ep.error = "simulator exited before the episode ended"
                return
            advance = asyncio.ensure_future(self._clock.advance(1, owner=ep.id))
            ended = asyncio.ensure_future(ep.done.wait())
            try:
                await asyncio.wait({advance, ended}, return_when=asyncio.FIRST_COMPLETED)
            except BaseException:
                advance.cancel()  # cancelled (shutdown): as when awaiting the advance directly
                raise
            finally:
                ended.cancel()
            if not advance.done():
                # The simulator's final metrics (handed over on another zenoh thread than its
                # ack) arrived only after the next tick went out: it has ended and will never
                # ack that tick. Stop waiting for it; the tick completes with the others' acks.
                self._clock.set_components(self._clock.components - {SIMULATOR})
                with contextlib.suppress(ClockTimeout):
                    await advance
                return
            try:
                now = advance.result()
            except ClockTimeout as e:
                ep.error = str(e)
                return
            if now - t0 >= limit + 1.0:  # the simulator stops itself at max_duration_s
                ep.error = f"no end from the simulator after {limit} s of sim time"
                return

    async def _wait_wall(self, ep: Episode) -> None:
        limit = float(ep.request["max_duration_s"]) + 30.0  # + start-up
        deadline = self._loop.time() + limit
        while not ep.done.is_set():
            if self._simulator_gone():
                await asyncio.sleep(0.2)
                if not ep.done.is_set():
                    ep.error = "simulator exited before the episode ended"
                return
            if self._loop.time() > deadline:
                ep.error = f"episode did not end within {limit:.0f} s"
                return
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(ep.done.wait(), 0.25)
