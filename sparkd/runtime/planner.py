"""The planner process: every `planner.period_s` of clock time, plan on the freshest inputs.

It never waits for the reasoner. Each period it takes the latest observation (zenoh latest-value
subscriber) and the newest slots — from the shared-memory `SlotBuffer` the reasoner writes on this
host, or from the `bridge/slots` zenoh feeder when the reasoner runs elsewhere (whichever is newer)
— runs `FlowPlanner.plan` and publishes `plan/traj` with the slot version and age it used. Slots
older than `planner.max_slot_age_s` are not used: the plan falls back to no-goal mode and is
flagged (`fallback=True`). PointNav (`s1`, `s1_random`) plans toward a waypoint on the route to the
episode's goal through the robot's own map (`EgoMap`, built from the observations it plans on;
`planner.route: false` or the `s1_direct` method give it the goal point straight).

Under the sim clock an output is released only once the clock reaches its `available` stamp
(start + latency-model cost), so consumers see it when a real planner would have finished. There it
also waits, before reading slots at tick n, for the reasoner's ack of tick n − 1 (lockstep
ordering, already in flight when tick n comes; never a reasoning cycle), so a lockstep run is the
same under any CPU load. In an API episode the daemon's simulator is a lockstep peer
(`EpisodeControl.obs_peer`): the planner then plans at tick n on the observation of tick n − 1
(`runtime.peers.ObsFeed`) and releases each plan a tick before it is due.
"""

from __future__ import annotations

import logging
import math
import zlib
from collections import deque
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from sparkd.bus.pubsub import Subscriber
from sparkd.bus.slot_buffer import SlotBuffer, SlotBufferError
from sparkd.clock import LatencyModel, WallClock
from sparkd.runtime.component import Component, run_component
from sparkd.runtime.control import POINT_METHODS
from sparkd.runtime.peers import ObsFeed, PeerAcks
from sparkd.wire import BridgeSlots, PlanTraj

log = logging.getLogger(__name__)

NAME = "planner"


def slot_buffer_name(prefix: str, robot: str) -> str:
    return f"sparkd-{prefix.replace('/', '-')}-{robot}-slots"


class SlotSource:
    """Newest slots from shared memory or the zenoh feeder; never blocks."""

    def __init__(self, comp: Component) -> None:
        self._comp = comp
        self._name = slot_buffer_name(comp.keys.prefix, comp.keys.robot)
        self._buf: SlotBuffer | None = None
        self._next_attach = 0.0
        self._wall = WallClock()
        # Sim clock: every received slot version is kept (the reasoner sends them a tick early)
        # and the newest one available a full tick before `now` is used: slots come straight
        # from the reasoner, ticks from the clock owner, so only that margin orders them
        # (deterministic lockstep, at the price of ≤ one extra tick of guidance delay).
        self._sim = comp.sim is not None
        self._dt = float(comp.args.dt)
        self._history: deque[BridgeSlots] = deque(maxlen=64)
        # Sim clock: the reasoner's acks, seen on the same link and at the same priority as its
        # slots (Component.publisher), order them causally; see `_await_reasoner`.
        self._acks = PeerAcks(comp, ["reasoner"]) if self._sim else None
        self._feed = comp.closing(
            Subscriber(
                comp.session,
                comp.keys.bridge_slots,
                callback=self._history.append if self._sim else None,
                latest=True,
                counters=comp.counters,
                msg_type=BridgeSlots,
                direct=self._sim,
            )
        )

    @property
    def barrier_timeouts(self) -> int:
        return self._acks.timeouts if self._acks is not None else 0

    def _await_reasoner(self) -> None:
        """Sim clock: before reading slots at tick n, wait until the reasoner's ack of tick n − 1
        has arrived, so every slot version it released during that tick is here too, whatever
        the CPU load (without it, a slot delayed by more than a tick changed a lockstep run).
        The driver sent tick n only after that ack, so the wait is short. Skipped while the
        reasoner has never acked (not part of this lockstep); a timeout is counted and logged."""
        info = self._comp.sim.last_tick if self._comp.sim is not None else None
        if info is None or self._acks is None or self._acks.acked("reasoner") < 0:
            return
        self._acks.wait("reasoner", info.tick - 1)

    def _attach(self) -> None:
        now = self._wall.now()
        if self._buf is not None or now < self._next_attach:
            return
        self._next_attach = now + 1.0
        try:
            self._buf = SlotBuffer.attach(self._name)
        except (SlotBufferError, OSError, ValueError):
            self._buf = None

    def read(
        self, now: float, since: float = -math.inf
    ) -> tuple[np.ndarray, int, int, float] | None:
        """(slots (N, d), cycle, k, stamp) of the newest version computed from an observation
        stamped at or after `since` (the episode's first: none of the episode before), or None."""
        since -= 1e-9
        if self._sim:
            self._await_reasoner()
            ok = [
                m
                for m in list(self._history)
                if m.available < now - self._dt - 1e-9 and m.obs_stamp >= since
            ]
            if not ok:
                return None
            m = max(ok, key=lambda x: (x.cycle, x.k))
            return (np.asarray(m.slots), int(m.cycle), int(m.k), float(m.available))
        self._attach()
        best: tuple[np.ndarray, int, int, float] | None = None
        if self._buf is not None:
            try:
                r = self._buf.read(now)
            except Exception:  # the reasoner restarted and re-created the block
                self._buf.close()
                self._buf = None
                r = None
            if r is not None and r.stamp >= since:  # made (so available) after `since`
                best = (r.value, r.cycle, r.k, r.stamp)
        msg = self._feed.latest()
        if msg is not None and msg.obs_stamp < since:
            msg = None
        if msg is not None and (best is None or (msg.cycle, msg.k) > (best[1], best[2])):
            best = (np.asarray(msg.slots), int(msg.cycle), int(msg.k), float(msg.available))
        return best

    def close(self) -> None:
        if self._buf is not None:
            self._buf.close()
            self._buf = None


