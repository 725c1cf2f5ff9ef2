"""python docs/recipes/2026-12-21c/s1_trace.py OUTDIR SEED [SEED ...]

A diagnostic (nothing is chosen on it): the shipped `s1` (as docs/recipes/2026-12-18b/contacts.py:
own-map route, stall recovery, pace 1.3 as shipped) on single val PointNav episodes, and for each
a picture OUTDIR/SEED.png: the scene's true occupancy (grey), the robot's own map at the end
(kept layer dark red), the robot's path (blue, darker later), the last route (green), start and
goal. Prints the end reason, the geodesic at the end, the replans and the unreachable searches,
and the time the robot spent within 3 m of the goal.
"""

import sys

import cv2
import numpy as np
import torch

from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_pointnav

torch.set_num_threads(1)
outdir, seeds = sys.argv[1], [int(s) for s in sys.argv[2:]]
planner = FlowPlanner.load()
maps: list[EgoMap] = []
orig_init = EgoMap.__init__


def init(self, *a, **k):  # type: ignore[no-untyped-def]
    orig_init(self, *a, **k)
    maps.append(self)


EgoMap.__init__ = init  # type: ignore[method-assign]
last: dict = {}


def keep(world, obs, res, tick):  # type: ignore[no-untyped-def]
    last["world"] = world
    return None


for seed in seeds:
    (spec,) = make_episodes("pointnav", "val", 1, seed_offset=seed)
    maps.clear()
    last.clear()
    r = run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig(), on_plan=keep)
    world, em = last["world"], maps[-1]
    tr = world.trace()
    sc = world.scene
    px = 8  # pixels per cell... scene cells
    img = np.where(sc.occupancy, 150, 255).astype(np.uint8)
    img = cv2.cvtColor(img, cv2.COLOR_GRAY2BGR)
    kept = em.cell_centres(em.kept)
    rc = sc.world_to_cell(kept)
    ok = (rc[:, 0] >= 0) & (rc[:, 0] < img.shape[0]) & (rc[:, 1] >= 0) & (rc[:, 1] < img.shape[1])
    img[rc[ok, 0], rc[ok, 1]] = (40, 40, 160)
    big = cv2.resize(img, None, fx=4, fy=4, interpolation=cv2.INTER_NEAREST)

    def pt(xy):  # type: ignore[no-untyped-def]
        c = sc.world_to_cell(np.asarray(xy))
        return int(c[1] * 4 + 2), int(c[0] * 4 + 2)

    n = len(tr.robot_xy)
    for i in range(1, n):
        shade = int(255 * (1 - i / n))
        cv2.line(big, pt(tr.robot_xy[i - 1]), pt(tr.robot_xy[i]), (255, shade, shade), 1)
    if em._route is not None:
        for a, b in zip(em._route[:-1], em._route[1:]):
            cv2.line(big, pt(a), pt(b), (0, 160, 0), 1)
    cv2.circle(big, pt(tr.robot_xy[0]), 5, (0, 200, 0), -1)
    cv2.circle(big, pt(world.goal), 5, (0, 0, 255), -1)
    big = cv2.flip(big, 0)  # row 0 at the bottom: y up
    cv2.imwrite(f"{outdir}/{seed}.png", big)
    g = np.array([world.geodesic_from(p) if hasattr(world, "geodesic_from") else 0 for p in []])
    near = float((np.hypot(*(tr.robot_xy - world.goal).T) < 3.0).mean())
    print(episode_line(seed, r), "replans", em.replans, "unreachable", em.unreachable,
          "share<3m", round(near, 2), "steps", n, flush=True)  # fmt: skip
