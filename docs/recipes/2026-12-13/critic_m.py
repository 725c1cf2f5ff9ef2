import sys, json, logging, numpy as np, torch
torch.set_num_threads(1)
from pathlib import Path
from sparkd.models.critic import CriticConfig
from sparkd.train.critic import train_critic
logging.basicConfig(level=logging.INFO)
files = sys.argv[1].split(","); steps=int(sys.argv[2]); out=sys.argv[3]; motion = sys.argv[4] == "1"; analytic = len(sys.argv) > 5 and sys.argv[5] == "1"
keys = ["rgb","depth","pose","cand","value","t","episode"]
parts=[]
for i,f in enumerate(files):
    z=np.load(f); d={k:z[k] for k in keys}; d["episode"]=d["episode"]+100000*i; parts.append(d)
data={k:np.concatenate([p[k] for p in parts]) for k in keys}
# hold out the last 6 episodes of the last file (on-policy candidates) for the offline check
ep_last = parts[-1]["episode"]; cut = np.unique(ep_last)[-6]
n_tr = len(data["t"]) - int((ep_last >= cut).sum())
tr={k:v[:n_tr] for k,v in data.items()}; va={k:v[n_tr:] for k,v in data.items()}
print("train", n_tr, "val", len(va["t"]), flush=True)
meta=train_critic(tr, Path(out), steps=steps, batch=32, lr=5e-4, seed=2, cfg=CriticConfig(motion=motion, analytic_traj_terms=analytic), val=va,
  state_dir=Path("data/cand2"), data_meta={"files": files, "held_out": "last 6 episodes of the last file"})
print(json.dumps(meta.get("val")), meta.get("final_loss"), meta.get("train_s"), flush=True)
