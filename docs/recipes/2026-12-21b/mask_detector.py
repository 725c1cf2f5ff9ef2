"""python docs/recipes/2026-12-21b/mask_detector.py TRAIN.npz[,MORE.npz] HELD.npz STEPS OUT.pt [INIT.pt]

The pixel detector of 2026-12-21 (`docs/recipes/2026-12-21/pixel_detector.py`, query-conditioned
FiLM CNN) with a third head: **where** in the frame the queried target is, as a 16×16 grid of
4×4-pixel blocks (a block is the target's when ≥ MIN_BLOCK_PX of its 16 pixels show it, from
`gen`'s `mask`). The block head reads the stride-4 features and the final ones upsampled, so a
block's depth places the target on the robot's map (`mask_seek.py`); the 8 column bins place it
only at a bin's median depth, which is often a nearer object. Initialised from the committed
detector (docs/results/candidates_2026-12-21/pixel_detector), all heads trained together
(BCE; the block loss weighted up on the rare positive blocks), horizontal mirror augmentation.
Prints the held-out (val scenes) precision / recall of "visible" and of the blocks, and the
median error of the target's nearest depth read through the predicted blocks.
With INIT, training goes on from that MaskDetector checkpoint (e.g. on `gen ... hard` data,
whose near-miss queries are the detector's closed-loop false stops: an orange couch for the
orange bench). THREADS (env, default 1) sets torch's threads.
A diagnostic toward the reasoner's perception, not shipped.
"""

import importlib.util
import sys
import time

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn


def _module(name: str, path: str):  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
    spec.loader.exec_module(mod)  # type: ignore[union-attr]
    return mod


pd = _module("pixel_detector", "docs/recipes/2026-12-21/pixel_detector.py")
BASE = "docs/results/candidates_2026-12-21/pixel_detector/model.safetensors"
GRID, BLOCK, MIN_BLOCK_PX = 16, 4, 3
POS_WEIGHT = 5.0


