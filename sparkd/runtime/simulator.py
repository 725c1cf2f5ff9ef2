"""The built-in simulator for API-started episodes: a bus client exactly like a real robot.

It builds the episode (scene kind and seed from the request), publishes the instruction and an
observation every tick, follows the newest `plan/traj` whose `available` time has come — but only
for `planner.traj_ttl_s`: with no fresh trajectory the robot brakes to a stop — and steps the
`World`. Per tick it publishes `metrics` (time, pose, pedestrians) which the daemon turns into the
websocket `tick` events; at the end the episode metrics with `final = 1`. In `single` mode there
is no planner: the final text of each reasoner cycle is parsed as a discrete action and executed
(the robot idles while the VLM reasons). With the slot methods (`stream`, `wta`, `meanpool`) the
robot follows the planner, and a reasoner answer whose action is "stop" ends the episode (the
VLM decides when it has arrived, as in `single`). Under the sim clock it is a lockstep component:
at tick n it first waits for the planner's and the reasoner's acks of tick n − 1 (they put what is
due at n on the bus a tick early), then acts on what is available at n; the others see its
observation of tick n at tick n + 1 (`runtime.peers`). A run is then the same under any load.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import threading
import zlib
from collections import deque
from dataclasses import replace
from typing import Any

import numpy as np

from sparkd.bus.pubsub import Subscriber
from sparkd.runtime.component import Component, run_component
from sparkd.runtime.control import POINT_METHODS
from sparkd.runtime.peers import PeerAcks
from sparkd.wire import Instruction, Metrics, Obs, PlanTraj, VlmToken

log = logging.getLogger(__name__)

VLM_METHODS = ("stream", "wta", "meanpool", "single")  # episodes the reasoner's answers can end

NAME = "simulator"
MAX_PEDS_IN_METRICS = 48


def _kind_of_seed(task: str, seed: int) -> str:
    from sparkd.sim.config import SCENE_KINDS

    rng = np.random.default_rng([zlib.crc32(task.encode()), int(seed)])
    return SCENE_KINDS[int(rng.integers(len(SCENE_KINDS)))]


def build_spec(req: dict[str, Any]) -> Any:
    """An EpisodeSpec in a scene of the requested kind; `scene.seed` picks among them."""
    from sparkd.sim.episodes import make_episode

    task, kind = str(req["task"]), str(req["scene"]["kind"])
    base = int(req["scene"]["seed"]) * 97
    spec = None
    for s in range(base, base + 400):
        if _kind_of_seed(task, s) != kind:
            continue
        try:
            spec = make_episode(task, "api", s)
        except (RuntimeError, ValueError):
            continue
        if spec.scene_kind == kind:
            break
    if spec is None:
        raise ValueError(f"no {task} episode in a {kind!r} scene near seed {req['scene']['seed']}")
    spec = replace(spec, episode_id=str(req["id"]))
    if req.get("instruction"):
        spec = replace(spec, instruction=str(req["instruction"]))
    if req.get("goal") is not None:
        spec = replace(spec, goal=(float(req["goal"][0]), float(req["goal"][1])))
    max_steps = max(1, math.ceil(float(req["max_duration_s"]) / 0.05))
    return replace(spec, max_steps=min(int(spec.max_steps), max_steps))


class Follower:
    """Trajectory following with TTL, and the staleness bookkeeping of guidance updates."""

    def __init__(self, ttl: float, *, every_plan: bool = False) -> None:
        self.ttl = ttl
        # guidance updates (DESIGN §6): each plan (PointNav: the planner is the guidance), or
        # each new slot version a plan used (the slot methods)
        self.every_plan = every_plan
        self.plan: PlanTraj | None = None
        self.traj: np.ndarray | None = None  # same object while the plan is unchanged
        self.poses: deque[tuple[float, np.ndarray]] = deque(maxlen=256)  # (obs stamp, pose)
        self.peds: deque[tuple[float, np.ndarray]] = deque(maxlen=256)
        self.last_slot: tuple[int, int] = (-1, -1)

    def anchor(self, stamp: float) -> np.ndarray | None:
        for t, pose in reversed(self.poses):
            if t <= stamp + 1e-9:
                return pose
        return None

    def disp(self, now_peds: np.ndarray, since: float) -> float:
        for t, p in self.peds:
            if t >= since - 1e-9 and p.shape == now_peds.shape and len(p):
                return float(np.mean(np.linalg.norm(now_peds - p, axis=1)))
        return 0.0


class Inbox:
    """Plans and reasoner tokens as they arrive (on zenoh's thread), taken by the tick loop once
    due: under the sim clock only what is available by the tick's time (senders put outputs on
    the bus up to a tick early), in arrival order."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._plans: deque[PlanTraj] = deque()  # emptied every tick up to what is due
        self._tokens: deque[VlmToken] = deque()

    def put_plan(self, msg: PlanTraj) -> None:
        with self._lock:
            self._plans.append(msg)

    def put_token(self, msg: VlmToken) -> None:
        with self._lock:
            self._tokens.append(msg)

    def newest_plan(self, now: float, since: float, sim: bool) -> PlanTraj | None:
        """The newest plan available at `now` made from an observation stamped at or after
        `since` (the episode's start: not a plan for the episode before); older ones are
        dropped. Sim clock: only plans made before this tick (one made in it may or may not
        have arrived yet: it is used at the next)."""
        with self._lock:
            best = None
            while self._plans:
                p = self._plans[0]
                if sim and (p.available > now + 1e-9 or p.stamp > now - 1e-9):
                    break
                self._plans.popleft()
                if p.obs_stamp >= since - 1e-9:
                    best = p
            return best

    def take_tokens(self, now: float, sim: bool) -> list[VlmToken]:
        """The tokens due at `now`, in order. Sim clock: those available before `now` (one
        available exactly at `now` may have been computed in this very tick: next tick)."""
        with self._lock:
            out = []
            while self._tokens and (not sim or self._tokens[0].available < now - 1e-9):
                out.append(self._tokens.popleft())
            return out


