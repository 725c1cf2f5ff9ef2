"""python docs/recipes/2026-12-21b/evidence_seek.py N OFFSET OUT [SPLIT [STOP_RULE]]

2026-12-21's `pixel_seek_detect.py` (frontier search with the instruction's stated direction,
approach, stop) with **evidence over frames** instead of per-frame thresholds. The pixel detector
(`docs/results/candidates_2026-12-21/pixel_detector`) gives, per frame, a probability that each
of its 8 column bins shows the queried target. Each bin's probability is placed on a world grid
(0.25 m, from the robot's own pose) at the surface its depth shows (the median depth of the
bin's middle rows; at 5 m when the depth is clipped) as a log-odds update against a prior of
PRIOR, so that a cell viewed again without the target loses what a flicker gave it (only within
NEG_MAX_M, where a target would show enough pixels). The target estimate is the best cell once
its log-odds pass GO; the robot takes its own-map route there (the estimate itself as the point
goal within DIRECT_M); within ARRIVE_M it stops if the detector was sure (> STOP_P) in the last
RECENT_S, else the cells within REFUTE_M of the estimate are refuted for the rest of the episode
(no positive evidence there again) and the search goes on. All constants fixed before the first run. No privileged state but the
query (the target's colour and name, `target_object`, which a VLM reads from the instruction).
A diagnostic toward the reasoner's perception, not a shipped method.
"""

import importlib.util
import json
import math
from collections import deque
import sys
import time
from pathlib import Path

import numpy as np
import torch
from scipy import ndimage

from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.planner import FlowPlanner, PointGoal
from sparkd.sim.episodes import make_episodes
from sparkd.sim.instructions import stated_direction
from sparkd.sim.robot import world_to_robot
from sparkd.sim.world import World
from sparkd.train.evaluate import PLAN_EVERY, _result, episode_line


def _module(name: str, path: str):  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
    spec.loader.exec_module(mod)  # type: ignore[union-attr]
    return mod


vx = _module("vln_explore", "docs/recipes/2026-12-18e/vln_explore.py")
pd = _module("pixel_detector", "docs/recipes/2026-12-21/pixel_detector.py")
DETECTOR = "docs/results/candidates_2026-12-21/pixel_detector/model.safetensors"
STATED_RAD = {"ahead": 0.0, "left": math.pi / 2, "right": -math.pi / 2, "behind": math.pi}
RES_M, MARGIN_M = 0.25, 16.0
PRIOR = 0.1  # a bin's surface shows the target
STEP_CLIP = (-1.0, 2.0)  # log-odds per bin and frame (frames at 10 Hz are correlated)
CLAMP = (-6.0, 40.0)
NEG_MAX_M = 3.5  # a bin without the target refutes its surface only this near
GO = 3.0  # log-odds at which the best cell becomes the target estimate
ARRIVE_M, RECENT_S, STOP_P = 1.5, 1.0, 0.95  # the VLN success radius is 3 m
# STOP_RULE "estimate": stop within ARRIVE_M of the estimate after a sure detection in the last
# RECENT_S; "near": also the sure detection's best bin must show a surface within NEAR_M
STOP_RULE, NEAR_M = "estimate", 2.0
# if set (k, n): the stop needs a sure detection in k of the last n frames instead, looked for up
# to RECENT_S after arriving (one frame in RECENT_S lets a 1 % per-frame false positive stop the
# robot after seconds of staring)
SURE_KN: tuple[int, int] | None = None
DIRECT_M = 2.5  # this near the estimate the planner gets it as its point goal (no route)
MOVE_M, MOVE_GAIN = 1.0, 2.0  # the estimate moves this far only for this much more evidence
REFUTE_M, REFUTE = 1.0, -8.0


def logit(p: float) -> float:
    return math.log(p / (1 - p))