class MaskDetector(pd.PixelDetector):
    def __init__(self) -> None:
        super().__init__()
        self.block_head = nn.Sequential(
            nn.Conv2d(64 + 128, 48, 3, padding=1), nn.GELU(), nn.Conv2d(48, 1, 1)
        )

    def forward(  # type: ignore[override]
        self, rgbd: torch.Tensor, color: torch.Tensor, name: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """-> visible logit (B,), column-bin logits (B, 8), block logits (B, 16, 16)."""
        q = torch.cat([self.color(color), self.name(name)], -1)
        x, feats = rgbd, []
        for conv, film in zip(self.convs, self.film, strict=True):
            g, b = film(q).chunk(2, -1)
            x = F.gelu(conv(x) * (1 + g[:, :, None, None]) + b[:, :, None, None])
            feats.append(x)
        cols = x.amax(dim=2)  # (B, C, 8)
        bins = self.bin_head(cols)[:, 0]
        vis = self.vis_head(torch.cat([cols.amax(-1), cols.mean(-1)], -1))[:, 0]
        up = F.interpolate(x, scale_factor=2, mode="nearest")  # (B, 128, 16, 16)
        blocks = self.block_head(torch.cat([feats[1], up], 1))[:, 0]
        return vis, bins, blocks


def load_mask_detector(path: str) -> MaskDetector:
    return pd.load_detector(path, MaskDetector)  # type: ignore[no-any-return]


def block_labels(mask_bits: np.ndarray, h: int = 64, w: int = 64) -> np.ndarray:
    """Packed pixel masks (N, bytes) -> bool (N, 16, 16) target blocks."""
    m = np.unpackbits(mask_bits, axis=1)[:, : h * w].reshape(-1, GRID, BLOCK, GRID, BLOCK)
    return m.sum(axis=(2, 4)) >= MIN_BLOCK_PX  # type: ignore[no-any-return]


def nearest_depth(depth: np.ndarray, blocks: np.ndarray) -> float:
    """The median depth of the nearest target block (inf without any): depth (64, 64)."""
    d = np.median(depth.reshape(GRID, BLOCK, GRID, BLOCK).transpose(0, 2, 1, 3).reshape(GRID, GRID, -1), -1)
    return float(d[blocks].min()) if blocks.any() else float("inf")


def evaluate(net: MaskDetector, d) -> str:  # type: ignore[no-untyped-def]
    vp, bp = [], []
    with torch.inference_mode():
        for k in range(0, len(d["vis"]), 512):
            v, _, bl = net(pd.tensor(d["rgb"][k : k + 512], d["depth"][k : k + 512]),
                           torch.from_numpy(d["color"][k : k + 512]), torch.from_numpy(d["name"][k : k + 512]))  # fmt: skip
            vp.append(torch.sigmoid(v).numpy())
            bp.append(torch.sigmoid(bl).numpy())
    p, lab = np.concatenate(vp) > 0.5, d["vis"].astype(bool)
    tp = float((p & lab).sum())
    blk, blab = np.concatenate(bp) > 0.5, d["blocks"]
    btp = float((blk & blab).sum())
    errs = []
    for i in np.flatnonzero(p & lab):
        dep = d["depth"][i].astype(np.float32)
        a, b = nearest_depth(dep, blk[i]), nearest_depth(dep, blab[i])
        if np.isfinite(a) and np.isfinite(b):
            errs.append(abs(a - b))
    return (f"visible precision {tp / max(1.0, float(p.sum())):.3f} recall {tp / max(1.0, float(lab.sum())):.3f}; "
            f"blocks precision {btp / max(1.0, float(blk.sum())):.3f} recall {btp / max(1.0, float(blab.sum())):.3f}; "
            f"nearest target depth |error| median {np.median(errs):.2f} m, p90 {np.percentile(errs, 90):.2f} m "
            f"({len(errs)} true detections)")  # fmt: skip


def train(train_path: str, held_path: str, steps: int, out: str, init: str | None = None) -> None:
    torch.manual_seed(0)
    t0 = time.monotonic()
    parts = [dict(np.load(f)) for f in train_path.split(",")]
    d = {k: np.concatenate([z[k] for z in parts]) for k in parts[0]}
    h = dict(np.load(held_path))
    for z in (d, h):
        z["bins"] = pd.head_bins(z["bins"])
        z["blocks"] = block_labels(z["mask"])
    print(f"train {len(d['vis'])}, held {len(h['vis'])}; positive blocks {d['blocks'].mean():.4f}", flush=True)
    net = MaskDetector()
    from safetensors.torch import load_file

    if init:  # a MaskDetector checkpoint (.pt) to go on from
        net.load_state_dict(torch.load(init, weights_only=True))
        print("initialised from", init, flush=True)
    else:
        missing = net.load_state_dict(load_file(BASE), strict=False)
        print("initialised from", BASE, "new:", missing.missing_keys, flush=True)
    print("held-out before:", evaluate(net.eval(), h), flush=True)
    net.train()
    opt = torch.optim.AdamW(net.parameters(), lr=1e-3, weight_decay=1e-4)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=1e-3, total_steps=steps)
    rng = np.random.default_rng(1)
    pw = torch.tensor(POS_WEIGHT)
    for step in range(steps):
        i = rng.integers(0, len(d["vis"]), 64)
        x = pd.tensor(d["rgb"][i], d["depth"][i])
        y_bins = torch.from_numpy(d["bins"][i].astype(np.float32))
        y_blk = torch.from_numpy(d["blocks"][i].astype(np.float32))
        if rng.random() < 0.5:
            x, y_bins, y_blk = x.flip(-1), y_bins.flip(-1), y_blk.flip(-1)
        v, b, bl = net(x, torch.from_numpy(d["color"][i]), torch.from_numpy(d["name"][i]))
        loss = F.binary_cross_entropy_with_logits(v, torch.from_numpy(d["vis"][i].astype(np.float32)))
        loss = loss + F.binary_cross_entropy_with_logits(b, y_bins)
        loss = loss + F.binary_cross_entropy_with_logits(bl, y_blk, pos_weight=pw)
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
        if step % 200 == 0 or step == steps - 1:
            print(f"step {step} loss {loss.item():.3f} ({time.monotonic() - t0:.0f} s)", flush=True)
    net.eval()
    torch.save(net.state_dict(), out)
    print("held-out:", evaluate(net, h))
    print(f"total {time.monotonic() - t0:.0f} s")


if __name__ == "__main__":
    torch.set_num_threads(int(__import__("os").environ.get("THREADS", "1")))
    train(sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5] if len(sys.argv) > 5 else None)
