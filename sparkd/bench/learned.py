"""Learned methods in the benchmark: the daemon's own reasoner and planner processes, lockstepped.

A `BenchWorker` starts the runtime's component processes — `sparkd.runtime.reasoner` and
`sparkd.runtime.planner`, the very code `sparkd serve` supervises — ONCE, under a `Supervisor`
(restarts, process groups, PDEATHSIG) with `--clock sim`, connected to a private zenoh session on a
free loopback port, and reuses them for every episode it is given (loading models is slow). The
worker itself plays the simulator role, like an external simulator would (docs/benchmark.md):
it owns the `World` and the `SimClockDriver` and per tick

1. publishes the observation of the world *at the tick's time* (stamped with it),
2. advances the lockstep clock one tick — returns once reasoner and planner acked, so every output
   whose `available` stamp has come is already on the bus (zenoh keeps one link's order),
3. applies the newest `plan/traj` (the runtime simulator's `follow_plan`, anchored at the pose the
   plan was made from), or, for `single`, the parsed text action (`act_single`; the robot idles
   while the VLM reasons and no observation is published while an action executes).

Under `zero` (Idealized) every output is available in the tick of its input: the world is frozen
while models compute. Under `profile:NAME` / `measured` (Realistic) pedestrians move meanwhile.

Staleness (DESIGN §6): one guidance update per reasoner cycle — the first slots of the cycle reach
the planner (`stream`/`meanpool`: after the first token; `wta`: after the last), the final token
for `single`, each plan for `s1`. Lat = that availability − the stamp of the observation it was
computed from; Disp = mean pedestrian displacement over that interval. Rounded to µs / µm so runs
are bit-identical whatever clock offset an episode starts at.

Episodes are isolated although the processes persist: the episode control names a fresh episode
id (components ignore observations of any other), the planner reseeds per episode id, and each
episode starts after a drain gap longer than the slot-age limit plus a reasoner cycle, on a clock
time aligned to `ALIGN_S`, so a row never depends on which episodes the worker ran before.
"""

from __future__ import annotations

import asyncio
import atexit
import contextlib
import json
import logging
import math
import os
import socket
import threading
from collections import deque
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sparkd.bus.counters import BusCounters
from sparkd.bus.pubsub import Publisher, Subscriber
from sparkd.bus.session import BusSettings, open_session
from sparkd.clock import LatencyModel, SimClockDriver, WallClock
from sparkd.runtime.control import (
    POINT_METHODS,
    ControlPublisher,
    EpisodeControl,
    control_key,
)
from sparkd.runtime.simulator import Follower, act_single, follow_plan, obs_message, says_stop
from sparkd.runtime.supervisor import ProcessSpec, Supervisor
from sparkd.wire import BridgeSlots, Instruction, KeySpace, PlanTraj, VlmToken

log = logging.getLogger(__name__)

LEARNED = ("stream", "wta", "meanpool", "single", *POINT_METHODS)
COMPONENTS = ("reasoner", "planner")
ALIGN_S = 1.0  # episodes start on multiples of this clock time (planner phase stays fixed)
EPS = 1e-9


class BenchWorkerError(RuntimeError):
    """The component processes did not come up, or stopped acking the clock."""


@dataclass(frozen=True)
class WorkerSettings:
    dt: float = 0.05
    start_timeout_s: float = 120.0  # first ack: interpreters start and models load
    ack_timeout_s: float = 30.0
    gap_s: float = 4.0  # drain between episodes: > max_slot_age_s + one reasoner cycle
    threads: int = 1  # torch threads per component (more only contend on a shared CPU)
    # the planner computes a plan while this driver steps its world (`planner.compute_ahead`):
    # exact here, since `run` reads plans after each tick and acts on them from the next one
    compute_ahead: bool = True
    overrides: dict[str, Any] = field(default_factory=dict)  # dotted config keys


@dataclass
class EpisodeRun:
    """What one learned episode leaves besides its trace."""

    trace: Any
    ticks: int
    sim_s: float
    wall_s: float
    plans: int
    updates: list[tuple[float, float]]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _align(t: float) -> float:
    return math.ceil(t / ALIGN_S - 1e-6) * ALIGN_S


