"""Goal-agnostic safety critic C_ω(τ, z_obs) (SPARK-VLN eq. 18): scores candidate trajectories.

The critic sees only the egocentric RGB-D observation (its own small encoder -> z_obs tokens) and a
candidate trajectory; it never sees the goal. It is regressed on a NavDP-style safety value
computed with privileged state (the world's ESDF and constant-velocity pedestrian positions along
the trajectory), see `safety_value`:

    c_t   = min(ESDF(p_t), min_j |p_t - q_j(t)| - r_ped) - r_robot    (clearance at waypoint t, m)
    V     = -5 · mean_t[c_t < margin]                                   (unsafe fraction)
            + 0.5 · Σ_t clip(c_{t+1} - c_t, -0.5, 0.5)                  (moving away from danger)
            - 0.05 · mean_t |Δ²p_t| / dt²  - 0.2 · mean_t |Δyaw_t|    (smoothness)
            + 0.4 · min(path length, 3 m)                                 (motion, `motion_bonus`)

The motion term keeps the goal-agnostic critic from preferring to stand still (without it a
stationary candidate is always "safest" and the robot freezes); it is a function of the
trajectory alone, so it never needs the goal.

with margin = 0.15 m. τ* = argmax over the N_c candidates.

Pedestrian motion: V depends on where the pedestrians are *going*, which one frame cannot show.
With `CriticConfig.motion` the critic also sees the depth frame of `MOTION_GAP_S` earlier (a fifth
image channel) and the robot's own motion since then (odometry dx, dy, dyaw as one more context
token), so it can tell an approaching pedestrian from a receding one. Without a previous frame
(first plan of an episode) the current depth and zero motion stand in.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
from torch import nn

from sparkd.models.checkpoint import (
    config_from_dict,
    load_weights,
    read_config,
    resolve,
    save_checkpoint,
    set_eval,
)
from sparkd.models.layers import Block
from sparkd.models.obs import ObsEncoder, depth_channel, rgbd_tensor


@dataclass(frozen=True)
class CriticConfig:
    horizon: int = 12
    d: int = 64
    image_size: int = 64
    enc_channels: tuple[int, ...] = (16, 32, 48, 64)
    n_layers: int = 2
    n_heads: int = 4
    mlp_ratio: float = 2.0
    traj_scale: tuple[float, float, float] = (1.5, 1.5, 1.0)
    motion: bool = False  # previous depth frame + ego-motion input (module docstring)
    # the trajectory-only terms of V (smoothness, motion bonus) are computed exactly and added to
    # the network's output, which then learns only the observation-dependent safety part
    analytic_traj_terms: bool = False


# (previous depth (B, 1, S, S) in [0, 1], ego-motion (B, 3) robot-frame dx, dy (m), dyaw (rad))
Motion = tuple[torch.Tensor, torch.Tensor]


def traj_features(traj: torch.Tensor, scale: tuple[float, float, float]) -> torch.Tensor:
    """(B, H, 3) metric trajectory -> (B, H, 7): x, y (scaled), cos/sin yaw, step dx, dy, |step|."""
    xy = traj[..., :2]  # (B, H, 2)
    prev = torch.cat([torch.zeros_like(xy[:, :1]), xy[:, :-1]], dim=1)
    step = (xy - prev) / 0.5  # (B, H, 2) ~ unit at 2 m/s
    yaw = traj[..., 2]
    return torch.cat(
        [
            xy[..., 0:1] / scale[0],
            xy[..., 1:2] / scale[1],
            torch.cos(yaw)[..., None],
            torch.sin(yaw)[..., None],
            step,
            step.norm(dim=-1, keepdim=True),
        ],
        dim=-1,
    )


class SafetyCriticNet(nn.Module):
    def __init__(self, cfg: CriticConfig) -> None:
        super().__init__()
        self.cfg = cfg
        self.encoder = ObsEncoder(
            cfg.enc_channels, cfg.d, cfg.image_size, in_channels=5 if cfg.motion else 4
        )
        self.ego = nn.Linear(3, cfg.d) if cfg.motion else None
        self.traj_in = nn.Linear(7, cfg.d)
        self.pos = nn.Parameter(torch.zeros(1, cfg.horizon, cfg.d))
        self.blocks = nn.ModuleList(
            Block(cfg.d, cfg.n_heads, cfg.mlp_ratio, cross=True) for _ in range(cfg.n_layers)
        )
        self.ln_ctx = nn.LayerNorm(cfg.d)
        self.ln_f = nn.LayerNorm(cfg.d)
        self.head = nn.Sequential(nn.Linear(cfg.d, cfg.d), nn.GELU(), nn.Linear(cfg.d, 1))
        nn.init.normal_(self.pos, std=0.02)

    def encode(self, rgbd: torch.Tensor, motion: Motion | None = None) -> torch.Tensor:
        """rgbd (B, 4, S, S) [+ motion] -> context tokens (B, T_obs [+1], d)."""
        if self.ego is None:
            return self.ln_ctx(self.encoder(rgbd))  # (B, T_obs, d)
        if motion is None:  # no previous frame: "nothing moved"
            motion = (rgbd[:, 3:4], torch.zeros(rgbd.shape[0], 3))
        prev, ego = motion
        z = self.encoder(torch.cat([rgbd, prev.expand(rgbd.shape[0], -1, -1, -1)], dim=1))
        e = self.ego(ego.expand(rgbd.shape[0], -1) * torch.tensor([2.0, 2.0, 1.0]))  # (B, d)
        return self.ln_ctx(torch.cat([z, e[:, None]], dim=1))  # (B, T_obs + 1, d)

    def score(self, z_obs: torch.Tensor, traj: torch.Tensor) -> torch.Tensor:
        """z_obs (B or 1, T_obs, d), metric traj (B, H, 3) -> scores (B,)."""
        learned = self.learned_score(z_obs, traj)
        if self.cfg.analytic_traj_terms:
            return learned + trajectory_terms(traj)
        return learned

    def learned_score(self, z_obs: torch.Tensor, traj: torch.Tensor) -> torch.Tensor:
        """The network's own output (without the analytic trajectory terms): (B,)."""
        x = self.traj_in(traj_features(traj, self.cfg.traj_scale)) + self.pos  # (B, H, d)
        for blk in self.blocks:
            x = blk(x, blk.xattn.project_kv(z_obs))
        return self.head(self.ln_f(x).mean(dim=1)).squeeze(-1)  # (B,)

    def forward(
        self, rgbd: torch.Tensor, traj: torch.Tensor, motion: Motion | None = None
    ) -> torch.Tensor:
        return self.score(self.encode(rgbd, motion), traj)


