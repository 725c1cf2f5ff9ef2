"""An external simulator driving a sparkd daemon in lockstep: a point robot in an empty room.

This is how Isaac Sim, Habitat or a real-robot log replayer plugs into sparkd (docs/benchmark.md):

1. `PUT /v1/clock {"mode": "sim", "dt": DT}` — the daemon's components now take time from the
   lockstep sim clock the simulator drives.
2. publish the `Instruction` on `sparkd/{robot}/instruction` (VLN) once per episode;
3. every tick: publish an `Obs` (RGB-D + pose, stamped with sim time) on `sparkd/{robot}/obs`,
   `POST /v1/clock/advance {"ticks": 1}` (returns once every component acked the tick), then
   follow the newest `PlanTraj` on `sparkd/{robot}/plan/traj` whose `available` stamp has passed;
4. at the end `PUT /v1/clock {"mode": "wall"}` hands the clock back.

The world here is trivial on purpose (flat RGB, constant depth, no walls, no pedestrians): the
point robot integrates the plan's first waypoint. Only `sparkd_client`, zenoh, httpx and numpy are
used, so it runs on a machine without the sparkd daemon package (or torch) installed.

    sparkd serve &                       # daemon on 127.0.0.1:8600, zenoh on tcp/127.0.0.1:7447
    python clients/examples/external_sim.py --instruction "Walk to the red chair." --seconds 10
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import sys
import threading
from dataclasses import dataclass, field

import httpx
import numpy as np
import zenoh
from sparkd_client.wire import Instruction, KeySpace, Obs, PlanTraj, WireError, decode, encode

log = logging.getLogger("external_sim")

WAYPOINT_DT = 0.25  # s between the planner's waypoints (DESIGN §5)
MAX_SPEED = 1.0  # m/s


@dataclass
class PointRobot:
    """x, y, yaw in the world frame; moves toward the plan's first waypoint at ≤ MAX_SPEED."""

    pose: np.ndarray = field(default_factory=lambda: np.zeros(3))  # (3,) x, y, yaw

    def step(self, traj: np.ndarray | None, dt: float) -> None:
        if traj is None or len(traj) == 0:
            return  # no plan yet, or the planner said stop: stand still
        fwd, left = float(traj[0, 0]), float(traj[0, 1])  # robot frame: x forward, y left
        v = np.array([fwd, left]) / WAYPOINT_DT  # (2,) m/s
        speed = float(np.linalg.norm(v))
        if speed > MAX_SPEED:
            v *= MAX_SPEED / speed
        c, s = math.cos(self.pose[2]), math.sin(self.pose[2])
        self.pose[0] += dt * (c * v[0] - s * v[1])
        self.pose[1] += dt * (s * v[0] + c * v[1])
        if speed > 1e-6:  # turn toward the waypoint, reaching its bearing by its time stamp
            yaw = self.pose[2] + math.atan2(left, fwd) * min(1.0, dt / WAYPOINT_DT)
            self.pose[2] = math.atan2(math.sin(yaw), math.cos(yaw))


