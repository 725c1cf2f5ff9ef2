"""python docs/recipes/2026-12-18d/ab_attention.py OLD_TREE REPEATS

Paired A/B of the planner cycle (N_c 16, J 5, motion critic, one thread) before and after commit
6dd2466 (shared-context attention, flow-time embeddings once per plan), in ONE process so the
host's drift hits both alike: blocks of 10 plans alternate between the old `Attention.forward` /
`FlowPlannerNet.sample` / `velocity` (loaded from OLD_TREE, e.g. `git worktree add /tmp/old
78d1c5c`) and the new ones, on the same shipped checkpoints and the same frame. Prints both p50s
and the median of the per-block ratios new / old, and checks the plans agree.
"""

import importlib.util
import sys
import time

import numpy as np
import torch

from sparkd.models import layers, planner
from sparkd.models.planner import FlowPlanner, PointGoal

torch.set_num_threads(1)
tree, repeats = sys.argv[1], int(sys.argv[2])


def load(name: str, path: str):  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
    sys.modules[name] = mod
    spec.loader.exec_module(mod)  # type: ignore[union-attr]
    return mod


old_l = load("old_layers", f"{tree}/sparkd/models/layers.py")
old_p = load("old_planner", f"{tree}/sparkd/models/planner.py")
NEW = (layers.Attention.forward, planner.FlowPlannerNet.sample, planner.FlowPlannerNet.velocity)
OLD = (old_l.Attention.forward, old_p.FlowPlannerNet.sample, old_p.FlowPlannerNet.velocity)


def use(impl) -> None:  # type: ignore[no-untyped-def]
    layers.Attention.forward, planner.FlowPlannerNet.sample, planner.FlowPlannerNet.velocity = impl


p = FlowPlanner.load()
rng = np.random.default_rng(0)
rgb = rng.integers(0, 255, (64, 64, 3)).astype(np.uint8)
depth = (rng.random((64, 64)) * 4).astype(np.float32)
goal = PointGoal(np.array([3.0, 1.0]))
kw = dict(prev_depth=depth, ego=np.zeros(3))
plans = {}
for name, impl in (("old", OLD), ("new", NEW)):
    use(impl)
    plans[name] = p.plan(rgb, depth, goal, seed=3, **kw)
diff = float(np.abs(plans["old"].candidates - plans["new"].candidates).max())
print(f"max candidate difference old vs new: {diff:.2e} m; same τ*: "
      f"{plans['old'].index == plans['new'].index}")  # fmt: skip
ts: dict[str, list[float]] = {"old": [], "new": []}
for _ in range(repeats):
    for name, impl in (("old", OLD), ("new", NEW)):
        use(impl)
        for _ in range(3):
            p.plan(rgb, depth, goal, **kw)
        for i in range(10):
            t = time.perf_counter()
            p.plan(rgb, depth, goal, seed=i, **kw)
            ts[name].append(time.perf_counter() - t)
o, n = np.asarray(ts["old"]), np.asarray(ts["new"])
ratio = np.median(np.median(n.reshape(-1, 10), 1) / np.median(o.reshape(-1, 10), 1))
print(f"old p50 {np.median(o) * 1e3:.1f} ms  new p50 {np.median(n) * 1e3:.1f} ms  "
      f"median block ratio new/old {ratio:.3f} ({repeats} blocks of 10 each)")  # fmt: skip