@dataclass(frozen=True)
class PlannerOptions:
    """What the planner process takes from the config's `planner` section: the fields of
    `sparkd.config.PlannerSettings` with the same names (a test keeps them in step)."""

    period_s: float = 0.1
    max_slot_age_s: float = 2.0
    n_candidates: int = 16  # N_c
    euler_steps: int = 5  # J
    route: bool = True
    recovery: bool = True
    turn: bool = False
    layout_cost: float = 10.0  # the own map's layout prior as a route cost (0 = off)
    layout_checkpoint: str | None = None  # None = the shipped layout_prior
    layout_block_p: float | None = 0.5  # the prior as obstacles (None = off)
    layout_source: str = "wall_lines"  # or "learned"
    wall_lines_m: float = 8.0
    slot_turn: bool = False
    intent_checkpoint: str | None = None  # None = the shipped intent_label
    slot_recovery: bool = False  # slot goals: step off what a stalled robot is pressed against
    walker_memory: bool = True  # point route: re-pick τ* clear of the walkers seen
    walker_keep_s: float = 2.0  # …kept this long after they were last seen
    slot_walker_memory: bool = False  # slot goals: the same, along τ*'s own way
    variant: str = "fast"  # the shipped planner: "fast" or "wide" ("default": wide's old name)
    # Benchmark workers only: under the sim clock, ack a planning tick at once and compute its
    # plan on a thread while the driver steps its world, releasing it before the next tick's
    # ack. Exact for a driver that acts on a plan from the tick after the one it was made in
    # and reads plans after each tick (`BenchWorker`); never with an observation peer (the
    # daemon's simulator reads a tick's plans before the next ack), where it stays off.
    compute_ahead: bool = False
    checkpoint: str | None = None  # planner checkpoint folder (None = the shipped `variant`)
    critic_checkpoint: str | None = None

    @classmethod
    def from_config(cls, cfg: dict[str, Any]) -> PlannerOptions:
        section = dict(cfg.get("planner", {}))
        return cls(**{f.name: section[f.name] for f in fields(cls) if f.name in section})


class _Shutdown:
    """Closes the compute-ahead thread with the component."""

    def __init__(self, pool: ThreadPoolExecutor) -> None:
        self._pool = pool

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)


def _robot_frame(pose: np.ndarray, goal_xy: tuple[float, float]) -> np.ndarray:
    x, y, yaw = (float(v) for v in pose)
    dx, dy = goal_xy[0] - x, goal_xy[1] - y
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([c * dx + s * dy, -s * dx + c * dy], dtype=np.float32)  # (2,)