class LatestPlan:
    """Latest-value holder fed by a zenoh callback; bad payloads are counted, never raised."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._plans: list[PlanTraj] = []
        self.bad = 0

    def on_sample(self, sample: zenoh.Sample) -> None:
        try:
            msg = decode(sample.payload.to_bytes())
        except WireError:
            with self._lock:
                self.bad += 1
            return
        if isinstance(msg, PlanTraj):
            with self._lock:
                self._plans = [*self._plans[-7:], msg]  # bounded: the last few plans only

    def usable(self, now: float) -> PlanTraj | None:
        """Newest plan whose `available` stamp has passed (DESIGN §3 delivery rule)."""
        with self._lock:
            ready = [p for p in self._plans if p.available <= now + 1e-9]
        return max(ready, key=lambda p: p.available) if ready else None


def open_session(endpoint: str) -> zenoh.Session:
    cfg = zenoh.Config()
    cfg.insert_json5("mode", json.dumps("client"))
    cfg.insert_json5("connect/endpoints", json.dumps([endpoint]))
    cfg.insert_json5("scouting/multicast/enabled", "false")
    return zenoh.open(cfg)


def render(size: int) -> tuple[np.ndarray, np.ndarray]:
    """The trivial world's view: grey floor and wall, everything 4 m away."""
    rgb = np.full((size, size, 3), 128, dtype=np.uint8)  # (H, W, 3)
    rgb[size // 2 :] = (90, 80, 70)  # floor
    depth = np.full((size, size), 4.0, dtype=np.float16)  # (H, W) m
    return rgb, depth


def run(args: argparse.Namespace) -> int:
    keys = KeySpace(prefix=args.prefix, robot=args.robot)
    headers = {"Authorization": f"Bearer {args.token}"} if args.token else {}
    robot = PointRobot(np.array([0.0, 0.0, 0.0]))
    plans = LatestPlan()
    ticks = max(1, round(args.seconds / args.dt))
    with httpx.Client(base_url=args.url, headers=headers, timeout=60.0) as http:
        http.put("/v1/clock", json={"mode": "sim", "dt": args.dt}).raise_for_status()
        session = open_session(args.zenoh)
        try:
            obs_pub = session.declare_publisher(keys.obs)
            sub = session.declare_subscriber(keys.plan_traj, plans.on_sample)
            now = float(http.get("/v1/clock").json()["now"])
            if args.instruction:
                session.put(
                    keys.instruction,
                    encode(
                        Instruction(
                            seq=0, stamp=now, episode_id=args.episode, text=args.instruction
                        )
                    ),
                )
            for frame in range(ticks):
                rgb, depth = render(args.size)
                obs = Obs(
                    seq=frame,
                    stamp=now,
                    episode_id=args.episode,
                    frame=frame,
                    rgb=rgb,
                    depth=depth,
                    pose=robot.pose.copy(),
                )
                obs_pub.put(encode(obs))
                reply = http.post("/v1/clock/advance", json={"ticks": 1})
                reply.raise_for_status()
                now = float(reply.json()["now"])
                plan = plans.usable(now)
                robot.step(None if plan is None else np.asarray(plan.traj), args.dt)
                if frame % max(1, round(1.0 / args.dt)) == 0:
                    log.info(
                        "t=%.2f pose=%s plan=%s",
                        now,
                        np.round(robot.pose, 2),
                        None if plan is None else plan.seq,
                    )
            sub.undeclare()
            obs_pub.undeclare()
        finally:
            session.close()
            http.put("/v1/clock", json={"mode": "wall", "dt": args.dt})
    print(
        json.dumps(
            {
                "ticks": ticks,
                "sim_time": now,
                "pose": robot.pose.round(3).tolist(),
                "bad_plans": plans.bad,
            }
        )
    )
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--url", default="http://127.0.0.1:8600", help="daemon control plane")
    p.add_argument("--zenoh", default="tcp/127.0.0.1:7447", help="daemon's zenoh endpoint")
    p.add_argument("--token", default=None, help="bearer token (SPARKD_TOKEN) if not loopback")
    p.add_argument("--prefix", default="sparkd")
    p.add_argument("--robot", default="robot0")
    p.add_argument("--episode", default="external-0", help="episode id stamped on messages")
    p.add_argument("--instruction", default="Walk towards the desk. Stop next to the desk.")
    p.add_argument("--seconds", type=float, default=10.0, help="sim seconds to run")
    p.add_argument("--dt", type=float, default=0.05, help="sim clock tick (s)")
    p.add_argument("--size", type=int, default=96, help="rendered image side (px)")
    args = p.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    try:
        return run(args)
    except httpx.HTTPError as exc:
        print(f"external_sim: daemon at {args.url} failed: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