class BenchWorker:
    """Reasoner + planner processes and the simulator role; a context manager, reused per episode."""

    def __init__(self, settings: WorkerSettings | None = None) -> None:
        self.settings = settings or WorkerSettings()
        self.dt = self.settings.dt
        self._wall = WallClock()
        self._stack = contextlib.ExitStack()
        self._loop: asyncio.AbstractEventLoop | None = None
        self._stop: asyncio.Event | None = None
        self._thread: threading.Thread | None = None
        self._up = threading.Event()
        self._error: BaseException | None = None
        self.episodes = 0

    # -- life cycle ------------------------------------------------------------------------

    def __enter__(self) -> BenchWorker:
        try:
            self._open()
        except BaseException:
            self.close()
            raise
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _config(self, endpoint: str, robot: str) -> dict[str, Any]:
        from sparkd.config import resolve_config

        over: dict[str, Any] = {
            "zenoh.listen": [endpoint],
            "zenoh.connect": [],
            "robot.id": robot,
            "planner.compute_ahead": self.settings.compute_ahead,
            **self.settings.overrides,
        }
        cfg = resolve_config(overrides=over).model_dump(mode="json")
        cfg.get("api", {}).pop("token", None)
        return cfg

    def _open(self) -> None:
        st = self._stack
        endpoint = f"tcp/127.0.0.1:{_free_port()}"
        robot = f"bench-{os.getpid()}"
        cfg = self._config(endpoint, robot)
        self.keys = KeySpace(prefix=str(cfg["robot"]["key_prefix"]), robot=robot)
        self.max_tokens = int(cfg["reasoner"]["max_tokens"])
        self.ttl = float(cfg["planner"]["traj_ttl_s"])
        self.counters = BusCounters()
        self.session = open_session(BusSettings(mode="peer", listen=(endpoint,)))
        st.callback(self.session.close)
        c, k = self.counters, self.keys
        self.control = ControlPublisher(self.session, control_key(k.prefix, k.robot), c)
        st.callback(self.control.close)
        # Lossless and in order with the clock ticks (same priority, BLOCK): a benchmark must
        # never drop an observation nor let a tick overtake the observation of its time.
        self.pub_obs = Publisher(self.session, k.obs, realtime=False, counters=c)
        self.pub_instr = Publisher(self.session, k.instruction, realtime=False, counters=c)
        # direct: stored on zenoh's receive thread as they arrive (all kept, consumed by time)
        self._plans: deque[PlanTraj] = deque(maxlen=64)
        self.plans = Subscriber(
            self.session,
            k.plan_traj,
            callback=self._plans.append,
            counters=c,
            msg_type=PlanTraj,
            direct=True,
        )
        self._slots: deque[BridgeSlots] = deque(maxlen=8192)
        self._tokens: deque[VlmToken] = deque(maxlen=8192)
        subs = [
            Subscriber(
                self.session,
                k.bridge_slots,
                callback=self._slots.append,
                counters=c,
                msg_type=BridgeSlots,
                direct=True,
            ),
            Subscriber(
                self.session,
                k.vlm_token,
                callback=self._tokens.append,
                counters=c,
                msg_type=VlmToken,
                direct=True,
            ),
        ]
        for x in (self.pub_obs, self.pub_instr, self.plans, *subs):
            st.callback(x.close)
        self.driver = SimClockDriver(
            self.session,
            COMPONENTS,
            self.dt,
            keys=k,
            ack_timeout=self.settings.start_timeout_s,
            counters=c,
        )
        st.callback(self.driver.close)
        env = {
            "SPARKD_CONFIG_JSON": json.dumps(cfg),
            "OMP_NUM_THREADS": str(self.settings.threads),
            "MKL_NUM_THREADS": str(self.settings.threads),
            "SPARKD_LOG_LEVEL": os.environ.get("SPARKD_LOG_LEVEL", "WARNING"),
        }
        specs = [
            ProcessSpec(
                name=n,
                argv=["-m", f"sparkd.runtime.{n}", "--clock", "sim", "--dt", repr(self.dt)],
                env=env,
            )
            for n in COMPONENTS
        ]
        self._thread = threading.Thread(
            target=self._supervise, args=(specs,), name="bench-supervisor", daemon=True
        )
        self._thread.start()
        st.callback(self._shutdown)  # runs before the session closes
        if not self._up.wait(30.0) or self._error is not None:
            raise BenchWorkerError(f"supervisor did not start: {self._error!r}")
        t0 = self._wall.now()
        try:
            self.driver.advance(1)  # acked only once both processes loaded their models
        except TimeoutError as e:
            raise BenchWorkerError(f"component processes did not come up: {e}") from e
        self.driver.ack_timeout = self.settings.ack_timeout_s
        log.info("bench worker up in %.1f s (%s, robot %s)", self._wall.now() - t0, endpoint, robot)

    def _supervise(self, specs: list[ProcessSpec]) -> None:
        async def main() -> None:
            self._loop = asyncio.get_running_loop()
            self._stop = asyncio.Event()
            async with Supervisor(WallClock()) as sup:
                for s in specs:
                    sup.start(s)
                self._up.set()
                await self._stop.wait()

        try:
            asyncio.run(main())
        except BaseException as e:  # reported by _open / close; the thread must not die silently
            self._error = e
            log.exception("bench supervisor failed")
        finally:
            self._up.set()

    def _shutdown(self) -> None:
        if self._loop is not None and self._stop is not None:
            with contextlib.suppress(RuntimeError):
                self._loop.call_soon_threadsafe(self._stop.set)
        if self._thread is not None:
            self._thread.join(15.0)

    def close(self) -> None:
        self._stack.close()

    def _newest_plan(self, now: float, t0: float) -> PlanTraj | None:
        """The newest plan of this episode made in an earlier tick and available by `now`.

        "Earlier tick" (strictly before `now`) makes it independent of whether the planner's
        message of this very tick arrived before its ack: a zero-cost plan acts one tick later.
        """
        ok = [p for p in list(self._plans) if p.obs_stamp >= t0 - EPS and p.available < now - EPS]
        return max(ok, key=lambda p: p.seq) if ok else None

    # -- one episode -----------------------------------------------------------------------

    def _idle_until(self, t: float) -> None:
        while self.driver.now() < t - self.dt / 2:
            self.driver.advance(1)

    def run(
        self, spec: Any, method: str, latency: str, world_settings: Any, scene: Any, run_id: str
    ) -> EpisodeRun:
        """Run `method` on `spec` under latency model `latency` ("zero" = Idealized)."""
        from sparkd.sim.world import World

        if method not in LEARNED:
            raise ValueError(f"{method!r} is not a learned method ({LEARNED})")
        model = LatencyModel.from_spec(latency)
        world = World(spec, world_settings, scene=scene)
        dt = self.dt
        if abs(world.dt - dt) > EPS:
            raise ValueError(f"world dt {world.dt} != clock dt {dt}")
        ep_id = f"{run_id}#{self.episodes}"
        self.episodes += 1
        goal = (float(spec.goal[0]), float(spec.goal[1])) if method in POINT_METHODS else None
        now = self.driver.now()
        self.control.put(
            EpisodeControl(
                episode_id=ep_id[:128],
                active=True,
                task=spec.task,
                method=method,
                latency=model.spec,
                goal=goal,
                stamp=now,
            )
        )
        text = spec.instruction or f"Go to the point {spec.goal[0]:.1f}, {spec.goal[1]:.1f}."
        self.pub_instr.put(Instruction(stamp=now, episode_id=ep_id[:128], text=text))
        # Drain the previous episode (pending outputs, slots younger than max_slot_age_s) and
        # start on an aligned clock time.
        t0 = _align(now + self.settings.gap_s)
        self._idle_until(t0 - dt)
        self._slots.clear()
        self._tokens.clear()
        wall0 = self._wall.now()
        follow = Follower(self.ttl)
        actions: deque[str] = deque(maxlen=4)
        obs_log: list[float] = []  # stamps of the observations published
        seen_cycles: set[int] = set()
        text_parts: list[str] = []
        first_token: dict[int, float] = {}
        slots_due: list[BridgeSlots] = []
        tokens_due: list[VlmToken] = []
        plans_applied = 0
        ticks = 0
        while not world.done:
            tau = self.driver.now() + dt
            rel = tau - t0
            caught_up = world.time <= rel + EPS
            if caught_up:
                o = world.observe()
                self.pub_obs.put(obs_message(o, ep_id[:128], ticks, tau))
                obs_log.append(tau)
                follow.poses.append((tau, np.asarray(o.pose, np.float64).copy()))
                follow.peds.append((tau, world.pedestrian_states()[:, :2].copy()))
            self.driver.advance(1)
            ticks += 1
            now = tau
            # -- guidance that became available in this tick (sent up to a tick early) ---------
            while self._slots:
                slots_due.append(self._slots.popleft())
            while self._tokens:
                tokens_due.append(self._tokens.popleft())
            for m in _take_due(slots_due, now):
                if m.cycle in seen_cycles or m.obs_stamp < t0 - EPS:
                    continue
                seen_cycles.add(m.cycle)
                _record(world, follow, float(m.obs_stamp), float(m.available))
            for tok in _take_due(tokens_due, now):
                first_token.setdefault(tok.cycle, float(tok.available))
                text_parts.append(tok.text)
                if not tok.final:
                    continue
                answer = " ".join(text_parts)
                text_parts.clear()
                if method != "single":
                    # Slot methods follow the planner; the VLM's "stop" ends the episode (once
                    # its last token is available), as the reason-then-act one's does.
                    first_token.pop(tok.cycle, None)
                    if says_stop(answer):
                        world.stop()
                    continue
                actions.append(answer)
                start = first_token.pop(tok.cycle) - model.cost("prefill", 0.0)
                seen = [s for s in obs_log if s <= start + EPS]
                if seen:
                    _record(world, follow, seen[-1], float(tok.available))
            if world.done:
                break
            # -- act ----------------------------------------------------------------------------
            if world.time <= rel + EPS:
                if method == "single":
                    act_single(world, actions, dt)
                else:
                    plan = self._newest_plan(now, t0)
                    if follow_plan(world, follow, plan, now, dt, record=False):
                        plans_applied += 1
                        if method in POINT_METHODS and plan is not None:
                            _record(world, follow, float(plan.obs_stamp), float(plan.available))
            if len(obs_log) > 256:
                del obs_log[:128]
        trace = world.trace()
        return EpisodeRun(
            trace=trace,
            ticks=ticks,
            sim_s=ticks * dt,
            wall_s=self._wall.now() - wall0,
            plans=plans_applied,
            updates=list(trace.updates),
        )


