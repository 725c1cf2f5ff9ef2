import logging, numpy as np, json
from pathlib import Path
from sparkd.train.planner import train_planner, concat
logging.basicConfig(level=logging.INFO)
parts=[dict(np.load(f)) for f in ["data/train_pointnav_v2.npz","data/train_pointnav.npz","data/train_pointnav_dagger.npz"]]
data=concat(parts)
print("samples", len(data["t"]), flush=True)
meta=train_planner(data, Path("data/cand2/planner_a"), steps=3000, batch=48, lr=5e-4, seed=1, init="", state_dir=Path("data/cand2"),
   data_meta={"files":["data/train_pointnav_v2.npz","data/train_pointnav.npz","data/train_pointnav_dagger.npz"],"episodes":"pointnav train seeds 0..249 (v2), 0..149 (old world), 5000..5119 (DAgger, stage-3 planner drives)"})
print(json.dumps({k:v for k,v in meta.items() if k!="data"}), flush=True)
