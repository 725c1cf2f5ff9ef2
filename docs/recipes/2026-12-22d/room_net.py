"""python docs/recipes/2026-12-22d/room_net.py gen|train|eval ...

A room-kind recogniser for the seek front-end (non-privileged at run time; trained on privileged
labels of the TRAIN split): a CNN over the 64×64 RGB-D frame that says, for each of the 16×16
4×4-pixel blocks, which kind of room (`ROOM_OBJECTS`' 12 labels) the surface it shows belongs to.
A block's label is the majority room of its pixels, each pixel back-projected to the floor plan
by its own depth (walls and people: no label; a surface outside every room box: no label).

  gen   SPLIT SCENES POSES OFFSET OUT.npz   random poses (as `sparkd train detector`'s) in the
                                            distinct scenes of VLN episodes OFFSET..
  train DATA.npz[,DATA2.npz] OUT.pt [STEPS] AdamW + one-cycle, CE over labelled blocks; HEIGHT=1:
                                            a fifth input channel, each pixel's height above
                                            the floor (the detector's `height_channel`)
  eval  MODEL.pt DATA.npz                   block accuracy, per-frame majority accuracy,
                                            P(named) calibration for the seeker's use
"""

import json
import math
import os
import sys
import time
import zlib

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from sparkd.sim.furniture import ROOM_OBJECTS
from sparkd.sim.render import PEDESTRIAN_ID, WALL_ID

LABELS = tuple(sorted(ROOM_OBJECTS))
GRID, BLOCK, MIN_PX = 16, 4, 6
DEPTH_MAX = 5.0


def pixel_rooms(scene, pose, depth, ids, fov_deg):  # type: ignore[no-untyped-def]
    """(h, w) room index per pixel (-1: none)."""
    h, w = depth.shape
    f = (w / 2) / math.tan(math.radians(fov_deg) / 2)
    u = (w / 2 - (np.arange(w) + 0.5)) / f
    d = depth.astype(np.float64)
    c, s = math.cos(pose[2]), math.sin(pose[2])
    x = pose[0] + c * d - s * d * u[None]
    y = pose[1] + s * d + c * d * u[None]
    out = np.full((h, w), -1, np.int64)
    for r in scene.rooms:
        k = LABELS.index(r.label) if r.label in LABELS else -1
        inside = (x >= r.xmin) & (x <= r.xmax) & (y >= r.ymin) & (y <= r.ymax)
        out[inside & (out < 0)] = k
    out[(ids == WALL_ID) | (ids == PEDESTRIAN_ID) | (d >= DEPTH_MAX - 0.05)] = -1
    return out


def block_labels(pr):  # type: ignore[no-untyped-def]
    b = pr.reshape(GRID, BLOCK, GRID, BLOCK).transpose(0, 2, 1, 3).reshape(GRID, GRID, -1)
    lab = np.full((GRID, GRID), -1, np.int64)
    for i in range(GRID):
        for j in range(GRID):
            v = b[i, j][b[i, j] >= 0]
            if len(v) >= MIN_PX:
                lab[i, j] = np.bincount(v).argmax()
    return lab


