"""python data/cand2/ev.py PLANNER CRITIC SELECT RULE N OFFSET OUT  (VAL split only)"""
import sys, json, time, logging, torch, numpy as np
torch.set_num_threads(1)
from sparkd.models.planner import FlowPlanner
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import run_pointnav, summarize
planner_p, critic_p, select, rule, n, off, out = sys.argv[1:8]
SPLIT = sys.argv[8] if len(sys.argv) > 8 else "val"
pl = FlowPlanner.load(planner_p or None, critic_p or None)
if ':' in rule: pl.keep_fraction = float(rule.split(':')[1])
if rule: pl.critic_rule = rule.split(':')[0]
specs = make_episodes("pointnav", SPLIT, int(n), seed_offset=int(off))
rows=[]; t0=time.monotonic()
for i, s in enumerate(specs):
    if select == "pathfollower":
        r = run_pointnav(s, None, controller="pathfollower")
    else:
        r = run_pointnav(s, pl, select=select)
    rows.append(r)
    print(i, int(r.success), int(r.collision), round(r.geodesic_end,2), flush=True)
res = summarize(rows); res["eval_s"]=round(time.monotonic()-t0,1)
res["per_ep"]=[[int(r.success), int(r.collision)] for r in rows]
res.update(split=SPLIT, planner=planner_p, critic=critic_p, select=select, rule=rule, offset=int(off))
json.dump(res, open(out,"w"), indent=1); print(json.dumps({k:v for k,v in res.items() if k!="per_ep"}), flush=True)