def main(comp: Component) -> None:
    from sparkd.bench.metrics import episode_metrics
    from sparkd.sim.world import World

    req = json.loads(comp.args.extra.episode_json)
    spec = build_spec(req)
    world = World(spec)
    dt = comp.args.dt if comp.sim is not None else float(world.dt)
    method = str(req["method"])
    ttl = float(comp.cfg.get("planner", {}).get("traj_ttl_s", 0.5))
    keys = comp.keys
    pub_obs = comp.publisher(keys.obs)
    pub_instr = comp.publisher(keys.instruction, realtime=False)
    pub_metrics = comp.publisher(keys.metrics, realtime=False)
    # Lockstep peers under the sim clock: the planner and the reasoner publish what becomes due
    # at tick n during tick n − 1 (a tick early); once their acks of n − 1 are here, so is that.
    peers = PeerAcks(comp, ("planner", "reasoner")) if comp.sim is not None else None
    inbox = Inbox()
    comp.closing(
        Subscriber(  # direct: stored before the sender's later ack is handled
            comp.session,
            keys.plan_traj,
            callback=inbox.put_plan,
            counters=comp.counters,
            msg_type=PlanTraj,
            direct=True,
        )
    )
    if method in VLM_METHODS:
        comp.closing(
            Subscriber(
                comp.session,
                keys.vlm_token,
                callback=inbox.put_token,
                counters=comp.counters,
                msg_type=VlmToken,
                direct=True,
            )
        )
    actions: deque[str] = deque(maxlen=4)
    text: list[str] = []
    vlm_stop = False  # a slot method's reasoner answered "stop"
    plan: PlanTraj | None = None  # the newest plan whose `available` time has come
    comp.extra_values = lambda: {
        "models_loaded": 1.0,
        "barrier_timeouts": float(peers.timeouts if peers is not None else 0),
    }
    follow = Follower(ttl, every_plan=method in POINT_METHODS)
    instruction = spec.instruction or (
        f"Go to the point {spec.goal[0]:.1f}, {spec.goal[1]:.1f}."
        if spec.task == "pointnav"
        else ""
    )
    t0: float | None = None
    frame = 0
    last_instr = -1e18
    for now in comp.ticks(dt):
        if t0 is None:
            t0 = now
        t = now - t0
        if now - last_instr >= 1.0:  # republished: late joiners (a restarted reasoner) get it
            pub_instr.put(Instruction(stamp=now, episode_id=spec.episode_id, text=instruction))
            last_instr = now
        # -- what the others made available by now ------------------------------------------
        if peers is not None and comp.sim is not None and frame > 0:
            tick = comp.sim.last_tick
            if tick is not None:
                for peer in ("planner", "reasoner"):
                    peers.wait(peer, tick.tick - 1)
        sim = comp.sim is not None
        plan = inbox.newest_plan(now, t0, sim) or plan
        for tok in inbox.take_tokens(now, sim):
            text.append(tok.text)
            if tok.final:
                answer = " ".join(text)
                text.clear()
                if method == "single":
                    actions.append(answer)
                elif says_stop(answer):
                    vlm_stop = True
        # -- act ----------------------------------------------------------------------------
        if vlm_stop and not world.done:
            world.stop()  # the VLM's "stop" ends a slot method's episode too
        if world.time <= t + 1e-9 and frame > 0 and not world.done:
            if method == "single":
                act_single(world, actions, dt)
            else:
                follow_plan(world, follow, plan, now, dt)
        # -- observe ------------------------------------------------------------------------
        if frame == 0 or world.time <= t + dt + 1e-9:
            o = world.observe()
            pub_obs.put(obs_message(o, spec.episode_id, frame, now))
            follow.poses.append((now, np.asarray(o.pose, np.float64).copy()))
        peds = world.pedestrian_states()[:, :2]
        follow.peds.append((now, peds.copy()))
        values: dict[str, float] = {"tick": float(frame), "time": t, "world_time": world.time}
        pose = world.pose
        values.update(x=float(pose[0]), y=float(pose[1]), yaw=float(pose[2]))
        values["dist_to_goal"] = world.distance_to_goal()
        for i, (px, py) in enumerate(peds[:MAX_PEDS_IN_METRICS]):
            values[f"ped.{i}.x"], values[f"ped.{i}.y"] = float(px), float(py)
        pub_metrics.put(Metrics(stamp=now, episode_id=spec.episode_id, values=values))
        frame += 1  # noqa: SIM113 (the loop is over clock ticks, not a sequence)
        ended = world.done or t >= float(req["max_duration_s"]) - 1e-9 or comp.stop.is_set()
        if ended:
            # Published inside the tick, before its ack: the driver sees the end first.
            _publish_final(comp, world, spec, pub_metrics, frame, episode_metrics)
            break
    else:
        _publish_final(comp, world, spec, pub_metrics, frame, episode_metrics)