def gen(split, scenes, poses, offset, out):  # type: ignore[no-untyped-def]
    from sparkd.sim.config import SimSettings
    from sparkd.sim.episodes import make_episodes
    from sparkd.sim.scenes import make_scene

    assert split in ("train", "val")
    sim = SimSettings()
    rng = np.random.default_rng([23, offset, scenes, poses, zlib.crc32(split.encode()) % 1000])
    seen = set()
    rgbs, depths, labs, kinds = [], [], [], []
    t0 = time.monotonic()
    for i, spec in enumerate(make_episodes("vln", split, scenes, seed_offset=offset)):
        key = (spec.scene_kind, spec.scene_seed)
        if key in seen:
            continue
        seen.add(key)
        sc = make_scene(spec.scene_kind, spec.scene_seed, sim)
        ren = sc.renderer()
        cells = sc.cell_to_world(np.argwhere(sc.traversable))
        for _ in range(poses):
            xy = cells[rng.integers(len(cells))]
            yaw = rng.uniform(-np.pi, np.pi)
            peds = cells[rng.integers(len(cells), size=int(rng.integers(0, 4)))]
            dist = np.hypot(*(peds - xy).T)
            peds = peds[(dist > 0.6) & (dist < 6.0)]
            pose = np.array([*xy, yaw])
            rgb, depth, ids = ren.render_with_ids(pose, peds, 0.3, sim.image_width, sim.image_height, sim.fov_deg)
            rgbs.append(rgb)
            depths.append(depth.astype(np.float16))
            labs.append(block_labels(pixel_rooms(sc, pose, depth, ids, sim.fov_deg)).astype(np.int8))
            kinds.append(spec.scene_kind)
        if (i + 1) % 20 == 0:
            print(f"gen {i + 1}/{scenes} episodes, {len(rgbs)} frames ({time.monotonic() - t0:.0f} s)", flush=True)
    np.savez_compressed(out, rgb=np.stack(rgbs), depth=np.stack(depths), lab=np.stack(labs), kind=np.array(kinds))
    print(f"wrote {out}: {len(rgbs)} frames from {len(seen)} scenes in {time.monotonic() - t0:.0f} s")


class RoomNet(nn.Module):
    def __init__(self, width=(32, 64, 96, 128), n=len(LABELS), height=False):  # type: ignore[no-untyped-def]
        super().__init__()
        self.height = height
        self.convs = nn.ModuleList()
        c = 5 if height else 4
        for w, s in zip(width, (2, 2, 2, 1), strict=True):
            self.convs.append(nn.Conv2d(c, w, 3, stride=s, padding=1))
            c = w
        self.ctx = nn.Sequential(nn.Linear(c, c), nn.GELU())
        self.head = nn.Sequential(nn.Conv2d(width[1] + c, 64, 3, padding=1), nn.GELU(), nn.Conv2d(64, n, 1))

    def forward(self, x):  # type: ignore[no-untyped-def]
        feats = []
        for conv in self.convs:
            x = F.gelu(conv(x))
            feats.append(x)
        g = self.ctx(x.mean((2, 3)))[:, :, None, None]
        top = F.interpolate(x + g, scale_factor=2, mode="nearest")  # 8 -> 16
        return self.head(torch.cat([feats[1], top], 1))  # (B, n, 16, 16)


def net_input(rgb, depth, height=False):  # type: ignore[no-untyped-def]
    r = torch.as_tensor(np.asarray(rgb), dtype=torch.float32) / 255.0
    d = torch.as_tensor(np.asarray(depth, np.float32)).clamp(0, DEPTH_MAX) / DEPTH_MAX
    if r.dim() == 3:
        r, d = r[None], d[None]
    x = torch.cat([r.permute(0, 3, 1, 2), d[:, None]], 1)
    if height:
        from sparkd.models.detector import height_channel

        z = height_channel(np.asarray(depth, np.float32).reshape(d.shape), 1.0, 90.0)
        x = torch.cat([x, torch.from_numpy(z)[:, None]], 1)
    return x


def train(data, out, steps=3000):  # type: ignore[no-untyped-def]
    torch.manual_seed(0)
    zs = [np.load(p) for p in data.split(",")]
    rgb = np.concatenate([z["rgb"] for z in zs])
    depth = np.concatenate([z["depth"] for z in zs])
    lab = torch.as_tensor(np.concatenate([z["lab"] for z in zs]).astype(np.int64))
    height = os.environ.get("HEIGHT") == "1"
    net = RoomNet(height=height)
    opt = torch.optim.AdamW(net.parameters(), 2e-3, weight_decay=1e-4)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, 2e-3, total_steps=steps)
    g = torch.Generator().manual_seed(0)
    t0 = time.monotonic()
    run = 0.0
    for step in range(steps):
        idx = torch.randint(len(lab), (64,), generator=g).numpy()
        x, y = net_input(rgb[idx], depth[idx], height), lab[idx]
        if step % 2:  # horizontal mirror
            x, y = x.flip(3), y.flip(2)
        loss = F.cross_entropy(net(x), y, ignore_index=-1)
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
        run = 0.98 * run + 0.02 * loss.item() if step else loss.item()
        if (step + 1) % 200 == 0:
            print(f"step {step + 1}/{steps} loss {run:.3f} ({time.monotonic() - t0:.0f} s)", flush=True)
    torch.save(net.state_dict(), out)
    with open(out + ".json", "w") as fh:
        json.dump(dict(height=height, steps=steps, frames=len(lab), data=data), fh)
    print(f"wrote {out} ({sum(p.numel() for p in net.parameters())} params) in {time.monotonic() - t0:.0f} s")


