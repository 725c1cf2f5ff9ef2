"""python docs/recipes/2026-12-18d/people_pace.py N OFFSET OUT RADIUS [SPLIT]

The shipped `s1` with its PointNav pace lowered from 1.3 to 1.0 (the flow's own speed) for every
plan whose depth frame shows a person-high obstacle (`EgoMap`'s own classification of that frame:
not a wall, not low furniture) nearer than RADIUS m; otherwise as
docs/recipes/2026-12-18b/contacts.py (whose docstring follows) on N episodes, and for each episode that
ends in a contact with a pedestrian: the robot's speed over the last 0.5 s, the pedestrian's, the
bearing of the pedestrian from the robot's heading at contact and 1 s before (inside the camera's
±45° or not), the closing speed, whether the walker was a distracted one (privileged), and the
wall contacts. Writes OUT (JSON: per-episode rows and the contact records).
"""

import json
import sys
import time

import numpy as np
import torch

from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_pointnav

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
radius = float(sys.argv[4])
split = sys.argv[5] if len(sys.argv) > 5 else "val"
planner = FlowPlanner.load()
FAST, SLOW = planner.point_pace, 1.0
slowed = [0, 0]  # plans at the slow pace, all plans
_update = EgoMap.update


def update(self, depth, pose, t):  # type: ignore[no-untyped-def]
    """EgoMap.update (called just before each plan), then the pace for that plan."""
    _update(self, depth, pose, t)
    d = np.linalg.norm(self.people_xy - np.asarray(pose[:2]), axis=1) if len(self.people_xy) else []
    near = len(d) > 0 and float(np.min(d)) < radius
    planner.point_pace = SLOW if near else FAST
    slowed[0] += int(near)
    slowed[1] += 1


EgoMap.update = update  # type: ignore[method-assign]
last: dict = {}


def keep(world, obs, res, tick):  # type: ignore[no-untyped-def]
    last["world"] = world
    return None


def bearing(rel: np.ndarray, yaw: float) -> float:
    a = np.arctan2(rel[1], rel[0]) - yaw
    return float(np.degrees((a + np.pi) % (2 * np.pi) - np.pi))


rows, contacts = {}, []
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", split, n, seed_offset=off)):
    last.clear()
    r = run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig(), on_plan=keep)
    world = last.get("world")
    if world is None:  # ended before its first plan
        rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 3), r.end_reason, 0, 0]
        continue
    tr = world.trace()
    rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 3), r.end_reason,
                          int(tr.wall_contacts), int(tr.ped_contacts)]  # fmt: skip
    print(episode_line(off + i, r), "walls", tr.wall_contacts, "peds", tr.ped_contacts, flush=True)
    if not tr.ped_xy.size:
        continue
    d = np.linalg.norm(tr.ped_xy - tr.robot_xy[:, None], axis=-1)  # (T, P)
    hit = d < tr.robot_radius + tr.ped_radius
    if not hit.any():
        continue
    t, j = np.argwhere(hit)[0]
    k5, k10 = max(t - round(0.5 / tr.dt), 0), max(t - round(1.0 / tr.dt), 0)
    span = max((t - k5) * tr.dt, tr.dt)
    v_robot = float(np.linalg.norm(tr.robot_xy[t] - tr.robot_xy[k5]) / span)
    v_ped = float(np.linalg.norm(tr.ped_xy[t, j] - tr.ped_xy[k5, j]) / span)
    closing = float((d[k5, j] - d[t, j]) / span)
    b_now = bearing(tr.ped_xy[t, j] - tr.robot_xy[t], float(tr.robot_yaw[t]))
    b_1s = bearing(tr.ped_xy[k10, j] - tr.robot_xy[k10], float(tr.robot_yaw[k10]))
    blind = bool(np.asarray(world.crowd.distracted)[j])
    contacts.append(dict(ep=off + i, t=round(t * tr.dt, 2), v_robot=round(v_robot, 3),
                         v_ped=round(v_ped, 3), closing=round(closing, 3), bearing=round(b_now, 1),
                         bearing_1s=round(b_1s, 1), distracted=blind, success=int(r.success)))  # fmt: skip
    print("  contact", contacts[-1], flush=True)
res = dict(radius=radius, slow_plans=slowed[0], plans=slowed[1], split=split, offset=off, n=n, eval_s=round(time.monotonic() - t0, 1),
           columns=["success", "collision", "NE (m)", "end_reason", "wall_contacts", "ped_contacts"],
           rows=rows, contacts=contacts)  # fmt: skip
json.dump(res, open(out, "w"), indent=1)