class TargetEvidence:
    """Log-odds that the target stands in each world cell, from the detector's column bins."""

    def __init__(self, start_xy: np.ndarray, fov_deg: float, width: int) -> None:
        self.origin = np.asarray(start_xy, np.float64) - MARGIN_M
        n = int(2 * MARGIN_M / RES_M)
        self.L = np.zeros((n, n), np.float32)
        self.vetoed = np.zeros((n, n), bool)  # refuted on approach: no positive evidence again
        self.f = (width / 2) / math.tan(math.radians(fov_deg) / 2)

    def _cell(self, xy: np.ndarray) -> tuple[int, int] | None:
        c = np.floor((xy - self.origin) / RES_M).astype(int)
        n = self.L.shape[0]
        return (int(c[1]), int(c[0])) if 0 <= c[0] < n and 0 <= c[1] < n else None

    def _add(self, rc: tuple[int, int], v: float) -> None:
        r, c = rc
        n = self.L.shape[0]
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                if 0 <= r + dr < n and 0 <= c + dc < n and not (v > 0 and self.vetoed[r + dr, c + dc]):
                    w = 1.0 if dr == dc == 0 else 0.5
                    self.L[r + dr, c + dc] = np.clip(self.L[r + dr, c + dc] + w * v, *CLAMP)

    @staticmethod
    def bin_depth(depth: np.ndarray, k: int, bins: int = 8) -> float:
        """The median depth (m) of column bin k's middle rows: the surface the bin shows."""
        h, w = depth.shape
        bw = w // bins
        return float(np.median(depth[h // 3 : 3 * h // 4, k * bw : (k + 1) * bw]))

    def update(self, pose: np.ndarray, depth: np.ndarray, bin_p: np.ndarray) -> None:
        h, w = depth.shape
        bw = w // len(bin_p)
        cs, sn = math.cos(pose[2]), math.sin(pose[2])
        for k, p in enumerate(bin_p):
            dk = self.bin_depth(depth, k, len(bin_p))
            delta = logit(float(np.clip(p, 0.01, 0.99))) - logit(PRIOR)
            if delta < 0 and dk > NEG_MAX_M:
                continue
            fwd = min(dk, 5.0)
            u = (w / 2 - (k + 0.5) * bw) / self.f
            xy = pose[:2] + np.array([cs * fwd - sn * fwd * u, sn * fwd + cs * fwd * u])
            rc = self._cell(xy)
            if rc is not None:
                self._add(rc, float(np.clip(delta, *STEP_CLIP)))

    def best(self) -> tuple[np.ndarray, float]:
        """The cell of most evidence over its 3×3 neighbourhood (a saturated plateau has no
        single maximum) and its own log-odds."""
        i = int(np.argmax(ndimage.uniform_filter(self.L, 3, mode="constant")))
        r, c = np.unravel_index(i, self.L.shape)
        return self.origin + (np.array([c, r]) + 0.5) * RES_M, float(self.L.flat[i])

    def at(self, xy: np.ndarray) -> float:
        rc = self._cell(xy)
        return -math.inf if rc is None else float(self.L[rc])

    def refute(self, xy: np.ndarray) -> None:
        n = self.L.shape[0]
        rr, cc = np.mgrid[0:n, 0:n]
        centres = self.origin + (np.stack([cc, rr], -1) + 0.5) * RES_M
        near = np.hypot(*(centres - xy).transpose(2, 0, 1)) <= REFUTE_M
        self.L[near] = np.minimum(self.L[near], REFUTE)
        self.vetoed |= near


def perceive_bins(det, rgb, depth, query, ev, pose) -> bool:  # type: ignore[no-untyped-def]
    """Fold one frame's column bins into `ev`; True if the detector is sure of the target (and,
    with STOP_RULE "near", its best bin shows a surface within NEAR_M)."""
    with torch.inference_mode():
        v, b = det(pd.tensor(rgb[None], depth[None]), *query)
    bin_p = torch.sigmoid(b[0]).numpy()
    ev.update(pose, depth, bin_p)
    return float(torch.sigmoid(v)) > STOP_P and (
        STOP_RULE == "estimate" or ev.bin_depth(depth, int(np.argmax(bin_p))) <= NEAR_M
    )


def run(spec, planner, det, perceive=perceive_bins):  # type: ignore[no-untyped-def]
    world = World(spec)
    c, n = spec.target_object.split()
    color, name = torch.tensor([pd.COLORS.index(c)]), torch.tensor([pd.NAMES.index(n)])
    sim = world.settings.sim
    ex = vx.Explorer(float(sim.fov_deg))
    ex.reset(world.pose[:2])
    ev = TargetEvidence(world.pose[:2], float(sim.fov_deg), sim.image_width)
    d = stated_direction(spec.instruction or "")
    head = float(world.pose[2]) + STATED_RAD[d] if d is not None else None
    est = route = None
    last_sure, first, refuted = -math.inf, -1.0, 0
    sure_hist: deque[bool] = deque(maxlen=SURE_KN[1] if SURE_KN else 1)
    arrived: float | None = None  # when the robot came within ARRIVE_M of the estimate
    tick, traj = 0, None
    while not world.done:
        if tick % PLAN_EVERY == 0:
            obs = world.observe()
            depth = np.asarray(obs.depth, np.float32)
            ex.map.update(depth, world.pose, world.time)
            sure = perceive(det, obs.rgb, depth, (color, name), ev, world.pose)
            sure_hist.append(sure)
            if sure:
                last_sure = world.time
            xy, score = ev.best()
            if est is not None and ev.at(est) >= GO and (
                float(np.hypot(*(xy - est))) <= MOVE_M or score < ev.at(est) + MOVE_GAIN
            ):
                xy, score = est, ev.at(est)  # keep the estimate
            if score >= GO:
                first = world.time if first < 0 else first
                if route is None:
                    route = EgoMap(EgoMapConfig())
                    route.reset(world.pose[:2], xy)
                elif float(np.hypot(*(xy - est))) > 1e-6:
                    route._goal, route._route = np.asarray(xy, np.float64), None
                est = xy
            elif route is not None:  # the estimate fell below GO (seen again without it)
                est = route = arrived = None
            if route is not None:
                route.update(depth, world.pose, world.time)
                if float(np.hypot(*(world.pose[:2] - est))) < ARRIVE_M:
                    arrived = world.time if arrived is None else arrived
                    if SURE_KN is None:
                        stop, give_up = world.time - last_sure <= RECENT_S, True
                    else:  # k of n frames, looking for up to RECENT_S after arriving
                        stop = sum(sure_hist) >= SURE_KN[0]
                        give_up = world.time - arrived > RECENT_S
                    if stop:
                        world.stop()
                        break
                    if give_up:
                        ev.refute(est)
                        refuted += 1
                        est = route = arrived = None
                else:
                    arrived = None
            if route is None:
                wp = ex.waypoint(world.pose, head)
            elif float(np.hypot(*(world.pose[:2] - est))) < DIRECT_M:
                wp = est
            else:
                wp = route.waypoint(world.pose)
            traj = planner.plan(
                obs.rgb, obs.depth, PointGoal(world_to_robot(world.pose, wp)), seed=tick
            ).traj
        world.step(traj)
        tick += 1
    return _result(world), first, refuted


if __name__ == "__main__":
    torch.set_num_threads(1)
    n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
    split = sys.argv[4] if len(sys.argv) > 4 else "val"
    if len(sys.argv) > 5:
        STOP_RULE = sys.argv[5]
    det = pd.load_detector(DETECTOR)
    planner = FlowPlanner.load()
    rows, t0 = {}, time.monotonic()
    for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
        r, first, refuted = run(spec, planner, det)
        rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 3), r.end_reason,
                              round(first, 1), refuted]  # fmt: skip
        print(episode_line(off + i, r), "first_estimate", round(first, 1), "refuted", refuted,
              f"({time.monotonic() - t0:.0f} s)", flush=True)  # fmt: skip
        meta = dict(mode="evidence_seek", split=split, stop_rule=STOP_RULE, near_m=NEAR_M, prior=PRIOR, step_clip=STEP_CLIP, go=GO,
                    neg_max_m=NEG_MAX_M, stop_p=STOP_P, arrive_m=ARRIVE_M, direct_m=DIRECT_M, eval_s=round(time.monotonic() - t0, 1),
                    columns=["success", "collision", "NE (m)", "end_reason", "first_estimate_s",
                             "refuted"])  # fmt: skip
        Path(out).write_text(json.dumps(dict(**meta, rows=rows), indent=1))
