"""python docs/recipes/2026-12-21/pixel_detector.py gen SPLIT SCENES POSES OUT.npz [OFFSET [hard]]
   python docs/recipes/2026-12-21/pixel_detector.py train TRAIN.npz HELD.npz STEPS OUT.pt

A target detector supervised by **what the camera shows** (`SceneRenderer.render_with_ids`), not
by the reasoning labels' geometric test (which says "visible" for a target hidden behind a person
or a low desk, and "not visible" for one 6 m away in plain view or half inside the frame).

`gen`: random poses (uniform over the traversable space, uniform yaw) in the scenes of SCENES
episodes of SPLIT (their scene kind and seed), 0–3 pedestrians at random free places within 6 m,
the 64×64 RGB-D frame of `World.observe`'s camera and the per-pixel object ids. Per pose one
query (colour + name): half of the time an object that shows ≥ MIN_PX pixels, else a label drawn
from the scene's objects or the vocabulary (mostly absent: hard negatives of the same name or
colour; with `hard` (added 2026-12-21b), 30 % of the poses instead get a shown object's colour
with another name or its name with another colour, not shown). Labels: `vis` (≥ MIN_PX pixels of objects with that label), `bins`, 16 column bins
holding ≥ 2 of those pixels, and (added 2026-12-21b) `mask`, those pixels (bit-packed,
`np.unpackbits(...)[:h*w]`). Until 2026-12-21b the rng was seeded with Python's per-process
`hash(split)`, so the 2026-12-21 poses cannot be drawn again; it is `zlib.crc32` now.

`train`: the FiLM CNN of 2026-12-18h with a per-column head: 8 bin logits + 1 "visible" logit
(BCE), horizontal mirror augmentation. Prints precision / recall of "visible" and bin accuracy on
HELD (a different split's scenes). A diagnostic toward the VLM's perception, not shipped.
"""

import sys
import time
import zlib

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from sparkd.sim.config import SimSettings
from sparkd.sim.episodes import make_episodes
from sparkd.sim.instructions import COLOR_WORDS, OBJECT_WORDS
from sparkd.sim.scenes import make_scene

COLORS = sorted(COLOR_WORDS)
NAMES = sorted(OBJECT_WORDS)
MIN_PX = 6
BINS = 16  # column bins of the labels
OUT_BINS = 8  # column bins of the detector's head (pairs of label bins)
PED_RADIUS = 0.3