def _take_due(queue: list[Any], now: float) -> list[Any]:
    """Remove and return (in order) the messages of `queue` available before this tick."""
    due = [m for m in queue if m.available < now - EPS]
    queue[:] = [m for m in queue if m.available >= now - EPS]
    return due


def _peds_at(follow: Follower, t: float) -> np.ndarray | None:
    for s, p in follow.peds:
        if s >= t - EPS:
            return p
    return None


def _record(world: Any, follow: Follower, obs_t: float, avail_t: float) -> None:
    """One guidance update: Lat = avail − obs, Disp = mean pedestrian displacement in between."""
    a, b = _peds_at(follow, obs_t), _peds_at(follow, avail_t)
    disp = 0.0
    if a is not None and b is not None and a.shape == b.shape and len(a):
        disp = float(np.mean(np.linalg.norm(b - a, axis=1)))
    world.record_update(round(max(0.0, avail_t - obs_t), 6), round(disp, 6))


# -- one worker per process ---------------------------------------------------------------
# A pool (or ray) worker process runs many jobs; starting the component processes per job
# would spend most of the benchmark loading models. So each process keeps one BenchWorker,
# started on first use and closed at exit (its children also die with it: PDEATHSIG).

_SHARED: dict[str, BenchWorker] = {}


def shared_worker(settings: WorkerSettings | None = None) -> BenchWorker:
    settings = settings or WorkerSettings()
    key = repr(settings)
    w = _SHARED.get(key)
    if w is None:
        close_shared_workers()
        w = BenchWorker(settings).__enter__()
        _SHARED[key] = w
        atexit.unregister(close_shared_workers)
        atexit.register(close_shared_workers)
    return w


def close_shared_workers() -> None:
    while _SHARED:
        _, w = _SHARED.popitem()
        with contextlib.suppress(Exception):
            w.close()