def _publish_final(
    comp: Component, world: Any, spec: Any, pub: Any, frame: int, episode_metrics: Any
) -> None:
    timed_out = not world.done
    if not world.done:
        world.stop()
    final = {
        k: float(v) for k, v in episode_metrics(world.trace()).items() if math.isfinite(float(v))
    }
    final.update(final=1.0, ticks=float(frame), time=float(world.time))
    final.update(stopped=float(comp.stop.is_set()), max_duration=float(timed_out))
    pub.put(Metrics(stamp=comp.clock.now(), episode_id=spec.episode_id, values=final))
    log.info("episode %s ended: %s", spec.episode_id, final)


def obs_message(o: Any, episode_id: str, frame: int, stamp: float) -> Obs:
    """The wire observation of a `World.observe()` result, stamped with clock time `stamp`."""
    return Obs(
        stamp=stamp,
        episode_id=episode_id,
        frame=frame,
        rgb=np.ascontiguousarray(o.rgb, np.uint8),
        depth=np.ascontiguousarray(np.clip(o.depth, 0.0, 60000.0), np.float16),
        pose=np.asarray(o.pose, np.float64),
    )


def says_stop(text: str) -> bool:
    """Whether a reasoner answer's action is "stop" (an answer without a parsable action: no)."""
    from sparkd.sim.world import ActionParseError, parse_action

    try:
        return parse_action(text).kind == "stop"
    except ActionParseError:
        return False


def act_single(world: Any, actions: deque[str], dt: float) -> None:
    """`single`: execute the next parsed text action (over as many ticks as it takes) or idle."""
    from sparkd.sim.world import ActionParseError, parse_action

    if actions:
        try:
            world.step_action(parse_action(actions.popleft()))
            return
        except ActionParseError as e:
            log.info("no action in reasoner output: %s", e)
    world.step(None, dt)  # idle while the VLM reasons


def follow_plan(
    world: Any, f: Follower, plan: PlanTraj | None, now: float, dt: float, *, record: bool = True
) -> bool:
    """Step the world along the newest plan available at `now` (or brake once it is stale).

    Returns True when `plan` was new and applied. `record=False` leaves the staleness
    bookkeeping (`world.record_update`) to the caller.
    """
    if (
        plan is not None
        and plan.available <= now + 1e-9
        and (f.plan is None or plan.seq != f.plan.seq)
    ):
        f.plan = plan
        f.traj = np.asarray(plan.traj, np.float64).copy()
        new_slot = (plan.slot_cycle, plan.slot_k) != f.last_slot and plan.slot_k >= 0
        if record and (f.every_plan or new_slot):
            f.last_slot = (plan.slot_cycle, plan.slot_k)
            lat = max(0.0, plan.available - plan.obs_stamp) + max(0.0, plan.slot_age)
            disp = f.disp(world.pedestrian_states()[:, :2], now - lat)
            # rounded to µs / µm like the benchmark's: the same whatever clock time the episode
            # started at (differences of large clock values carry float noise)
            world.record_update(round(lat, 6), round(disp, 6))
        world.step(f.traj, dt, anchor=f.anchor(plan.obs_stamp))
        return True
    fresh = f.plan is not None and now - f.plan.available <= f.ttl + 1e-9
    world.step(f.traj if fresh else None, dt)
    return False


def _args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--episode-json", required=True)


if __name__ == "__main__":
    raise SystemExit(run_component(main, NAME, add_args=_args))