def gen(split: str, scenes: int, poses: int, out: str, offset: int = 0, hard: bool = False) -> None:
    sim = SimSettings()
    rng = np.random.default_rng([17, offset, scenes, poses, zlib.crc32(split.encode()) % 1000])
    rgbs, depths, qc, qn, vis, bins, npx, masks = [], [], [], [], [], [], [], []
    t0 = time.monotonic()
    done = set()
    for k, spec in enumerate(make_episodes("vln", split, scenes, seed_offset=offset)):
        if (spec.scene_kind, spec.scene_seed) in done:
            continue
        done.add((spec.scene_kind, spec.scene_seed))
        scene = make_scene(spec.scene_kind, spec.scene_seed, sim)
        ren = scene.renderer()
        cells = scene.cell_to_world(np.argwhere(scene.traversable))
        labels = sorted(
            {o.label for o in scene.objects if o.color in COLOR_WORDS and o.name in OBJECT_WORDS}
        )
        for _ in range(poses):
            xy = cells[rng.integers(len(cells))]
            yaw = rng.uniform(-np.pi, np.pi)
            peds = cells[rng.integers(len(cells), size=int(rng.integers(0, 4)))]
            peds = peds[(np.hypot(*(peds - xy).T) > 0.6) & (np.hypot(*(peds - xy).T) < 6.0)]
            rgb, depth, ids = ren.render_with_ids(np.array([*xy, yaw]), peds, PED_RADIUS,
                                                  sim.image_width, sim.image_height, sim.fov_deg)  # fmt: skip
            shown = {}
            for i, o in enumerate(scene.objects):
                c = int((ids == i).sum())
                if c >= MIN_PX and o.label in labels:
                    shown[o.label] = shown.get(o.label, 0) + c
            r = rng.random()
            if shown and r < 0.5:
                label = sorted(shown)[int(rng.integers(len(shown)))]
            elif hard and shown and r < 0.8:  # a shown object's colour or name, not shown
                c0, n0 = sorted(shown)[int(rng.integers(len(shown)))].split()
                near_miss = [f"{c0} {x}" for x in NAMES if x != n0] + [f"{x} {n0}" for x in COLORS if x != c0]
                near_miss = [q for q in near_miss if q not in shown]
                label = near_miss[int(rng.integers(len(near_miss)))]
            elif r < 0.8:
                label = labels[int(rng.integers(len(labels)))]
            else:  # a vocabulary label (often not in the scene)
                label = f"{COLORS[rng.integers(len(COLORS))]} {NAMES[rng.integers(len(NAMES))]}"
            mask = np.zeros(ids.shape, bool)
            for i, o in enumerate(scene.objects):
                if o.label == label:
                    mask |= ids == i
            c, n = label.split()
            rgbs.append(rgb)
            depths.append(depth.astype(np.float16))
            qc.append(COLORS.index(c))
            qn.append(NAMES.index(n))
            npx.append(int(mask.sum()))
            vis.append(int(mask.sum()) >= MIN_PX)
            bins.append(mask.reshape(ids.shape[0], BINS, -1).sum(axis=(0, 2)) >= 2)
            masks.append(np.packbits(mask))  # the target's pixels (2026-12-21b `mask_detector`)
        if k % 20 == 0:
            print(f"scene {k}/{scenes}: {len(vis)} samples, {np.mean(vis):.2f} visible "
                  f"({time.monotonic() - t0:.0f} s)", flush=True)  # fmt: skip
    np.savez_compressed(out, rgb=np.stack(rgbs), depth=np.stack(depths), color=np.array(qc),
                        name=np.array(qn), vis=np.array(vis), bins=np.stack(bins), px=np.array(npx), mask=np.stack(masks))  # fmt: skip
    print(f"{out}: {len(vis)} samples, {np.mean(vis):.3f} visible, {time.monotonic() - t0:.0f} s")


