"""python docs/recipes/2026-12-21/det_threshold.py DET.pt HELD.npz

Per-frame false-positive rate on negatives and recall on positives of the pixel detector's
"visible" probability at several thresholds, on held-out frames (val scenes, random poses). A
closed loop looks at ~10 frames a second, so its stop needs a per-frame FP rate far below 1 %.
"""

import importlib.util
import sys

import numpy as np
import torch

spec = importlib.util.spec_from_file_location("pd", "docs/recipes/2026-12-21/pixel_detector.py")
pd = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
spec.loader.exec_module(pd)  # type: ignore[union-attr]
torch.set_num_threads(1)
net = pd.load_detector(sys.argv[1])
h = dict(np.load(sys.argv[2]))
with torch.inference_mode():
    prob = np.concatenate([
        torch.sigmoid(net(pd.tensor(h["rgb"][k : k + 512], h["depth"][k : k + 512]),
                          torch.from_numpy(h["color"][k : k + 512]), torch.from_numpy(h["name"][k : k + 512]))[0]).numpy()
        for k in range(0, len(h["vis"]), 512)
    ])  # fmt: skip
lab = h["vis"].astype(bool)
print(f"{len(lab)} frames, {int(lab.sum())} positive")
for thr in (0.5, 0.7, 0.8, 0.9, 0.95, 0.98, 0.99):
    p = prob > thr
    print(f"thr {thr:.2f}: FP per negative frame {np.mean(p[~lab]) * 100:.2f} %, recall {np.mean(p[lab]):.3f}, "
          f"recall >= 18 px {np.mean(p[lab & (h['px'] >= 18)]):.3f}")  # fmt: skip
