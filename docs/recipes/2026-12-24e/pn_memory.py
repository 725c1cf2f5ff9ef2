"""python docs/recipes/2026-12-24e/pn_memory.py N OFFSET OUT [SPLIT] [lines=1] [memory=1] [keep=S] [select=random]

The shipped `s1` (in-process `run_pointnav`, fast planner: own-map route, stall recovery, critic
veto + planner medoid, idealized) on N PointNav episodes from OFFSET, with two opt-in parts:

- lines=1: the wall-lines layout source (`EgoMapConfig(layout_source="wall_lines",
  layout_block_p=0.5, layout_cost=10)`, the settings of 2026-12-24b's val arms).
- memory=1: a memory of the walkers seen (`WalkerWatch` tracks, kept `keep` s after they were
  last seen, 2 s by default as the seen-teacher bound of 2026-12-23c) used only to re-pick among
  the flow's own unvetoed candidates (`WatchConfig(escape_headings=(), escape_stand=False)`):
  when τ* passes within 0.9 m of a predicted walker in the next 2 s, the candidate that keeps
  0.9 m and gets furthest towards the goal replaces it; if none does, the clearest one if it
  gains 0.2 m. No escapes (the escapes of 2026-12-18 led the robot into unseen people).

select=random (added 13:09 UTC, for the critic-vs-random check of the new default): τ* is a
random candidate instead of the critic's pick (`run_pointnav(select="random")`).

SPLIT defaults to val; test only for the one-shot measurement after a choice. Writes OUT
(per-episode rows + summary, with the re-pick counts in the summary's options).
"""

import json
import sys
import time

import torch

import sparkd.train.evaluate as ev
from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.models.recovery import RecoveryConfig
from sparkd.models.walkers import WalkerWatch, WatchConfig
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_pointnav, save_rows

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
rest = sys.argv[4:]
split = rest.pop(0) if rest and "=" not in rest[0] else "val"
opt = dict(a.split("=", 1) for a in rest)
planner = FlowPlanner.load(variant="fast")
if opt.get("lines") == "1":
    route = EgoMapConfig(layout_cost=10.0, layout_block_p=0.5, layout_source="wall_lines")
else:
    route = EgoMapConfig()
watch_cfg = None
if opt.get("memory") == "1":
    watch_cfg = WatchConfig(
        escape_headings=(), escape_stand=False, keep_s=float(opt.get("keep", 2.0))
    )
counts = {"dangers": 0, "replaced": 0}
made: list[WalkerWatch] = []


class CountedWatch(WalkerWatch):
    def __init__(self, cfg: WatchConfig | None = None) -> None:
        super().__init__(cfg)
        made.append(self)


ev.WalkerWatch = CountedWatch  # type: ignore[misc]
print(f"route={route} walkers={watch_cfg}", flush=True)
rows = []
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", split, n, seed_offset=off)):
    r = run_pointnav(
        spec,
        planner,
        select=opt.get("select", "critic"),
        route=route,
        recovery=RecoveryConfig(),
        walkers=watch_cfg,
    )
    d = made[-1].dangers if made else 0
    k = made[-1].replaced if made else 0
    made.clear()
    counts["dangers"] += d
    counts["replaced"] += k
    rows.append(r)
    print(episode_line(off + i, r), f"dangers={d} replaced={k}", flush=True)
meta = dict(
    split=split, offset=off, options={**opt, **counts}, eval_s=round(time.monotonic() - t0, 1)
)
print(json.dumps(save_rows(out, rows, **meta)), flush=True)