class PixelDetector(nn.Module):
    def __init__(self, width: tuple[int, ...] = (32, 64, 96, 128)) -> None:
        super().__init__()
        strides = (2, 2, 2, 1)  # 64 -> 8 columns
        self.convs = nn.ModuleList()
        c = 4
        for w, s in zip(width, strides, strict=True):
            self.convs.append(nn.Conv2d(c, w, 3, stride=s, padding=1))
            c = w
        self.color = nn.Embedding(len(COLORS), 32)
        self.name = nn.Embedding(len(NAMES), 32)
        self.film = nn.ModuleList(nn.Linear(64, 2 * w) for w in width)
        self.bin_head = nn.Conv1d(c, 1, 3, padding=1)
        self.vis_head = nn.Sequential(nn.Linear(2 * c, 128), nn.GELU(), nn.Linear(128, 1))

    def forward(
        self, rgbd: torch.Tensor, color: torch.Tensor, name: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        q = torch.cat([self.color(color), self.name(name)], -1)
        x = rgbd
        for conv, film in zip(self.convs, self.film, strict=True):
            g, b = film(q).chunk(2, -1)
            x = F.gelu(conv(x) * (1 + g[:, :, None, None]) + b[:, :, None, None])
        cols = x.amax(dim=2)  # (B, C, 8)
        bins = self.bin_head(cols)[:, 0]
        vis = self.vis_head(torch.cat([cols.amax(-1), cols.mean(-1)], -1))[:, 0]
        return vis, bins


def load_detector(path: str, cls: type = PixelDetector):  # type: ignore[no-untyped-def]
    """Weights from `train`'s OUT (.pt) or the committed .safetensors
    (docs/results/candidates_2026-12-21/pixel_detector), in eval mode; `cls` a subclass with its
    own heads (2026-12-21b `MaskDetector`)."""
    net = cls()
    if path.endswith(".safetensors"):
        from safetensors.torch import load_file

        net.load_state_dict(load_file(path))
    else:
        net.load_state_dict(torch.load(path, weights_only=True))
    return net.eval()


def head_bins(bins: np.ndarray) -> np.ndarray:
    return bins.reshape(len(bins), OUT_BINS, -1).any(-1)  # type: ignore[no-any-return]


def tensor(rgb: np.ndarray, depth: np.ndarray) -> torch.Tensor:
    x = torch.from_numpy(np.ascontiguousarray(rgb)).float().permute(0, 3, 1, 2) / 255.0
    d = torch.from_numpy(np.clip(depth.astype(np.float32), 0, 5) / 5.0)[:, None]
    return torch.cat([x, d], 1)


def evaluate(net: PixelDetector, d, thr: float = 0.5) -> str:  # type: ignore[no-untyped-def]
    vp, bp = [], []
    with torch.inference_mode():
        for k in range(0, len(d["vis"]), 512):
            v, b = net(tensor(d["rgb"][k : k + 512], d["depth"][k : k + 512]),
                       torch.from_numpy(d["color"][k : k + 512]), torch.from_numpy(d["name"][k : k + 512]))  # fmt: skip
            vp.append(torch.sigmoid(v).numpy())
            bp.append(b.argmax(-1).numpy())
    p, lab = np.concatenate(vp) > thr, d["vis"].astype(bool)
    tp = float((p & lab).sum())
    prec, rec = tp / max(1.0, float(p.sum())), tp / max(1.0, float(lab.sum()))
    best = np.concatenate(bp)
    both = p & lab
    hit = d["bins"][np.flatnonzero(both), best[both]].mean() if both.any() else float("nan")
    far = d["px"] < 3 * MIN_PX
    return (f"n {len(lab)}, visible {int(lab.sum())}; precision {prec:.3f}, recall {rec:.3f}; "
            f"best bin holds the target {hit:.3f}; recall on small targets (< {3 * MIN_PX} px) "
            f"{float((p & lab & far).sum()) / max(1.0, float((lab & far).sum())):.3f}")  # fmt: skip


def train(train_path: str, held_path: str, steps: int, out: str) -> None:
    torch.manual_seed(0)
    torch.set_num_threads(2)
    t0 = time.monotonic()
    d = dict(np.load(train_path))
    h = dict(np.load(held_path))
    for z in (d, h):
        z["bins"] = head_bins(z["bins"])
    print(
        f"train {len(d['vis'])} ({d['vis'].mean():.2f} visible), held {len(h['vis'])}", flush=True
    )
    net = PixelDetector()
    opt = torch.optim.AdamW(net.parameters(), lr=2e-3, weight_decay=1e-4)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=2e-3, total_steps=steps)
    rng = np.random.default_rng(0)
    for step in range(steps):
        i = rng.integers(0, len(d["vis"]), 64)
        x = tensor(d["rgb"][i], d["depth"][i])
        y_bins = torch.from_numpy(d["bins"][i].astype(np.float32))
        if rng.random() < 0.5:
            x, y_bins = x.flip(-1), y_bins.flip(-1)
        v, b = net(x, torch.from_numpy(d["color"][i]), torch.from_numpy(d["name"][i]))
        loss = F.binary_cross_entropy_with_logits(
            v, torch.from_numpy(d["vis"][i].astype(np.float32))
        )
        loss = loss + F.binary_cross_entropy_with_logits(b, y_bins)
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
        if step % 500 == 0 or step == steps - 1:
            print(f"step {step} loss {loss.item():.3f} ({time.monotonic() - t0:.0f} s)", flush=True)
    net.eval()
    torch.save(net.state_dict(), out)
    print(f"params {sum(p.numel() for p in net.parameters())}")
    print("held-out:", evaluate(net, h))
    print(f"total {time.monotonic() - t0:.0f} s")


if __name__ == "__main__":
    if sys.argv[1] == "gen":
        gen(
            sys.argv[2],
            int(sys.argv[3]),
            int(sys.argv[4]),
            sys.argv[5],
            int(sys.argv[6]) if len(sys.argv) > 6 else 0,
            len(sys.argv) > 7 and sys.argv[7] == "hard",
        )
    elif sys.argv[1] == "train":
        train(sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5])
    else:
        raise SystemExit("usage: pixel_detector.py gen|train ...")
