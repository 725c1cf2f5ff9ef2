import logging, torch
torch.set_num_threads(1)
from sparkd.train.data import generate, DataSettings
logging.basicConfig(level=logging.INFO)
m = generate("pointnav", "train", 150, "data/train_pointnav_dagger2.npz", seed_offset=5120, workers=1,
             settings=DataSettings(policy="", beta=0.2, seed=1))
print(m, flush=True)
