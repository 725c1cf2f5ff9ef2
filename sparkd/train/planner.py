"""Planner S1 training (eq. 16) on expert trajectories with point goals (10 % no-goal).

Augmentation: left-right mirroring (image flipped, y and yaw of goal and trajectory negated).
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

import numpy as np
import torch

from sparkd.models.obs import goal_features, rgbd_tensor
from sparkd.models.planner import NONE, POINT, FlowPlanner, FlowPlannerNet, PlannerConfig
from sparkd.train.common import fit, metadata, setup

log = logging.getLogger(__name__)


def mirror_traj(traj: torch.Tensor) -> torch.Tensor:
    return traj * torch.tensor([1.0, -1.0, -1.0])


def obs_batch(
    data: dict[str, np.ndarray], idx: np.ndarray, flip: np.ndarray
) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """(rgbd (B,4,64,64), goal xy (B,2), traj (B,H,3)) with mirrored rows where flip."""
    rgbd = rgbd_tensor(data["rgb"][idx], data["depth"][idx].astype(np.float32))
    goal = torch.as_tensor(data["goal"][idx])
    traj = torch.as_tensor(data["traj"][idx])
    f = torch.as_tensor(flip)
    rgbd = torch.where(f[:, None, None, None], rgbd.flip(-1), rgbd)
    goal = torch.where(f[:, None], goal * torch.tensor([1.0, -1.0]), goal)
    traj = torch.where(f[:, None, None], mirror_traj(traj), traj)
    return rgbd, goal, traj


def point_loss(
    net: FlowPlannerNet, data: dict[str, np.ndarray], rng: np.random.Generator, batch: int
) -> torch.Tensor:
    idx = rng.integers(len(data["t"]), size=batch)
    rgbd, goal, traj = obs_batch(data, idx, rng.random(batch) < 0.5)
    modality = torch.where(torch.as_tensor(rng.random(batch) < 0.1), NONE, POINT)
    return net.loss(rgbd, traj, modality, point=goal_features(goal))


def concat(parts: list[dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    keys = ["rgb", "depth", "goal", "traj", "t"]
    return {k: np.concatenate([p[k] for p in parts]) for k in keys}


def train_planner(
    data: dict[str, np.ndarray],
    out: Path,
    *,
    steps: int = 3000,
    batch: int = 48,
    lr: float = 1e-3,
    seed: int = 0,
    resume: bool = False,
    state_dir: Path | None = None,
    cfg: PlannerConfig | None = None,
    progress: bool = False,
    data_meta: dict[str, Any] | None = None,
    init: str | None = None,
) -> dict[str, Any]:
    """`init`: a planner checkpoint folder to fine-tune from ("" = the shipped one)."""
    rng = setup(seed)
    if init is not None:
        net = FlowPlanner.load(init or None).net
        net.requires_grad_(True)
    else:
        net = FlowPlannerNet(cfg or PlannerConfig())
    stats = fit(
        {"planner": net},
        lambda _s: point_loss(net, data, rng, batch),
        steps=steps,
        lr=lr,
        state_path=(state_dir or out.parent) / f"{out.name}.state.safetensors",
        resume=resume,
        progress=progress,
        desc="planner",
        save_every=100,
    )
    meta = metadata(
        model="planner",
        seed=seed,
        batch=batch,
        lr=lr,
        samples=len(data["t"]),
        data=data_meta,
        init=None if init is None else (init or "shipped"),
        **stats,
    )
    FlowPlanner(net).save(str(out), train_meta=meta)
    log.info("planner saved to %s: %s", out, stats)
    return meta
