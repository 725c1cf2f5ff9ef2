"""python docs/recipes/2026-12-22b/stop_geom.py N OFFSET  (TRAIN VLN episodes)

Offline, privileged geometry: had the robot found the target and stopped d m from it on the side
it comes from (within the target's room), how often would the goal (a random cell within 1 m of
the object) lie within the 3 m success geodesic? Averaged over the goal cells, per stop rule, and
for the best stop point near the object."""
import sys, math
import numpy as np
from sparkd.sim.episodes import make_episode
from sparkd.sim.config import SimSettings
from sparkd.sim.world import World
s = SimSettings()
n, off = int(sys.argv[1]), int(sys.argv[2])
D = [0.5, 0.6, 0.7, 0.8, 1.0, 1.2]
acc = {d: [] for d in D}; acc["best"] = []; acc["corner0.6"] = []; acc["corner0.8"] = []; acc["end0.6"]=[]
for sd in range(off, off + n):
    spec = make_episode("vln", "train", sd)
    w = World(spec); sc = w.scene
    o = sc.objects[spec.target_index]
    ok = sc.traversable & (sc.esdf > s.robot_radius + 0.2)
    cells = sc.cell_to_world(np.argwhere(ok))
    near = o.distance_to(cells) <= s.goal_object_max_m
    goals = cells[near]
    start = np.array(spec.start[:2])
    gstart = sc.geodesic_to(start)  # field from start
    rob_ok = sc.traversable & (sc.esdf > s.robot_radius + 0.05)
    allc = np.argwhere(rob_ok); allw = sc.cell_to_world(allc)
    dist_o = o.distance_to(allw)
    same = np.array([sc.room_at(q) == o.room for q in allw]) if o.room else np.ones(len(allw), bool)
    dist_o = np.where(same, dist_o, np.inf)
    gs = gstart[allc[:, 0], allc[:, 1]]
    def cover(p):
        f = sc.geodesic_to(p)
        gc = sc.world_to_cell(goals)
        return float(np.mean(f[gc[:, 0], gc[:, 1]] <= s.success_radius_vln))
    for d in D:
        band = np.abs(dist_o - d) <= 0.06
        if not band.any():
            acc[d].append(np.nan); continue
        i = np.flatnonzero(band)[np.argmin(np.where(np.isfinite(gs[band]), gs[band], np.inf))]
        acc[d].append(cover(allw[i]))
    # corner rule: band cells diagonal off a corner (both axis offsets > 0), nearest to start
    rel = np.abs(allw - o.center) - 0.5 * o.size
    for d in (0.6, 0.8):
        band = (np.abs(dist_o - d) <= 0.06) & (rel[:, 0] > 0.05) & (rel[:, 1] > 0.05)
        if not band.any():
            acc[f"corner{d}"].append(np.nan); continue
        i = np.flatnonzero(band)[np.argmin(gs[band])]
        acc[f"corner{d}"].append(cover(allw[i]))
    # end rule: off the short side of the object (along its long axis), nearest to start
    ax = int(np.argmax(o.size))
    band = (np.abs(dist_o - 0.6) <= 0.06) & (rel[:, ax] > 0.05)
    if band.any():
        i = np.flatnonzero(band)[np.argmin(gs[band])]; acc["end0.6"].append(cover(allw[i]))
    else:
        acc["end0.6"].append(np.nan)
    # best over the band 0.4..1.2 (sampled)
    band = np.flatnonzero((dist_o >= 0.4) & (dist_o <= 1.2))
    sub = band[:: max(1, len(band) // 40)]
    acc["best"].append(max(cover(allw[i]) for i in sub))
for k, v in acc.items():
    v = np.array(v, float); print(k, f"{np.nanmean(v):.3f}", f"full-cover {np.nanmean(v >= 0.999):.3f}", f"n {np.isfinite(v).sum()}")
