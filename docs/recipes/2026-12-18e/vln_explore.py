"""python docs/recipes/2026-12-18e/vln_explore.py MODE N OFFSET OUT [SPLIT]

VLN in process with the shipped VLM, bridge and planner (0.15 s prefill + 0.03 s/token, idealized
otherwise, as `sparkd.train.evaluate.run_vln`), under one of two modes:

* `stream`: the shipped behaviour, `run_vln` itself (every "stop" ends the episode);
* `explore`: `stream` while the VLM's latest answer says the target is visible; while it says
  "not visible", the planner gets a point goal instead of the slots: a waypoint on the way to the
  frontier of the robot's own map (`EgoMap`, from its own depth and pose; no privileged map, and
  the map is not told where the goal is) that is nearest along the map and closest to the VLM's
  "head ..." direction. A "stop" ends the episode only when an answer of the last 3 s said the
  target is visible (the VLM otherwise stops while saying it does not see the target);
* `explore_oracle`: `explore` with a privileged stop (a diagnostic bound, not a method): a "stop"
  ends the episode only if the robot is then within the success radius of the goal in a straight
  line, as `docs/recipes/2026-12-18d/vln_depth_stop.py oracle` does for `stream`.

A diagnostic for the question "is it search that VLN lacks?": the 2026-12-18e log of 20 episodes
(seeds 6000..6019) had the target never in view in 15 of them. Not a shipped method.

Writes OUT (JSON rows: success, collision, NE, end reason, seconds in explore mode, frontiers).
"""

import json
import math
import re
import sys
import time
from pathlib import Path

import numpy as np
import torch
from scipy import ndimage

from sparkd.models.bridge import LatentBridge
from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.planner import FlowPlanner, PointGoal, SlotGoal
from sparkd.models.vlm import VlmReasoner
from sparkd.runtime.simulator import says_stop
from sparkd.sim.episodes import make_episodes
from sparkd.sim.geodesic import geodesic_field
from sparkd.sim.robot import world_to_robot
from sparkd.sim.world import World
from sparkd.train.evaluate import PLAN_EVERY, _result, episode_line, run_vln

HEAD_RAD = {"sharp left": math.pi / 2, "left": math.pi / 4, "ahead": 0.0, "right": -math.pi / 4,
            "sharp right": -math.pi / 2, "back": math.pi}  # fmt: skip
HEAD_RE = re.compile(r"^head (sharp left|sharp right|left|right|ahead|back|stop)\b")
VISIBLE_MEMORY_S = 3.0  # a stop needs a "visible" answer this recent
HEAD_WEIGHT_M = 0.5  # frontier cost: metres of route per radian off the VLM's heading
REPICK_EVERY = 30  # plans (3 s); sooner when the frontier is reached or explored
MIN_CLUSTER = 3  # frontier cells
MIN_DIST_M = 1.0  # frontiers nearer than this along the map are not picked
GOAL_MIN_M = 3.0  # the planner's point goal is put at least this far, along the waypoint's
# direction (it slows down for a near goal, and a frontier is a place to pass, not to stop at)


def visible(text: str) -> bool:
    return " visible" in text and " not visible" not in text


class Explorer:
    """Frontier goals on the robot's own map; the map knows nothing of the episode's goal."""

    def __init__(self, fov_deg: float) -> None:
        self.map = EgoMap(EgoMapConfig(fov_deg=fov_deg, margin_m=16.0))
        self.frontier: np.ndarray | None = None
        self.since = 0
        self.picks = 0

    def reset(self, xy: np.ndarray) -> None:
        self.map.reset(xy, xy)
        self.frontier, self.since = None, 0

    def waypoint(self, pose: np.ndarray, head_world: float | None) -> np.ndarray | None:
        xy = np.asarray(pose[:2], np.float64)
        self.since += 1
        if (self.frontier is None or self.since >= REPICK_EVERY
                or float(np.hypot(*(self.frontier - xy))) < 1.5 or self._explored()):  # fmt: skip
            new = self._pick(xy, head_world)
            self.since = 0
            if new is None:  # nothing left to explore nearby: turn to look behind
                self.frontier = None
                return xy + GOAL_MIN_M * np.array(
                    [math.cos(pose[2] + 2.0), math.sin(pose[2] + 2.0)]
                )
            if self.frontier is None or float(np.hypot(*(new - self.frontier))) > 0.5:
                self.map._goal = new  # the route's goal: this frontier
                self.map._route = None
                self.picks += 1
            self.frontier = new
        wp = self.map.waypoint(pose)
        v = wp - xy
        d = float(np.hypot(*v))
        return xy + v / d * max(d, GOAL_MIN_M) if d > 1e-6 else wp

    def _explored(self) -> bool:
        """True when no unknown cell is left within 0.5 m of the current frontier."""
        assert self.frontier is not None
        m = self.map
        r, c, ok = m._cells(self.frontier[None])
        if not ok[0]:
            return True
        k = 5
        win = np.s_[max(r[0] - k, 0) : r[0] + k + 1, max(c[0] - k, 0) : c[0] + k + 1]
        return not bool(((m._kept[win] == 0) & (m._fading[win] == 0)).any())

    def _pick(self, xy: np.ndarray, head_world: float | None) -> np.ndarray | None:
        m = self.map
        occ = m.occupancy
        known_free = (m._kept < 0) & ~occ
        unknown = (m._kept == 0) & (m._fading == 0)
        front = known_free & ndimage.binary_dilation(unknown)
        lab, n = ndimage.label(front, structure=np.ones((3, 3)))
        if n == 0:
            return None
        free = m._free(xy, m.cfg.inflate_m, occ)
        field = geodesic_field(free, m._origin, m.cfg.resolution, xy)
        best, best_cost = None, math.inf
        sizes = ndimage.sum(front, lab, np.arange(1, n + 1))
        for k in np.nonzero(sizes >= MIN_CLUSTER)[0]:
            cells = lab == k + 1
            d = np.where(cells, field, np.inf)
            i = int(np.argmin(d))
            dist = float(d.flat[i])
            if not np.isfinite(dist) or dist < MIN_DIST_M:
                continue
            r, c = np.unravel_index(i, d.shape)
            p = m._origin + (np.array([c, r]) + 0.5) * m.cfg.resolution
            cost = dist
            if head_world is not None:
                b = math.atan2(p[1] - xy[1], p[0] - xy[0]) - head_world
                cost += HEAD_WEIGHT_M * abs((b + math.pi) % (2 * math.pi) - math.pi)
            if cost < best_cost:
                best, best_cost = p, cost
        return best