class SafetyCritic:
    """Runtime wrapper: numpy in/out, inference mode."""

    name = "critic"

    def __init__(self, net: SafetyCriticNet) -> None:
        self.net = set_eval(net)
        self.cfg = net.cfg

    @classmethod
    def load(cls, path: str | None = None) -> SafetyCritic:
        ckpt = resolve(path, cls.name)
        if ckpt is None:
            return cls(SafetyCriticNet(CriticConfig()))
        net = SafetyCriticNet(config_from_dict(CriticConfig, read_config(ckpt)))
        load_weights(ckpt, net)
        return cls(net)

    def save(self, path: str, train_meta: dict[str, object] | None = None) -> None:
        save_checkpoint(path, self.net, self.cfg, train_meta=train_meta)

    @property
    def uses_motion(self) -> bool:
        return self.cfg.motion

    def motion_tensor(self, prev_depth: np.ndarray | None, ego: np.ndarray | None) -> Motion | None:
        """Numpy previous depth (h,w) m and ego-motion (3,) -> the network's motion input."""
        if not self.cfg.motion or prev_depth is None or ego is None:
            return None
        e = torch.from_numpy(np.asarray(ego, dtype=np.float32).reshape(1, 3))
        return depth_channel(prev_depth, self.cfg.image_size), e

    @torch.inference_mode()
    def score_tensor(
        self, rgbd: torch.Tensor, candidates: torch.Tensor, motion: Motion | None = None
    ) -> torch.Tensor:
        return self.net.score(self.net.encode(rgbd, motion), candidates)  # (Nc,)

    def score(
        self,
        rgb: np.ndarray,
        depth: np.ndarray,
        candidates: np.ndarray,
        prev_depth: np.ndarray | None = None,
        ego: np.ndarray | None = None,
    ) -> np.ndarray:
        """rgb uint8 (h,w,3), depth (h,w) m, candidates (Nc,H,3) robot frame -> (Nc,) float32.

        `prev_depth` (h,w) m of `MOTION_GAP_S` ago and `ego` = `obs.ego_motion(now, then)` feed a
        motion-aware critic (ignored by one without `motion`)."""
        rgbd = rgbd_tensor(rgb, depth, self.cfg.image_size)
        cands = torch.from_numpy(np.array(candidates, dtype=np.float32))
        motion = self.motion_tensor(prev_depth, ego)
        return self.score_tensor(rgbd, cands, motion).numpy().astype(np.float32)


