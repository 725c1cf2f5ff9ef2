"""python docs/recipes/2026-12-18h/vln_seek_detect.py DET.pt N OFFSET OUT [SPLIT [nostop|stop [STREAK]]]

`vln_seek_bound.py seek_hint` with the privileged perception replaced by the learned detector of
`target_detector.py` (DET.pt: its weights). No VLM and no privileged state but the query: the
target's colour and name come from the episode's `target_object` (the object the instruction
names; a VLM must read it from the instruction). A diagnostic, not a shipped method.

* Every plan (0.1 s) the detector looks at the current frame. Two detections in a row place the
  target: the bearing of the side it names (left +30°, ahead 0°, right −30°) and the median depth
  of that third of the image's middle rows. Later detections move the estimate.
* The planner follows the own-map route to the estimate, else the frontier search with the
  instruction's stated direction as the heading cue.
* Within 1 m of the estimate: stop if the target was detected in the last 1 s; otherwise the
  estimate is dropped and the search goes on. With `nostop` the robot never stops (the
  episode ends by its time budget, a success if it ends within the success radius): this
  separates wrong stops from wrong searches. STREAK (default 2): detections in a row that place
  the target.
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
td = _module("target_detector", "docs/recipes/2026-12-18h/target_detector.py")
STATED_RAD = {"ahead": 0.0, "left": math.pi / 2, "right": -math.pi / 2, "behind": math.pi}
SIDE_RAD = {1: math.radians(30), 2: 0.0, 3: math.radians(-30)}
SIDE_COLS = {1: slice(0, 21), 2: slice(21, 43), 3: slice(43, 64)}
ARRIVE_M, RECENT_S = 1.0, 1.0
STREAK = 2  # detections in a row that place the target (argument 7)


def query(label: str) -> tuple[torch.Tensor, torch.Tensor]:
    w = label.split()
    c = td.COLORS.index(w[0]) if w[0] in td.COLORS else len(td.COLORS)
    n = td.NAMES.index(w[-1]) if w[-1] in td.NAMES else len(td.NAMES)
    return torch.tensor([c]), torch.tensor([n])


def run(spec, planner, det, stop=True):  # type: ignore[no-untyped-def]
    world = World(spec)
    color, name = query(spec.target_object)
    ex = vx.Explorer(float(world.settings.sim.fov_deg))
    ex.reset(world.pose[:2])
    d = stated_direction(spec.instruction or "")
    head = float(world.pose[2]) + STATED_RAD[d] if d is not None else None
    est = route = None
    streak, last_det, first = 0, -math.inf, -1.0
    tick, traj = 0, None
    while not world.done:
        if tick % PLAN_EVERY == 0:
            obs = world.observe()
            depth = np.asarray(obs.depth, np.float32)
            ex.map.update(depth, world.pose, world.time)
            with torch.inference_mode():
                cls = int(det(td.tensor(obs.rgb[None], depth[None]), color, name).argmax(-1))
            streak = streak + 1 if cls > 0 else 0
            if streak >= STREAK:
                rng_m = float(np.median(np.clip(depth[24:40, SIDE_COLS[cls]], 0.1, 5.0)))
                a = float(world.pose[2]) + SIDE_RAD[cls]
                est = world.pose[:2] + rng_m * np.array([math.cos(a), math.sin(a)])
                last_det = world.time
                first = world.time if first < 0 else first
                if route is None:
                    route = EgoMap(EgoMapConfig())
                    route.reset(world.pose[:2], est)
                else:
                    route._goal, route._route = np.asarray(est, np.float64), None
            if route is not None:
                route.update(depth, world.pose, world.time)
                if float(np.hypot(*(world.pose[:2] - est))) < ARRIVE_M:
                    if stop and world.time - last_det <= RECENT_S:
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
    stop = not (len(sys.argv) > 6 and sys.argv[6] == "nostop")
    STREAK = int(sys.argv[7]) if len(sys.argv) > 7 else 2
    det = td.Detector()
    det.load_state_dict(torch.load(det_path))
    det.eval()
    planner = FlowPlanner.load()
    rows, t0 = {}, time.monotonic()
    for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
        r, first = run(spec, planner, det, stop)
        rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 3), r.end_reason,
                              round(first, 1)]  # fmt: skip
        print(episode_line(off + i, r), "first_detection", round(first, 1), flush=True)
        cols = ["success", "collision", "NE (m)", "end_reason", "first_detection_s"]
        meta = dict(
            mode="seek_detect" if stop else "seek_detect_nostop",
            split=split,
            eval_s=round(time.monotonic() - t0, 1),
            columns=cols,
        )
        Path(out).write_text(json.dumps(dict(**meta, rows=rows), indent=1))