def main(comp: Component) -> None:
    import torch

    from sparkd.models.checkpoint import asset_dir
    from sparkd.models.egomap import EgoMap, EgoMapConfig
    from sparkd.models.intent import IntentProbe, SlotTurn
    from sparkd.models.obs import MotionHistory
    from sparkd.models.planner import FlowPlanner, PointGoal, SlotGoal, retime
    from sparkd.models.recovery import RouteTurn, SlotRecovery, StallRecovery, slot_map
    from sparkd.models.walkers import WalkerWatch, memory_config, slot_goal

    torch.manual_seed(0)  # a model without a shipped checkpoint is the same random one everywhere

    opts = PlannerOptions.from_config(comp.cfg)
    period, max_age = opts.period_s, opts.max_slot_age_s
    n_cand, steps = opts.n_candidates, opts.euler_steps
    use_route = opts.route
    use_recovery = use_route and opts.recovery
    use_turn = use_route and opts.turn
    planner = FlowPlanner.load(opts.checkpoint, opts.critic_checkpoint, opts.variant)
    slots = comp.closing(SlotSource(comp))
    obs_feed = ObsFeed(comp)
    # the robot's own map for the point-goal route (per episode), with the camera's field of view
    fov = float(dict(comp.cfg.get("sim", {})).get("fov_deg", 90.0))
    egomap = EgoMap(
        EgoMapConfig(
            fov_deg=fov,
            layout_cost=float(opts.layout_cost),
            layout_checkpoint=None
            if opts.layout_checkpoint is None
            else str(opts.layout_checkpoint),
            layout_block_p=None if opts.layout_block_p is None else float(opts.layout_block_p),
            layout_source=str(opts.layout_source),
            wall_lines_m=float(opts.wall_lines_m),
        )
    )
    stall = StallRecovery()  # per episode with the map
    # point route: the walkers seen, for a re-pick of τ* (per episode with the map)
    watch = WalkerWatch(memory_config(opts.walker_keep_s)) if opts.walker_memory else None
    shim = RouteTurn()  # per episode with the map
    slot_shim = (
        SlotTurn(IntentProbe.load(opts.intent_checkpoint or asset_dir("intent_label")))
        if opts.slot_turn
        else None
    )
    slot_turn_errors = [0]  # slots the probe could not read (counted, logged)
    # slot goals: the step off an obstacle, on a map of its own (per episode, no goal)
    slot_rescue = SlotRecovery() if opts.slot_recovery else None
    # slot goals: the walkers seen, for a re-pick of τ* along its own way (on that map)
    slot_watch = WalkerWatch(memory_config(opts.walker_keep_s)) if opts.slot_walker_memory else None
    slot_egomap: EgoMap | None = None
    slot_map_episode: str | None = None
    map_episode: str | None = None  # the episode the own map belongs to
    comp.extra_values = lambda: {
        "models_loaded": 1.0,
        "planner_vf_width": float(planner.cfg.vf_width or planner.cfg.d),  # which planner runs
        "slot_barrier_timeouts": float(slots.barrier_timeouts),
        "obs_barrier_timeouts": float(obs_feed.timeouts),
        "route_searches": float(egomap.replans),
        "route_unreachable": float(egomap.unreachable),
        "route_layout_cost": float(egomap.cfg.layout_cost),  # the layout prior's cost (0: off)
        # the prior as obstacles: its threshold (0: off) and the wall-lines source (1: on)
        "route_layout_block_p": float(egomap.cfg.layout_block_p or 0.0),
        "route_wall_lines": float(egomap.cfg.layout_source == "wall_lines"),
        "stall_recoveries": float(stall.triggered),
        "stall_recoveries_refused": float(stall.refused),
        "route_turns": float(shim.turns),
        "slot_turns": float(slot_shim.turns if slot_shim is not None else 0),
        "slot_turn_errors": float(slot_turn_errors[0]),
        "slot_recoveries": float(slot_rescue.triggered if slot_rescue is not None else 0),
        "slot_recoveries_refused": float(slot_rescue.refused if slot_rescue is not None else 0),
        "walker_dangers": float(watch.dangers if watch is not None else 0),
        "walker_repicks": float(watch.replaced if watch is not None else 0),
        "slot_walker_dangers": float(slot_watch.dangers if slot_watch is not None else 0),
        "slot_walker_repicks": float(slot_watch.replaced if slot_watch is not None else 0),
    }
    assert comp.control is not None
    control = comp.control

    pub = comp.publisher(comp.keys.plan_traj)
    wall = WallClock()
    pending: deque[PlanTraj] = deque()
    latency_spec = "zero"
    latency = LatencyModel.from_spec("zero")
    next_plan = -1.0
    seed = 0
    seed_episode: str | None = None
    phase_episode: str | None = None
    episode_start = -math.inf  # stamp of the episode's first observation
    history = MotionHistory()  # the motion-aware critic's previous frame (per episode)
    # compute-ahead (benchmark workers): a plan is computed on this thread while the driver
    # steps its world, and released before the next tick's ack (see PlannerOptions)
    ahead = ThreadPoolExecutor(1, "plan-ahead") if opts.compute_ahead and comp.sim else None
    if ahead is not None:
        comp.closing(_Shutdown(ahead))
    inflight: Future[PlanTraj | None] | None = None

    def release(msg: PlanTraj, now: float, early: float) -> None:
        if comp.sim is not None and msg.available > now + early + 1e-9:
            pending.append(msg)
        else:
            pub.put(msg)

    def make_plan(
        now: float, obs: Any, ctl: Any, lat: LatencyModel, got: Any, seed: int
    ) -> PlanTraj | None:
        """One plan on inputs read at tick `now` (everything it touches is the planner's own)."""
        nonlocal map_episode, slot_egomap, slot_map_episode
        goal: Any = None
        rescue: np.ndarray | None = None
        routed = False  # a point goal along the own map's route (the map is this plan's)
        fallback = False
        slot_cycle, slot_k, slot_age = -1, -1, 0.0
        if ctl.method in POINT_METHODS and ctl.goal is not None:
            target = np.asarray(ctl.goal, np.float64)
            if use_route and ctl.method != "s1_direct":
                pose = np.asarray(obs.pose, np.float64)
                if map_episode != ctl.episode_id:
                    map_episode = ctl.episode_id
                    egomap.reset(pose[:2], target)
                    stall.reset()
                    shim.reset()
                    if watch is not None:
                        watch.reset()
                egomap.update(np.asarray(obs.depth, np.float32), pose, float(obs.stamp))
                routed = True
                target = egomap.waypoint(pose)
                if use_recovery:
                    rescue = stall.step(float(obs.stamp), pose, egomap)
                if use_turn and rescue is None:
                    rescue = shim.step(pose, target)
            goal = PointGoal(_robot_frame(obs.pose, (float(target[0]), float(target[1]))))
        elif got is not None and now - got[3] <= max_age:
            value, slot_cycle, slot_k, stamp = got
            slot_age = max(0.0, now - stamp)
            goal = SlotGoal(value)
            if slot_shim is not None:
                try:
                    rescue = slot_shim.step(np.asarray(value, np.float32))
                except ValueError as e:  # slots of another shape than the probe's
                    slot_turn_errors[0] += 1
                    log.error("slot turn: %s", e)
        else:
            fallback = True  # no (fresh) guidance: no-goal mode, flagged
            if got is not None:
                slot_age = max(0.0, now - got[3])
        depth = np.asarray(obs.depth, dtype=np.float32)
        prev_depth, ego = history.previous(float(obs.stamp), np.asarray(obs.pose))
        history.push(float(obs.stamp), depth, np.asarray(obs.pose))
        t0 = wall.now()
        try:
            res = planner.plan(
                np.asarray(obs.rgb),
                depth,
                goal,
                n_candidates=n_cand,
                steps=steps,
                seed=seed,
                select="random" if ctl.method == "s1_random" else "critic",
                prev_depth=prev_depth,
                ego=ego,
            )
        except ValueError as e:  # e.g. slots of another shape than this planner's
            log.error("plan failed: %s", e)
            return None
        if watch is not None and routed and isinstance(goal, PointGoal):
            # as `run_pointnav`: the tracks follow every plan; a re-pick gives way to a rescue
            pose = np.asarray(obs.pose, np.float64)
            watch.update(egomap, pose[:2], float(obs.stamp))
            cands = retime(res.candidates, planner.point_pace)
            scores = None if ctl.method == "s1_random" else res.scores  # no critic at all
            pick = watch.choose(res.traj, cands, scores, pose, float(obs.stamp), goal.xy, egomap)
            if pick is not None and rescue is None:
                rescue = pick
        if isinstance(goal, SlotGoal) and (slot_rescue is not None or slot_watch is not None):
            pose, stamp = np.asarray(obs.pose, np.float64), float(obs.stamp)
            if slot_egomap is None or slot_map_episode != ctl.episode_id:
                slot_map_episode = ctl.episode_id
                slot_egomap = slot_map(fov, pose)
                for part in (slot_rescue, slot_watch):
                    if part is not None:
                        part.reset()
            slot_egomap.update(depth, pose, stamp)
            if slot_watch is not None:  # as `run_vln`: a re-pick gives way to a turn
                slot_watch.update(slot_egomap, pose[:2], stamp)
                cands = retime(res.candidates, planner.slot_pace)
                goal_xy = slot_goal(res.traj)
                pick = slot_watch.choose(
                    res.traj, cands, res.scores, pose, stamp, goal_xy, slot_egomap
                )
                if pick is not None and rescue is None:
                    rescue = pick
            if slot_rescue is not None:
                off = slot_rescue.step(
                    stamp, pose, slot_egomap, res.traj if rescue is None else rescue
                )
                rescue = rescue if off is None else off
        measured = wall.now() - t0
        available = now + (measured if comp.sim is None else lat.cost("plan", measured))
        return PlanTraj(
            stamp=now,
            available=available,
            traj=np.asarray(res.traj if rescue is None else rescue, np.float32),
            candidates=np.asarray(res.candidates, np.float32),
            scores=np.asarray(res.scores, np.float32),
            slot_cycle=slot_cycle,
            slot_k=slot_k,
            slot_age=slot_age,
            obs_stamp=float(obs.stamp),
            compute_s=measured,
            fallback=fallback,
        )

    for now in comp.ticks(period):
        # The daemon's simulator is a lockstep peer: a plan goes out a tick before it is due
        # (the simulator uses it once its clock passed `available`, after this tick's ack), so
        # it is there in time whatever the load. A driver reading plans after each tick gets
        # them in the tick they are due.
        early = comp.args.dt if control.latest.obs_peer else 0.0
        if inflight is not None:  # the plan of the previous tick, before any state changes
            done, inflight = inflight.result(), None
            if done is not None:
                release(done, now, early)
        while pending and pending[0].available <= now + early + 1e-9:
            pub.put(pending.popleft())
        obs = obs_feed.latest(now)
        if obs is not None and obs.episode_id != phase_episode:
            # A new episode plans on its first observation and every period from there, so its
            # plan times do not depend on the clock's history (benchmark workers run many).
            phase_episode = obs.episode_id
            episode_start = float(obs.stamp)
            next_plan = now
            history.reset()
            if slot_shim is not None:
                slot_shim.reset()
        if now + 1e-9 < next_plan:
            continue
        next_plan = now + period if next_plan < 0 else max(next_plan + period, now)
        ctl = control.latest
        if ctl.method == "single":
            continue  # reason-then-act: the simulator executes the VLM's text action
        if obs is None or (ctl.active and obs.episode_id != ctl.episode_id):
            continue
        if ctl.latency != latency_spec:
            try:
                latency, latency_spec = LatencyModel.from_spec(ctl.latency), ctl.latency
            except ValueError:
                log.error("bad latency spec %r; using zero", ctl.latency)
                latency, latency_spec = LatencyModel.from_spec("zero"), ctl.latency
        got = None
        if not (ctl.method in POINT_METHODS and ctl.goal is not None):
            got = slots.read(now, since=episode_start)  # at this tick, whoever computes
        if ctl.episode_id != seed_episode:
            # Noise seeds restart per episode, so an episode's plans do not depend on what this
            # process planned before (benchmark workers reuse one planner for many episodes).
            # A `#suffix` only tells repeated runs of one episode apart: same seeds.
            seed_episode = ctl.episode_id
            seed = (
                ctl.seed
                if ctl.seed is not None
                else zlib.crc32(ctl.episode_id.split("#")[0].encode()) & 0x7FFFFFFF
            )
        seed += 1
        if ahead is not None and not ctl.obs_peer:
            inflight = ahead.submit(make_plan, now, obs, ctl, latency, got, seed)
            continue
        msg = make_plan(now, obs, ctl, latency, got, seed)
        if msg is not None:
            release(msg, now, early)


if __name__ == "__main__":
    raise SystemExit(run_component(main, NAME))
