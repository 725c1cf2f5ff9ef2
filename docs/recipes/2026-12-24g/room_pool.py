"""python docs/recipes/2026-12-24g/room_pool.py OUT.json [SCENES] [POSES] [OFFSET]

A diagnostic for the next VLN step the notes name: "room extents on the own map, with the room
recogniser's evidence pooled per room". Before building the extents, how much would pooling
itself give? With the extents perfect (privileged: each block's true room kind, as the
recogniser's labels), the recogniser's block probabilities are summed over the blocks of one
room kind of one scene, from m random frames that show it (m = 1, 3, 10, 30), and the pooled
argmax is compared with the true kind. Also, for a veto: the pooled share the named kind gets
when the room is of that kind against when it is another kind.

Frames: `sparkd.train.room_net.gen_room_data` on VAL scenes (default: the 60 scenes of val VLN
9600.., the recogniser's calibration frames of 2026-12-22d; used seeds, a diagnostic), the
shipped recogniser. Nothing is chosen on it.
"""

import json
import sys

import numpy as np
import torch

from sparkd.models.room_net import RoomRecogniser, room_input
from sparkd.train.room_net import gen_room_data

torch.set_num_threads(1)
out = sys.argv[1]
scenes = int(sys.argv[2]) if len(sys.argv) > 2 else 60
poses = int(sys.argv[3]) if len(sys.argv) > 3 else 40
offset = int(sys.argv[4]) if len(sys.argv) > 4 else 9600
rec = RoomRecogniser.load()
data = gen_room_data("val", scenes, poses, seed_offset=offset)
n = len(data["lab"])
with torch.inference_mode():
    p = torch.cat(
        [
            torch.softmax(
                rec.net(room_input(data["rgb"][k : k + 256], data["depth"][k : k + 256], rec.cfg)),
                1,
            )
            for k in range(0, n, 256)
        ]
    ).numpy()  # (N, K, g, g)
p = p.transpose(0, 2, 3, 1)  # (N, g, g, K)
lab = data["lab"].astype(np.int64)
labels = rec.cfg.labels
K = len(labels)
rng = np.random.default_rng(0)
ms = (1, 3, 10, 30)
hits = {m: [] for m in ms}
per_kind = {m: {k: [] for k in range(K)} for m in ms}
share_true, share_other = [], []  # pooled P(named) of a room of that kind / of another kind
block_hits = []
for s in range(n // poses):
    fr = np.arange(s * poses, (s + 1) * poses)
    for k in range(K):
        shows = [f for f in fr if (lab[f] == k).sum() >= 3]  # frames with >= 3 blocks of it
        if not shows:
            continue
        m_blocks = lab[fr] == k
        block_hits.append(float((p[fr][m_blocks].argmax(-1) == k).mean()))
        for m in ms:
            if len(shows) < m:
                continue
            pick = rng.choice(shows, size=m, replace=False)
            pooled = sum(p[f][lab[f] == k].sum(0) for f in pick)  # (K,)
            hits[m].append(int(pooled.argmax() == k))
            per_kind[m][k].append(int(pooled.argmax() == k))
            if m == 10:
                share = pooled / pooled.sum()
                share_true.append(float(share[k]))
                share_other += [float(share[j]) for j in range(K) if j != k]
res = {
    "frames": n, "scenes": n // poses, "block_accuracy_of_these_rooms": float(np.mean(block_hits)),
    "pooled_room_accuracy": {str(m): {"rooms": len(hits[m]), "acc": float(np.mean(hits[m]))} for m in ms},
    "per_kind_m10": {labels[k]: [len(v), float(np.mean(v)) if v else None] for k, v in per_kind[10].items()},
    "m10_share_named_if_true_p10_p50": [float(np.percentile(share_true, 10)), float(np.median(share_true))],
    "m10_share_named_if_other_p90_p99": [float(np.percentile(share_other, 90)), float(np.percentile(share_other, 99))],
}  # fmt: skip
print(json.dumps(res, indent=1))
with open(out, "w") as f:
    json.dump(res, f, indent=1)
