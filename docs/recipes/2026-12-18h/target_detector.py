"""An offline look at a dedicated target detector (not shipped, nothing in sparkd uses it).

.venv/bin/python docs/recipes/2026-12-18h/target_detector.py [STEPS [OUT.pt]]

A small FiLM-conditioned CNN over the current RGB-D frame, queried by the target's colour and
name, says "not visible" or where the target is (left / ahead / right), in the labels' sense
(camera cone, < 5 m, line of sight; `reasoning_labels`). Trained on the TRAIN split's VLN expert
samples (`data/distill/vln_expert.npz` but its last 5 % of episodes), the first DAgger half
(`data/vln_dagger/d_6000.npz`, on-policy states) and the contrast pairs; held out: those last
5 % of expert episodes and the whole second DAgger half (`d_6050.npz`, 50 train episodes the
detector never saw). Prints precision / recall of "visible" and side accuracy, beside the VLM's
own answers on the same held-out states where the file has them (`own`).
"""

import re
import sys
import time

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from sparkd.sim.instructions import COLOR_WORDS, OBJECT_WORDS

torch.manual_seed(0)
torch.set_num_threads(2)
COLORS = sorted(COLOR_WORDS)
NAMES = sorted(OBJECT_WORDS)
TARGET_RE = re.compile(r"target (.+?) (not visible|visible (left|ahead|right))")
CLASSES = ["none", "left", "ahead", "right"]


def parse(answer: str) -> tuple[int, int, int]:
    m = TARGET_RE.search(answer)
    assert m, answer
    words = m.group(1).split()
    color = COLORS.index(words[0]) if words[0] in COLORS else len(COLORS)
    name = NAMES.index(words[-1]) if words[-1] in NAMES else len(NAMES)
    cls = 0 if m.group(2) == "not visible" else CLASSES.index(m.group(3))
    return color, name, cls


def load(path: str, keep=None):  # type: ignore[no-untyped-def]
    d = np.load(path)
    idx = np.arange(len(d["answer"])) if keep is None else keep(d)
    lab = np.array([parse(a) for a in d["answer"][idx]])
    own = (
        np.array([parse(a)[2] if TARGET_RE.search(a) else -1 for a in d["own"][idx]])
        if "own" in d.files
        else None
    )
    return d["rgb"][idx], d["depth"][idx].astype(np.float32), lab, own


def split_last(frac: float, held: bool):  # type: ignore[no-untyped-def]
    def keep(d):  # type: ignore[no-untyped-def]
        ep = d["episode"]
        cut = np.quantile(np.unique(ep), 1 - frac)
        return np.flatnonzero(ep > cut if held else ep <= cut)

    return keep


class Detector(nn.Module):
    def __init__(self, width: tuple[int, ...] = (32, 64, 96, 128)) -> None:
        super().__init__()
        self.convs = nn.ModuleList()
        c = 4
        for w in width:
            self.convs.append(nn.Conv2d(c, w, 3, stride=2 if w != width[-1] else 1, padding=1))
            c = w
        self.color = nn.Embedding(len(COLORS) + 1, 32)
        self.name = nn.Embedding(len(NAMES) + 1, 32)
        self.film = nn.ModuleList(nn.Linear(64, 2 * w) for w in width)
        self.head = nn.Sequential(nn.Linear(c * 8, 128), nn.GELU(), nn.Linear(128, len(CLASSES)))

    def forward(self, rgbd: torch.Tensor, color: torch.Tensor, name: torch.Tensor) -> torch.Tensor:
        q = torch.cat([self.color(color), self.name(name)], -1)
        x = rgbd
        for conv, film in zip(self.convs, self.film, strict=True):
            g, b = film(q).chunk(2, -1)
            x = F.gelu(conv(x) * (1 + g[:, :, None, None]) + b[:, :, None, None])
        cols = x.mean(dim=2)  # (B, C, 8): keep the horizontal layout (where it is)
        return self.head(cols.flatten(1))  # type: ignore[no-any-return]


