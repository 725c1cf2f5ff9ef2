"""Planner S1 training (eq. 16) on expert trajectories with point goals (10 % no-goal).

Augmentation: left-right mirroring (image flipped, y and yaw of goal and trajectory negated).
A motion-aware planner (`PlannerConfig(motion=True)`) also gets each sample's previous sample of
the same episode (0.5 s earlier) as its previous depth frame and the odometry between the two,
mirrored with it — the critic's recipe (`sparkd.train.critic`).
"""

from __future__ import annotations

import dataclasses
import logging
from pathlib import Path
from typing import Any, cast

import numpy as np
import torch

from sparkd.models.obs import depth_channel, ego_motion, goal_features, rgbd_tensor
from sparkd.models.planner import (
    NONE,
    POINT,
    FlowPlanner,
    FlowPlannerNet,
    Motion,
    PlannerConfig,
    with_motion,
)
from sparkd.train.common import fit, metadata, setup, state_file
from sparkd.train.critic import previous_index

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


def motion_batch(data: dict[str, np.ndarray], idx: np.ndarray, flip: np.ndarray) -> Motion:
    """(previous depth (B,1,64,64), ego-motion (B,3)) of the samples `idx`, mirrored where flip;
    `data["prev"]` from `previous_index`."""
    prev = data["prev"][idx]
    depth = depth_channel(data["depth"][prev].astype(np.float32))
    ego = torch.as_tensor(ego_motion(data["pose"][idx], data["pose"][prev]), dtype=torch.float32)
    f = torch.as_tensor(flip)
    depth = torch.where(f[:, None, None, None], depth.flip(-1), depth)
    ego = torch.where(f[:, None], ego * torch.tensor([1.0, -1.0, -1.0]), ego)
    return depth, ego


def point_loss(
    net: FlowPlannerNet, data: dict[str, np.ndarray], rng: np.random.Generator, batch: int
) -> torch.Tensor:
    idx = rng.integers(len(data["t"]), size=batch)
    flip = rng.random(batch) < 0.5
    rgbd, goal, traj = obs_batch(data, idx, flip)
    motion = motion_batch(data, idx, flip) if net.cfg.motion else None
    modality = torch.where(torch.as_tensor(rng.random(batch) < 0.1), NONE, POINT)
    return net.loss(rgbd, traj, modality, point=goal_features(goal), motion=motion)


def concat(parts: list[dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """One training set from several data files; episode ids are renumbered so that they stay
    distinct across files (a motion-aware planner pairs each sample with its predecessor)."""
    keys = ["rgb", "depth", "goal", "traj", "t"]
    out = {k: np.concatenate([p[k] for p in parts]) for k in keys}
    if all("episode" in p and "pose" in p for p in parts):
        base, eps = 0, []
        for p in parts:
            e = np.asarray(p["episode"], dtype=np.int64)
            eps.append(e - e.min() + base if len(e) else e)
            base = int(eps[-1].max()) + 1 if len(e) else base
        out["episode"] = np.concatenate(eps)
        out["pose"] = np.concatenate([p["pose"] for p in parts])
    return out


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
    motion: bool = False,
) -> dict[str, Any]:
    """`init`: a planner checkpoint folder to fine-tune from ("" = the shipped one); `motion`:
    widen it to the motion input first (`with_motion`; needs `episode` and `pose` in `data`)."""
    rng = setup(seed)
    if init is not None:
        net = cast(FlowPlannerNet, FlowPlanner.load(init or None).net)
        if motion and not net.cfg.motion:
            net = with_motion(net)
        net.requires_grad_(True)
    else:
        base = cfg or PlannerConfig()
        net = FlowPlannerNet(dataclasses.replace(base, motion=base.motion or motion))
    if net.cfg.motion:
        missing = {"episode", "pose"} - set(data)
        if missing:
            raise ValueError(f"a motion-aware planner needs {sorted(missing)} in its data")
        data = {**data, "prev": previous_index(data)}
    stats = fit(
        {"planner": net},
        lambda _s: point_loss(net, data, rng, batch),
        steps=steps,
        lr=lr,
        state_path=state_file(out, state_dir),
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
