"""python docs/recipes/2026-12-22b/goal_side.py SPLIT SEED,SEED,...

Is a VLN goal on the robot's side of its object? The geodesic from the goal to the nearest cell
within 0.7 m of the object (0 = the goal itself is beside it)."""
import sys, numpy as np
from sparkd.sim.episodes import make_episode
from sparkd.sim.config import SimSettings, DEFAULT_SPLIT_SEEDS
from sparkd.sim.world import World
s = SimSettings()
split = sys.argv[1]; seeds = [int(x) for x in sys.argv[2].split(",")] if "," in sys.argv[2] else range(int(sys.argv[2]), int(sys.argv[3]))
base = DEFAULT_SPLIT_SEEDS[split][0]
out = []
for sd in seeds:
    spec = make_episode("vln", split, base + sd if sd < base else sd)
    sc = World(spec).scene; o = sc.objects[spec.target_index]
    rob_ok = sc.traversable & (sc.esdf > s.robot_radius + 0.05)
    allc = np.argwhere(rob_ok); allw = sc.cell_to_world(allc)
    f = sc.geodesic_to(np.array(spec.goal))
    g = f[allc[:, 0], allc[:, 1]]
    dob = o.distance_to(allw)
    m = dob <= 0.7
    gmin = float(g[m].min()) if m.any() else np.inf
    out.append(gmin)
    if "," in sys.argv[2]:
        print(sd, o.label, "goal->object geodesic (nearest cell <=0.7m of it):", round(gmin, 2), "goal-object euclid", round(float(o.distance_to(np.array(spec.goal)[None])[0]), 2))
a = np.array(out); print("n", len(a), "share goal geodesically > 1.5 m from the object's 0.7 m band:", np.mean(a > 1.5), " >1.0:", np.mean(a > 1.0))
