import logging, numpy as np, json, torch
torch.set_num_threads(1)
from pathlib import Path
from sparkd.train.planner import train_planner, concat
logging.basicConfig(level=logging.INFO)
files=["data/train_pointnav_v2.npz","data/train_pointnav.npz","data/train_pointnav_dagger.npz","data/train_pointnav_dagger2.npz"]
data=concat([dict(np.load(f)) for f in files])
print("samples", len(data["t"]), flush=True)
meta=train_planner(data, Path("data/cand2/planner_b"), steps=1500, batch=48, lr=3e-4, seed=3, init="data/cand2/planner_a", state_dir=Path("data/cand2"),
   data_meta={"files":files,"episodes":"pointnav train seeds 0..249 (v2), 0..149 (old world), 5000..5119 + 5120..5269 (DAgger: the stage-3 planner drives, expert relabels)"})
print(json.dumps({k:v for k,v in meta.items() if k!="data"}), flush=True)