def load(path):  # type: ignore[no-untyped-def]
    cfg = json.load(open(path + ".json")) if os.path.exists(path + ".json") else {}
    net = RoomNet(height=cfg.get("height", False))
    if path.endswith(".safetensors"):  # the committed net B: docs/results/f3_val/2026-12-22d/
        from safetensors.torch import load_file

        net.load_state_dict(load_file(path))
    else:
        net.load_state_dict(torch.load(path, weights_only=True))
    return net.eval()


def evaluate(model, data):  # type: ignore[no-untyped-def]
    net = load(model)
    z = np.load(data)
    lab = z["lab"].astype(np.int64)
    probs = []
    with torch.no_grad():
        for i in range(0, len(lab), 256):
            x = net_input(z["rgb"][i : i + 256], z["depth"][i : i + 256], net.height)
            probs.append(net(x).softmax(1).numpy())
    p = np.concatenate(probs).transpose(0, 2, 3, 1)  # (N, 16, 16, K)
    m = lab >= 0
    pred = p.argmax(-1)
    print(f"block accuracy {100 * (pred[m] == lab[m]).mean():.1f} % over {m.sum()} labelled blocks")
    fr, n = 0, 0
    for k in range(len(lab)):
        if m[k].sum() == 0:
            continue
        n += 1
        fr += int(np.bincount(lab[k][m[k]]).argmax() == np.argmax(p[k][m[k]].sum(0)))
    print(f"frame majority accuracy {100 * fr / n:.1f} % over {n} frames")
    # calibration of P(label) on labelled blocks: bins of predicted prob for the true/false label
    pl = p[m]  # (M, K)
    y = lab[m]
    onehot = np.eye(len(LABELS))[y]
    for lo, hi in ((0, 0.05), (0.05, 0.2), (0.2, 0.5), (0.5, 0.8), (0.8, 0.95), (0.95, 1.01)):
        sel = (pl >= lo) & (pl < hi)
        print(f"P in [{lo:.2f}, {hi:.2f}): {sel.sum():7d} (block, label) pairs, true {100 * onehot[sel].mean():.1f} %")
    pt = pl[np.arange(len(y)), y]  # P of the true label
    print("P(true label) quantiles 1/5/10/25/50 %:", np.round(np.quantile(pt, [0.01, 0.05, 0.1, 0.25, 0.5]), 3).tolist())
    for thr in (0.5, 0.6, 0.7, 0.8, 0.9):
        sel = pl >= thr
        print(f"P >= {thr}: precision {100 * onehot[sel].mean():.1f} %, recall {100 * (onehot * sel).sum() / len(y):.1f} %")
    for k, name in enumerate(LABELS):
        s = y == k
        if s.sum():
            print(f"  {name:15s} {s.sum():6d} blocks, recall {100 * (pred[m][s] == k).mean():.1f} %")


if __name__ == "__main__":
    cmd = sys.argv[1]
    if cmd == "gen":
        gen(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]), sys.argv[6])
    elif cmd == "train":
        train(sys.argv[2], sys.argv[3], int(sys.argv[4]) if len(sys.argv) > 4 else 3000)
    elif cmd == "eval":
        evaluate(sys.argv[2], sys.argv[3])
    else:
        raise SystemExit(__doc__)
