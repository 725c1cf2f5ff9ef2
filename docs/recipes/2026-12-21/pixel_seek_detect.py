"""python docs/recipes/2026-12-21/pixel_seek_detect.py DET.pt N OFFSET OUT [SPLIT [STREAK [THR [STOP_THR]]]]

2026-12-18h's `vln_seek_detect.py` (frontier search with the instruction's stated direction as a
cue, approach, stop) with the pixel-supervised detector of `pixel_detector.py`: its "visible"
probability above THR (default 0.5) for STREAK plans in a row (default 2) places the target at
the bearing of its best column bin and the median depth of that bin's middle rows (clipped at
5 m; later detections move the estimate). Within 1 m of the estimate it stops if the target was
detected in the last 1 s with a probability above STOP_THR (default: THR), else drops the
estimate and searches on (STOP_THR > THR: approach on a weak detection, stop on a sure one). No privileged state but the
query (the target's colour and name, `target_object`, which a VLM reads from the instruction).
A diagnostic toward the VLM's perception, not a shipped method.
"""

import importlib.util
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
import torch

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
STATED_RAD = {"ahead": 0.0, "left": math.pi / 2, "right": -math.pi / 2, "behind": math.pi}
ARRIVE_M, RECENT_S = 1.0, 1.0


def run(spec, planner, det, streak_need: int, thr: float, stop_thr: float):  # type: ignore[no-untyped-def]
    world = World(spec)
    c, n = spec.target_object.split()
    color, name = torch.tensor([pd.COLORS.index(c)]), torch.tensor([pd.NAMES.index(n)])
    sim = world.settings.sim
    f = (sim.image_width / 2) / math.tan(math.radians(sim.fov_deg) / 2)
    ex = vx.Explorer(float(sim.fov_deg))
    ex.reset(world.pose[:2])
    d = stated_direction(spec.instruction or "")
    head = float(world.pose[2]) + STATED_RAD[d] if d is not None else None
    est = route = None
    streak, last_sure, first, stops = 0, -math.inf, -1.0, 0
    tick, traj = 0, None
    while not world.done:
        if tick % PLAN_EVERY == 0:
            obs = world.observe()
            depth = np.asarray(obs.depth, np.float32)
            ex.map.update(depth, world.pose, world.time)
            with torch.inference_mode():
                v, b = det(pd.tensor(obs.rgb[None], depth[None]), color, name)
            prob = float(torch.sigmoid(v))
            streak = streak + 1 if prob > thr else 0
            if prob > stop_thr:
                last_sure = world.time
            if streak >= streak_need:
                k = int(b.argmax(-1))
                w = sim.image_width // pd.OUT_BINS
                col = k * w + w / 2
                bearing = math.atan((sim.image_width / 2 - col) / f)
                h = sim.image_height
                rng_m = float(np.median(depth[h // 3 : 3 * h // 4, k * w : (k + 1) * w]))
                a = float(world.pose[2]) + bearing
                est = world.pose[:2] + rng_m * np.array([math.cos(a), math.sin(a)])
                first = world.time if first < 0 else first
                if route is None:
                    route = EgoMap(EgoMapConfig())
                    route.reset(world.pose[:2], est)
                else:
                    route._goal, route._route = np.asarray(est, np.float64), None
            if route is not None:
                route.update(depth, world.pose, world.time)
                if float(np.hypot(*(world.pose[:2] - est))) < ARRIVE_M:
                    if world.time - last_sure <= RECENT_S:
                        stops += 1
                        world.stop()
                        break
                    est = route = None  # a false detection: search on
            wp = route.waypoint(world.pose) if route is not None else ex.waypoint(world.pose, head)
            traj = planner.plan(
                obs.rgb, obs.depth, PointGoal(world_to_robot(world.pose, wp)), seed=tick
            ).traj
        world.step(traj)
        tick += 1
    return _result(world), first


if __name__ == "__main__":
    torch.set_num_threads(1)
    det_path, n, off, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    split = sys.argv[5] if len(sys.argv) > 5 else "val"
    streak_need = int(sys.argv[6]) if len(sys.argv) > 6 else 2
    thr = float(sys.argv[7]) if len(sys.argv) > 7 else 0.5
    stop_thr = float(sys.argv[8]) if len(sys.argv) > 8 else thr
    det = pd.load_detector(det_path)
    planner = FlowPlanner.load()
    rows, t0 = {}, time.monotonic()
    for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
        r, first = run(spec, planner, det, streak_need, thr, stop_thr)
        rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 3), r.end_reason,
                              round(first, 1)]  # fmt: skip
        print(
            episode_line(off + i, r),
            "first_detection",
            round(first, 1),
            f"({time.monotonic() - t0:.0f} s)",
            flush=True,
        )
        meta = dict(mode="pixel_seek_detect", split=split, streak=streak_need, thr=thr, stop_thr=stop_thr,
                    eval_s=round(time.monotonic() - t0, 1),
                    columns=["success", "collision", "NE (m)", "end_reason", "first_detection_s"])  # fmt: skip
        Path(out).write_text(json.dumps(dict(**meta, rows=rows), indent=1))
