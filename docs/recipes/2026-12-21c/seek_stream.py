"""python docs/recipes/2026-12-21c/seek_stream.py N OFFSET OUT [BRIDGE [SPLIT]]

VLN `stream` whose reasoner answer comes from a perception front-end instead of the VLM's own
decoding: the block detector of 2026-12-21b (`docs/results/candidates_2026-12-21b/mask_detector`)
with evidence over frames, the frontier search with the instruction's stated direction and the
own-map route to the target estimate (all of `evidence_seek.run` / `mask_seek.py`, run on every
planner frame, 10 Hz, with the same constants), no privileged state but the query (the target's
colour and name, which the instruction states).

Every reasoner cycle (the 8 newest frames, 0.15 s prefill + 0.03 s per token as in `run_vln`;
cycles back to back as the reasoner process runs them: the next starts once the answer's last
token is out and at least 0.5 s after this one started) turns that state into an answer of the VLM's grammar (`ReasoningLabels`): `head` =
the direction of the front-end's waypoint (its "stop" once it would stop), `target visible` from
the detector (> 0.5, the side of its target blocks), the nearest person-high obstacle column of
the robot's own depth, the distance to the target estimate, the action. That answer is
teacher-forced through the shipped VLM (`VlmReasoner.generate(..., say=answer)`; the committed
results were made with this recipe's own copy of the same loop, checked equal state for state), so the bridge gets the hidden states the VLM streams when
it says it, token by token, and the flow planner is steered by the slots alone (no point goal).
The episode ends once a "stop" answer's last token is out. BRIDGE: the bridge checkpoint
(default: bridge A, `docs/results/candidates_2026-12-18g/bridge`, trained on label answers).
A diagnostic toward a perception-grounded reasoner, not a shipped method.
"""

import importlib.util
import json
import math
import sys
import time
from collections import deque
from pathlib import Path

import numpy as np
import torch

from sparkd.models.bridge import LatentBridge
from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.planner import FlowPlanner, SlotGoal
from sparkd.models.reasoning import ReasoningLabels
from sparkd.models.vlm import VlmReasoner
from sparkd.runtime.simulator import says_stop
from sparkd.sim.episodes import make_episodes
from sparkd.sim.instructions import stated_direction
from sparkd.sim.world import World
from sparkd.train.evaluate import PLAN_EVERY, _result, episode_line


def _module(name: str, path: str):  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
    spec.loader.exec_module(mod)  # type: ignore[union-attr]
    return mod


ms = _module("mask_seek", "docs/recipes/2026-12-21b/mask_seek.py")
es, md = ms.es, ms.md
DETECTOR = "docs/results/candidates_2026-12-21b/mask_detector/model.safetensors"
BRIDGE_A = "docs/results/candidates_2026-12-18g/bridge"
CYCLE_S, PREFILL_S, TOKEN_S = 0.5, 0.15, 0.03