def safety_value(
    traj_world: np.ndarray,  # (B, H, 3) world frame x, y, yaw
    esdf_at: np.ndarray,  # (B, H) ESDF (m) sampled at the waypoints
    peds: np.ndarray,  # (P, 4) x, y, vx, vy at plan time
    start_xy: np.ndarray,  # (2,) robot position at plan time
    *,
    dt: float = 0.25,
    ped_radius: float = 0.3,
    robot_radius: float = 0.25,
    margin: float = 0.15,
) -> np.ndarray:
    """The critic's regression target (module docstring), one value per trajectory: (B,)."""
    b, h, _ = traj_world.shape
    clear = esdf_at.astype(np.float64) - robot_radius  # (B, H)
    if len(peds):
        t = dt * np.arange(1, h + 1)  # (H,)
        q = peds[None, :, :2] + t[:, None, None] * peds[None, :, 2:4]  # (H, P, 2)
        d = np.linalg.norm(traj_world[:, :, None, :2] - q[None], axis=-1)  # (B, H, P)
        clear = np.minimum(clear, d.min(axis=-1) - ped_radius - robot_radius)
    unsafe = (clear < margin).mean(axis=1)  # (B,)
    progress = np.clip(np.diff(clear, axis=1), -0.5, 0.5).sum(axis=1)  # (B,)
    start = np.broadcast_to(np.asarray(start_xy, dtype=np.float64)[None, None], (b, 1, 2))
    xy = np.concatenate([start, traj_world[:, :, :2]], axis=1)  # (B, H+1, 2)
    accel = np.linalg.norm(np.diff(xy, n=2, axis=1), axis=-1).mean(axis=1) / dt**2  # (B,)
    dyaw = np.abs(np.angle(np.exp(1j * np.diff(traj_world[:, :, 2], axis=1)))).mean(axis=1)
    value = -5.0 * unsafe + 0.5 * progress - 0.05 * accel - 0.2 * dyaw
    return (value + motion_bonus(traj_world[:, :, :2] - start[:, :, :2][:, :1])).astype(np.float32)


def trajectory_terms(traj: torch.Tensor, dt: float = 0.25) -> torch.Tensor:
    """The terms of `safety_value` that depend on the robot-frame trajectory alone (start = the
    origin): -0.05 · mean |Δ²p| / dt² - 0.2 · mean |Δyaw| + `motion_bonus`. (B, H, 3) -> (B,)."""
    xy = torch.cat([torch.zeros_like(traj[:, :1, :2]), traj[..., :2]], dim=1)  # (B, H+1, 2)
    accel = torch.diff(xy, n=2, dim=1).norm(dim=-1).mean(dim=1) / dt**2
    dyaw = torch.diff(traj[..., 2], dim=1)
    dyaw = torch.atan2(torch.sin(dyaw), torch.cos(dyaw)).abs().mean(dim=1)
    length = torch.diff(xy, dim=1).norm(dim=-1).sum(dim=1)
    return -0.05 * accel - 0.2 * dyaw + 0.4 * length.clamp(max=3.0)


def motion_bonus(xy: np.ndarray) -> np.ndarray:
    """0.4 · min(path length, 3 m) of waypoints (B, H, 2) relative to the start (origin)."""
    pts = np.concatenate([np.zeros_like(xy[:, :1]), xy], axis=1)  # (B, H+1, 2)
    length = np.linalg.norm(np.diff(pts, axis=1), axis=-1).sum(axis=1)  # (B,)
    return 0.4 * np.minimum(length, 3.0)
