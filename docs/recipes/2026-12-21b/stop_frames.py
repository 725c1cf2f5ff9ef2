"""python docs/recipes/2026-12-21b/stop_frames.py DET.pt SEED [SEED ...]

Re-runs `mask_seek.py` episodes (val split, deterministic) and, at the stop, prints what the
frame shows (`World.surface_ids`: pixels per object label), how many objects carry the target's
label, the robot's and the target's rooms and the distances: a diagnostic of wrong stops.
"""

import importlib.util
import sys
from collections import Counter

import numpy as np
import torch

import sparkd.sim.world as W
from sparkd.models.planner import FlowPlanner
from sparkd.sim.episodes import make_episodes

_s = importlib.util.spec_from_file_location("mask_seek", "docs/recipes/2026-12-21b/mask_seek.py")
ms = importlib.util.module_from_spec(_s)  # type: ignore[arg-type]
_s.loader.exec_module(ms)  # type: ignore[union-attr]
_stop = W.World.stop


def stop(self: W.World) -> None:
    ids = self.surface_ids()
    objs = self.scene.objects
    shown = Counter(objs[int(i)].label for i in ids.ravel() if i >= 0)
    o = objs[self.spec.target_index]
    same = sum(x.label == o.label for x in objs)
    print(f"  stop at t={self.time:.1f} s in {self.scene.room_at(self.pose[:2])!r} (target in "
          f"{o.room!r}, {same} object(s) labelled {o.label!r}); target edge "
          f"{float(np.ravel(o.distance_to(self.pose[None, :2]))[0]):.1f} m, goal "
          f"{self.distance_to_goal():.1f} m; the frame shows {dict(shown)}", flush=True)  # fmt: skip
    _stop(self)


if __name__ == "__main__":
    torch.set_num_threads(1)
    W.World.stop = stop  # type: ignore[method-assign]
    det = ms.md.load_mask_detector(sys.argv[1])
    planner = FlowPlanner.load()
    for seed in map(int, sys.argv[2:]):
        spec = next(iter(make_episodes("vln", "val", 1, seed_offset=seed)))
        print(seed, spec.instruction, flush=True)
        r, _, _ = ms.es.run(spec, planner, det, ms.perceive_blocks)
        print(f"  success {int(r.success)}, {r.end_reason}, NE {r.geodesic_end:.2f} m", flush=True)