def run_explore(
    spec, reasoner, bridge, planner, *, oracle=False, cycle_s=0.5, prefill_s=0.15, token_s=0.03
):  # type: ignore[no-untyped-def]
    world = World(spec)
    ex = Explorer(float(world.settings.sim.fov_deg))
    ex.reset(world.pose[:2])
    frames: list[np.ndarray] = []
    hidden: list[np.ndarray] = []
    slots = traj = None
    cycle_t, t, tick = -1e9, 0.0, 0
    pending: list[tuple[float, str, float]] = []  # (available at, answer, yaw at the cycle)
    explore, head_world, last_visible = False, None, -math.inf
    stop_at = math.inf
    explore_s = 0.0
    while not world.done:
        if t >= stop_at - 1e-9:
            world.stop()
            break
        if t - cycle_t >= cycle_s - 1e-9:
            obs = world.observe()
            frames = ([*frames, obs.rgb])[-reasoner.cfg.n_frames :]
            steps = list(reasoner.generate(np.stack(frames), spec.instruction))
            hidden = [s.hidden for s in steps]
            cycle_t = t
            text = " ".join(s.text for s in steps)
            pending.append((t + prefill_s + token_s * (len(steps) - 1), text, float(world.pose[2])))
        while pending and pending[0][0] <= t + 1e-9:  # answers whose last token has arrived
            _, text, yaw = pending.pop(0)
            vis = visible(text)
            if vis:
                last_visible = t
            explore = not vis
            h = HEAD_RE.match(text)
            head_world = yaw + HEAD_RAD[h.group(1)] if h and h.group(1) in HEAD_RAD else None
            if says_stop(text):
                near = world.distance_to_goal() <= float(spec.success_radius)
                if near if oracle else t - last_visible <= VISIBLE_MEMORY_S:
                    stop_at = t
        if tick % PLAN_EVERY == 0:
            obs = world.observe()
            ex.map.update(np.asarray(obs.depth, np.float32), world.pose, world.time)
            k = int((t - cycle_t - prefill_s) / token_s) + 1
            if k >= 1:
                slots = bridge(np.stack(hidden[: min(k, len(hidden))]))
            wp = ex.waypoint(world.pose, head_world) if explore else None
            if wp is not None:
                g = world_to_robot(world.pose, wp)
                traj = planner.plan(obs.rgb, obs.depth, PointGoal(g), seed=tick).traj
                explore_s += PLAN_EVERY * world.dt
            elif slots is not None:
                traj = planner.plan(obs.rgb, obs.depth, SlotGoal(slots), seed=tick).traj
        world.step(traj)
        tick += 1
        t += world.dt
    return _result(world), explore_s, ex.picks


if __name__ == "__main__":
    torch.set_num_threads(1)
    mode, n, off, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    split = sys.argv[5] if len(sys.argv) > 5 else "val"
    if mode not in ("stream", "explore", "explore_oracle"):
        raise SystemExit(f"MODE must be stream, explore or explore_oracle, got {mode!r}")
    reasoner, bridge, planner = VlmReasoner.load(), LatentBridge.load(), FlowPlanner.load()
    rows, t0 = {}, time.monotonic()
    for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
        if mode == "stream":
            (r, _), ex_s, picks = run_vln(spec, reasoner, bridge, planner), 0.0, 0
        else:
            r, ex_s, picks = run_explore(spec, reasoner, bridge, planner, oracle=mode != "explore")
        rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 3), r.end_reason,
                              round(ex_s, 1), picks]  # fmt: skip
        print(episode_line(off + i, r), "explore_s", round(ex_s, 1), "frontiers", picks, flush=True)
        cols = ["success", "collision", "NE (m)", "end_reason", "explore_s", "frontiers"]
        meta = dict(mode=mode, split=split, eval_s=round(time.monotonic() - t0, 1), columns=cols)
        Path(out).write_text(json.dumps(dict(**meta, rows=rows), indent=1))