class Seeker:
    """`evidence_seek.run`'s decisions as a per-frame step: `wp` (world xy) and `stop`."""

    def __init__(self, spec, world, det) -> None:  # type: ignore[no-untyped-def]
        c, n = spec.target_object.split()
        self.query = (torch.tensor([es.pd.COLORS.index(c)]), torch.tensor([es.pd.NAMES.index(n)]))
        sim = world.settings.sim
        self.det = det
        self.ex = es.vx.Explorer(float(sim.fov_deg))
        self.ex.reset(world.pose[:2])
        self.ev = es.TargetEvidence(world.pose[:2], float(sim.fov_deg), sim.image_width)
        self.ev.last = (0.0, np.zeros((md.GRID, md.GRID)))
        d = stated_direction(spec.instruction or "")
        self.head = float(world.pose[2]) + es.STATED_RAD[d] if d is not None else None
        self.est = self.route = self.arrived = None
        self.last_sure = -math.inf
        self.sure_hist: deque[bool] = deque(maxlen=1)
        self.wp = np.asarray(world.pose[:2], np.float64)
        self.stop = False

    def step(self, world, obs) -> None:  # type: ignore[no-untyped-def]
        if self.stop:
            return
        ev = self.ev
        depth = np.asarray(obs.depth, np.float32)
        self.ex.map.update(depth, world.pose, world.time)
        sure = ms.perceive_blocks(self.det, obs.rgb, depth, self.query, ev, world.pose)
        if sure:
            self.last_sure = world.time
        xy, score = ev.best()
        est = self.est
        if est is not None and ev.at(est) >= es.GO and (
            float(np.hypot(*(xy - est))) <= es.MOVE_M or score < ev.at(est) + es.MOVE_GAIN
        ):
            xy, score = est, ev.at(est)  # keep the estimate
        if score >= es.GO:
            if self.route is None:
                self.route = EgoMap(EgoMapConfig())
                self.route.reset(world.pose[:2], xy)
            elif float(np.hypot(*(xy - est))) > 1e-6:
                self.route._goal, self.route._route = np.asarray(xy, np.float64), None
            self.est = est = xy
        elif self.route is not None:
            self.est = est = self.route = self.arrived = None
        if self.route is not None:
            self.route.update(depth, world.pose, world.time)
            if float(np.hypot(*(world.pose[:2] - est))) < es.ARRIVE_M:
                self.arrived = world.time if self.arrived is None else self.arrived
                if world.time - self.last_sure <= es.RECENT_S:
                    self.stop = True
                    return
                ev.refute(est)
                self.est = est = self.route = self.arrived = None
            else:
                self.arrived = None
        if self.route is None:
            wp = self.ex.waypoint(world.pose, self.head)
        elif float(np.hypot(*(world.pose[:2] - est))) < es.DIRECT_M:
            wp = est
        else:
            wp = self.route.waypoint(world.pose)
        self.wp = np.asarray(wp, np.float64)

    def answer(self, world, target_label: str) -> str:  # type: ignore[no-untyped-def]
        pose = world.pose
        v = self.wp - pose[:2]
        bearing = math.atan2(v[1], v[0]) - float(pose[2])
        bearing = (bearing + math.pi) % (2 * math.pi) - math.pi
        p_vis, prob = self.ev.last
        target_bearing = None
        if p_vis > 0.5 and (prob > 0.5).any():
            cols = np.nonzero((prob > 0.5).any(axis=0))[0]
            u = (md.GRID / 2 - (cols.mean() + 0.5)) / (md.GRID / 2)  # tan(angle) at 90° fov
            target_bearing = math.atan(u)
        m = self.ex.map
        person_b = person_d = None
        if len(m.people_xy):
            d = np.hypot(*(m.people_xy - pose[:2]).T)
            j = int(np.argmin(d))
            w = len(m.column_depth)
            person_b = math.atan((w / 2 - (m.people_cols[j] + 0.5)) / (w / 2))
            person_d = float(d[j])
        w = len(m.column_depth)
        centre = m.column_depth[w // 2 - w // 8 : w // 2 + w // 8] if w else np.array([np.inf])
        free = float(min(np.min(centre) - 0.3, 1.0)) if np.isfinite(np.min(centre)) else 1.0
        goal = float(np.hypot(*(self.est - pose[:2]))) if self.est is not None else 10.0
        return ReasoningLabels(
            path_bearing=bearing, at_goal=self.stop, target=target_label,
            target_bearing=target_bearing, person_bearing=person_b, person_dist=person_d,
            goal_dist=goal, free_m=max(free, 0.0),
        ).answer()  # fmt: skip


if __name__ == "__main__":
    torch.set_num_threads(1)
    n, off, out = int(sys.argv[1]), int(sys.argv[2]), Path(sys.argv[3])
    bridge_path = sys.argv[4] if len(sys.argv) > 4 and sys.argv[4] else BRIDGE_A
    split = sys.argv[5] if len(sys.argv) > 5 else "val"
    det = md.load_mask_detector(DETECTOR)
    reasoner = VlmReasoner.load()
    planner = FlowPlanner.load()
    bridge = LatentBridge.load(bridge_path)
    rows: dict[str, list] = {}
    t0 = time.monotonic()
    for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
        world = World(spec)
        seeker = Seeker(spec, world, det)
        label = spec.target_object  # what the instruction names (the VLM's `target` clause)
        frames: list[np.ndarray] = []
        hidden: list[np.ndarray] = []
        slots = traj = None
        cycle_t, t, tick, stop_at, next_start = -1e9, 0.0, 0, math.inf, 0.0
        while not world.done:
            if t >= stop_at - 1e-9:
                world.stop()
                break
            obs = None
            if tick % PLAN_EVERY == 0:
                obs = world.observe()
                seeker.step(world, obs)
            if t >= next_start - 1e-9:  # cycles back to back, as the reasoner process runs them
                obs = obs or world.observe()
                frames = [*frames, obs.rgb][-reasoner.cfg.n_frames :]
                text = seeker.answer(world, label)
                steps = reasoner.generate(np.stack(frames), spec.instruction, say=text)
                hidden = [st.hidden for st in steps]
                cycle_t = t
                end = t + PREFILL_S + TOKEN_S * (len(hidden) - 1)  # the last token is out
                next_start = max(t + CYCLE_S, end)
                if says_stop(text):
                    stop_at = end
            if tick % PLAN_EVERY == 0:
                k = int((t - cycle_t - PREFILL_S) / TOKEN_S) + 1
                if k >= 1:
                    slots = bridge(np.stack(hidden[: min(k, len(hidden))]))
                if slots is not None:
                    traj = planner.plan(obs.rgb, obs.depth, SlotGoal(slots), seed=tick).traj
            world.step(traj)
            tick += 1
            t += world.dt
        r = _result(world)
        rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 2), r.end_reason]
        print(episode_line(off + i, r), f"({time.monotonic() - t0:.0f} s)", flush=True)
        out.write_text(json.dumps(dict(mode="seek_stream", bridge=bridge_path, det=DETECTOR, split=split,
                                       eval_s=round(time.monotonic() - t0, 1), rows=rows)))  # fmt: skip
    s = np.array([v[0] for v in rows.values()], float)
    print(f"seek_stream: SR {100 * s.mean():.1f} over {len(s)}")