def tensor(rgb: np.ndarray, depth: np.ndarray) -> torch.Tensor:
    x = torch.from_numpy(rgb).float().permute(0, 3, 1, 2) / 255.0
    d = torch.from_numpy(np.clip(depth, 0, 5) / 5.0)[:, None]
    return torch.cat([x, d], 1)


def report(name: str, pred: np.ndarray, lab: np.ndarray) -> str:
    vis_p, vis_l = pred > 0, lab > 0
    tp = float((vis_p & vis_l).sum())
    prec = tp / max(1.0, float(vis_p.sum()))
    rec = tp / max(1.0, float(vis_l.sum()))
    side = float((pred[vis_p & vis_l] == lab[vis_p & vis_l]).mean()) if tp else float("nan")
    return (f"{name}: n {len(lab)}, visible in labels {int(vis_l.sum())}; precision {prec:.2f}, "
            f"recall {rec:.2f}, side right when both say visible {side:.2f}")  # fmt: skip


if __name__ == "__main__":
    STEPS = int(sys.argv[1]) if len(sys.argv) > 1 else 3000
    OUT = sys.argv[2] if len(sys.argv) > 2 else None  # the trained weights (torch state dict)
    t0 = time.monotonic()
    parts = [
        load("data/distill/vln_expert.npz", split_last(0.05, held=False)),
        load("data/vln_dagger/d_6000.npz"),
        load("data/vln_dagger/contrast.npz", split_last(0.05, held=False)),
    ]
    rgb = np.concatenate([p[0] for p in parts])
    depth = np.concatenate([p[1] for p in parts])
    lab = np.concatenate([p[2] for p in parts])
    held = {
        "expert states (held-out 5 % of episodes)": load(
            "data/distill/vln_expert.npz", split_last(0.05, held=True)
        ),
        "on-policy states (d_6050, unseen episodes)": load("data/vln_dagger/d_6050.npz"),
    }
    print(
        f"train {len(lab)} samples, {int((lab[:, 2] > 0).sum())} visible; loaded in {time.monotonic() - t0:.0f} s"
    )
    net = Detector()
    opt = torch.optim.AdamW(net.parameters(), lr=2e-3, weight_decay=1e-4)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=2e-3, total_steps=STEPS)
    rng = np.random.default_rng(0)
    for step in range(STEPS):
        i = rng.integers(0, len(lab), 64)
        x = tensor(rgb[i], depth[i])
        if rng.random() < 0.5:  # mirror: left <-> right
            x = x.flip(-1)
            y = torch.from_numpy(
                np.where(lab[i, 2] == 1, 3, np.where(lab[i, 2] == 3, 1, lab[i, 2]))
            )
        else:
            y = torch.from_numpy(lab[i, 2])
        logits = net(x, torch.from_numpy(lab[i, 0]), torch.from_numpy(lab[i, 1]))
        loss = F.cross_entropy(logits, y)
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
        if step % 500 == 0 or step == STEPS - 1:
            print(f"step {step} loss {loss.item():.3f} ({time.monotonic() - t0:.0f} s)", flush=True)
    net.eval()
    if OUT:
        torch.save(net.state_dict(), OUT)
    print(f"params {sum(p.numel() for p in net.parameters())}")
    with torch.inference_mode():
        for name, (r, d, lb, own) in held.items():
            pred = np.concatenate([
                net(tensor(r[k : k + 256], d[k : k + 256]), torch.from_numpy(lb[k : k + 256, 0]),
                    torch.from_numpy(lb[k : k + 256, 1])).argmax(-1).numpy()
                for k in range(0, len(lb), 256)
            ])  # fmt: skip
            print(report("detector, " + name, pred, lb[:, 2]))
            if own is not None:
                ok = own >= 0
                print(report("the VLM's own answers, " + name, own[ok], lb[ok, 2]))
    print(f"total {time.monotonic() - t0:.0f} s")
