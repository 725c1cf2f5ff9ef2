"""python docs/recipes/2026-12-22e/room_confusion.py OUT.npy

The shipped room recogniser's confusion on held-out val frames: the frames and labels of the
recipe's calibration set (`gen_room_data("val", 60, 40, 9600)`, the scenes of val episodes
9600..9659, 2400 frames; the same as ../2026-12-22d/room_net.py gen val 60 40 9600), and per true
kind the mean probability the net gives each kind on its labelled blocks: C[true, read] (12, 12).
Prints, per kind, the kinds it is read as with >= 0.05 of the mass.
"""

import sys

import numpy as np
import torch

from sparkd.models.room_net import ROOM_LABELS, RoomRecogniser, room_input
from sparkd.train.room_net import gen_room_data

torch.set_num_threads(1)
d = gen_room_data("val", 60, 40, 9600)
r = RoomRecogniser.load()
probs = []
with torch.inference_mode():
    for i in range(0, len(d["lab"]), 256):
        probs.append(r.net(room_input(d["rgb"][i : i + 256], d["depth"][i : i + 256], r.cfg)).softmax(1).numpy())
p = np.concatenate(probs).transpose(0, 2, 3, 1)  # (N, 16, 16, K)
lab = d["lab"].astype(int)
m = lab >= 0
pl, y = p[m], lab[m]
C = np.stack([pl[y == k].mean(0) for k in range(len(ROOM_LABELS))])
print(f"block accuracy {100 * (pl.argmax(1) == y).mean():.1f} % over {m.sum()} labelled blocks")
for k, name in enumerate(ROOM_LABELS):
    read = [(ROOM_LABELS[j], round(float(C[k, j]), 2)) for j in np.argsort(-C[k]) if C[k, j] >= 0.05]
    print(f"{name:15s} {int((y == k).sum()):6d} blocks, read as {read}")
np.save(sys.argv[1], C)
