"""python docs/recipes/2026-12-18c/walkers_eval.py EPISODES OUT [SPLIT] [key=value ...]

The shipped `s1` (pace 1.3, own-map route, stall recovery, people fallback, critic veto + medoid;
in-process `run_pointnav`, idealized) with `WalkerWatch` (sparkd/models/walkers.py): person-high
blobs of the robot's own depth tracked with a constant-velocity prediction, and τ* replaced by the
clearest unvetoed candidate when it would pass near a walker closing in. EPISODES: `A..B` (a
range of episode indices) or `i,j,k`. key=value: any `WatchConfig` field. Writes OUT in the
docs/results/f3_val format: {"rows": {"<index>": [success, collision, NE, end_reason, dangers,
replaced]}} (dangers / replaced: plans whose τ* was too near a walker / was replaced).
"""

import json
import sys
import time

import torch

from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig
from sparkd.models.walkers import WalkerWatch, WatchConfig
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_pointnav

torch.set_num_threads(1)
sel, out = sys.argv[1], sys.argv[2]
split = sys.argv[3] if len(sys.argv) > 3 and "=" not in sys.argv[3] else "val"
kv = dict(a.split("=", 1) for a in sys.argv[3:] if "=" in a)
def value(key: str, text: str) -> object:
    if key == "skip_edge":
        return text == "1"
    if key in ("escape_headings", "escape_speeds"):
        return tuple(float(x) for x in text.split(",") if x)
    return float(text)


cfg = WatchConfig(**{k: value(k, v) for k, v in kv.items()})
if ".." in sel:
    a, b = (int(x) for x in sel.split(".."))
    ids = list(range(a, b))
else:
    ids = [int(x) for x in sel.split(",")]
planner = FlowPlanner.load()
counts = {"dangers": 0, "replaced": 0}
base_choose = WalkerWatch.choose


def counted(self, *a, **k):  # type: ignore[no-untyped-def]
    d0, r0 = self.dangers, self.replaced
    pick = base_choose(self, *a, **k)
    counts["dangers"] += self.dangers - d0
    counts["replaced"] += self.replaced - r0
    return pick


WalkerWatch.choose = counted  # type: ignore[method-assign]
rows = {}
t0 = time.monotonic()
for i in ids:
    spec = make_episodes("pointnav", split, 1, seed_offset=i)[0]
    counts.update(dangers=0, replaced=0)
    r = run_pointnav(spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig(), walkers=cfg)
    rows[str(i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 3), r.end_reason,
                    counts["dangers"], counts["replaced"]]  # fmt: skip
    print(episode_line(i, r), counts["dangers"], counts["replaced"], flush=True)
    with open(out, "w") as f:
        json.dump({"split": split, "watch": kv, "eval_s": round(time.monotonic() - t0, 1),
                   "columns": ["success", "collision", "NE (m)", "end_reason", "dangers",
                               "replaced"], "rows": rows}, f, indent=1)  # fmt: skip
