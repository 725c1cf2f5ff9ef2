"""python docs/recipes/2026-12-14b/pn_eval.py N OFFSET OUT [SPLIT] [critic=PATH] [fallback=M]
    [select=random] [nc=K] [gain=G] [budget=F] [people=1] [margin=M] [recover=1|W,P,H,V,C]

`docs/recipes/2026-12-14/pointnav_route.py route` (shipped s1: own-map route, critic veto +
planner medoid, in-process `run_pointnav`, idealized) with a candidate critic checkpoint, the
EgoMap's fallback inflation, K flow candidates per plan instead of 16 and/or τ* executed G
times as fast (its robot-frame waypoints scaled by G; the robot still clamps to v_max); budget=F
gives every episode F times its time budget (a diagnostic only: the protocol's budget is fixed);
people=1 sets `EgoMapConfig.people_fallback` (default here 0: the map as it was before the
2026-12-15 session), margin=M its `margin_m`, recover= the stall recovery (none by default;
`sparkd.models.recovery.RecoveryConfig` fields in order). The s1 shipped since 2026-12-15 is
`people=1 recover=1`. SPLIT defaults to
val; test only for one-shot measurements.
"""

import json
import sys
import time

import torch

from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line, run_pointnav, save_rows

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
rest = sys.argv[4:]
split = rest.pop(0) if rest and "=" not in rest[0] else "val"
opt = dict(a.split("=", 1) for a in rest)
planner = FlowPlanner.load(None, opt.get("critic") or None)
fb = float(opt["fallback"]) if "fallback" in opt else None
route = EgoMapConfig(
    fallback_inflate_m=fb,
    people_fallback=opt.get("people") == "1",
    margin_m=float(opt.get("margin", EgoMapConfig.margin_m)),
)
select = opt.get("select", "critic")
recovery = None
if "recover" in opt:  # recover=1 (defaults) or recover=window,progress,hold,speed,clear
    from sparkd.models.recovery import RecoveryConfig

    vals = [float(v) for v in opt["recover"].split(",")] if opt["recover"] != "1" else []
    recovery = RecoveryConfig(*vals)
if "nc" in opt:
    plan, nc = planner.plan, int(opt["nc"])
    planner.plan = lambda *a, **k: plan(*a, **{**k, "n_candidates": nc})  # type: ignore[method-assign]
if "gain" in opt:
    import dataclasses

    base_plan, gain = planner.plan, float(opt["gain"])

    def scaled(*a, **k):  # type: ignore[no-untyped-def]
        res = base_plan(*a, **k)
        traj = res.traj.copy()
        traj[:, :2] *= gain
        return dataclasses.replace(res, traj=traj)

    planner.plan = scaled  # type: ignore[method-assign]
specs = make_episodes("pointnav", split, n, seed_offset=off)
if "budget" in opt:
    import dataclasses

    f = float(opt["budget"])
    specs = [dataclasses.replace(sp, max_steps=round(f * sp.max_steps)) for sp in specs]
rows = []
t0 = time.monotonic()
for i, spec in enumerate(specs):
    r = run_pointnav(spec, planner, select=select, route=route, recovery=recovery)
    rows.append(r)
    print(episode_line(off + i, r), flush=True)
meta = dict(split=split, offset=off, options=opt, eval_s=round(time.monotonic() - t0, 1))
print(json.dumps(save_rows(out, rows, **meta)), flush=True)
