"""Safety-critic training: regress the privileged safety value of expert and perturbed candidates.

Targets come from `sparkd.train.data` (`cand`, `value`: `sparkd.models.critic.safety_value` on the
world's ESDF and constant-velocity pedestrians). Loss = MSE + a pairwise ranking term inside each
sample (what matters at run time is the argmax over one observation's candidates).
Augmentation: left-right mirroring. A motion-aware critic (`CriticConfig(motion=True)`) also gets
each sample's previous sample of the same episode (0.5 s earlier, `RECORD_EVERY` ticks) as its
previous depth frame and the odometry between the two (the sample itself, with zero motion, at an
episode's first sample).
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F

from sparkd.models.critic import CriticConfig, Motion, SafetyCritic, SafetyCriticNet
from sparkd.models.obs import depth_channel, ego_motion, rgbd_tensor
from sparkd.train.common import fit, metadata, setup, state_file

log = logging.getLogger(__name__)


def previous_index(data: dict[str, np.ndarray]) -> np.ndarray:
    """(S,) index of each sample's predecessor 0.5 s earlier in its episode (itself if none)."""
    from sparkd.train.data import RECORD_EVERY, history_index

    prev = history_index(data["episode"], 2)[:, 0]
    ok = data["t"] - data["t"][prev] == RECORD_EVERY
    return np.where(ok, prev, np.arange(len(prev)))


def critic_batch(
    data: dict[str, np.ndarray], idx: np.ndarray, flip: np.ndarray, motion: bool = False
) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, Motion | None]:
    rgbd = rgbd_tensor(data["rgb"][idx], data["depth"][idx].astype(np.float32))
    cand = torch.as_tensor(data["cand"][idx].astype(np.float32))  # (B, M, H, 3)
    value = torch.as_tensor(data["value"][idx])  # (B, M)
    f = torch.as_tensor(flip)
    rgbd = torch.where(f[:, None, None, None], rgbd.flip(-1), rgbd)
    cand = torch.where(f[:, None, None, None], cand * torch.tensor([1.0, -1.0, -1.0]), cand)
    mot: Motion | None = None
    if motion:
        prev = data["prev"][idx]
        depth = depth_channel(data["depth"][prev].astype(np.float32))  # (B, 1, S, S)
        ego = torch.as_tensor(
            ego_motion(data["pose"][idx], data["pose"][prev]), dtype=torch.float32
        )
        depth = torch.where(f[:, None, None, None], depth.flip(-1), depth)
        ego = torch.where(f[:, None], ego * torch.tensor([1.0, -1.0, -1.0]), ego)
        mot = (depth, ego)
    return rgbd, cand, value, mot


def batch_scores(
    net: SafetyCriticNet, rgbd: torch.Tensor, cand: torch.Tensor, motion: Motion | None
) -> torch.Tensor:
    """(B, M) critic scores of each sample's M candidates (B, M, H, 3), its frame encoded once."""
    b, m = cand.shape[:2]
    z = net.encode(rgbd, motion)  # (B, T, d)
    z = z[:, None].expand(-1, m, -1, -1).reshape(b * m, *z.shape[1:])
    return net.score(z, cand.reshape(b * m, *cand.shape[2:])).view(b, m)


def critic_loss(
    net: SafetyCriticNet, data: dict[str, np.ndarray], rng: np.random.Generator, batch: int
) -> torch.Tensor:
    idx = rng.integers(len(data["value"]), size=batch)
    rgbd, cand, value, motion = critic_batch(data, idx, rng.random(batch) < 0.5, net.cfg.motion)
    pred = batch_scores(net, rgbd, cand, motion)  # (B, M)
    mse = F.mse_loss(pred, value)
    diff_t = value[:, :, None] - value[:, None, :]  # (B, M, M)
    diff_p = pred[:, :, None] - pred[:, None, :]
    w = (diff_t.abs() > 0.2).float()
    rank = (F.softplus(-torch.sign(diff_t) * diff_p) * w).sum() / w.sum().clamp(min=1.0)
    return mse + 0.5 * rank


def selection_quality(
    net: SafetyCriticNet, data: dict[str, np.ndarray], n: int = 256
) -> dict[str, float]:
    """On held-out samples: mean target value of the argmax pick vs a random pick vs the best."""
    idx = np.arange(min(n, len(data["value"])))
    rgbd, cand, value, motion = critic_batch(data, idx, np.zeros(len(idx), bool), net.cfg.motion)
    b = value.shape[0]
    with torch.inference_mode():
        pred = batch_scores(net, rgbd, cand, motion)
    pick = value[torch.arange(b), pred.argmax(1)]
    return {
        "picked_value": float(pick.mean()),
        "random_value": float(value.mean()),
        "best_value": float(value.max(1).values.mean()),
        "picked_unsafe": float((pick < -1.0).float().mean()),
        "random_unsafe": float((value < -1.0).float().mean()),
    }


def train_critic(
    data: dict[str, np.ndarray],
    out: Path,
    *,
    steps: int = 1500,
    batch: int = 32,
    lr: float = 1e-3,
    seed: int = 0,
    resume: bool = False,
    state_dir: Path | None = None,
    cfg: CriticConfig | None = None,
    progress: bool = False,
    val: dict[str, np.ndarray] | None = None,
    data_meta: dict[str, Any] | None = None,
    init: str | None = None,
) -> dict[str, Any]:
    """`init`: a critic checkpoint folder to fine-tune from ("" = the shipped one)."""
    rng = setup(seed)
    if init is not None:
        net = SafetyCritic.load(init or None).net
        net.requires_grad_(True)
    else:
        net = SafetyCriticNet(cfg or CriticConfig())
    if net.cfg.motion:
        data = {**data, "prev": previous_index(data)}
        if val is not None:
            val = {**val, "prev": previous_index(val)}
    stats = fit(
        {"critic": net},
        lambda _s: critic_loss(net, data, rng, batch),
        steps=steps,
        lr=lr,
        state_path=state_file(out, state_dir),
        resume=resume,
        progress=progress,
        desc="critic",
    )
    if val is not None:
        stats["val"] = selection_quality(net, val)
    meta = metadata(
        model="critic",
        seed=seed,
        batch=batch,
        lr=lr,
        samples=len(data["value"]),
        data=data_meta,
        init=None if init is None else (init or "shipped"),
        **stats,
    )
    SafetyCritic(net).save(str(out), train_meta=meta)
    log.info("critic saved to %s: %s", out, stats)
    return meta
