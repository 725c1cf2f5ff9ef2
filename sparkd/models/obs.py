"""Observation preprocessing shared by the planner and the critic (numpy -> network input)."""

from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F

DEPTH_SCALE_M = 5.0  # depth is clipped to 0.1–5 m by the renderer; /5 puts it in [0, 1]


def rgbd_tensor(rgb: np.ndarray, depth: np.ndarray, size: int = 64) -> torch.Tensor:
    """uint8 (h,w,3) or (B,h,w,3) RGB + float (h,w) or (B,h,w) depth (m) -> (B, 4, size, size)."""
    # Copies: arrays decoded off the wire are read-only views, which torch refuses to wrap.
    rgb_t = torch.from_numpy(np.array(rgb, dtype=np.uint8, order="C"))
    depth_t = torch.from_numpy(np.array(depth, dtype=np.float32, order="C"))
    if rgb_t.ndim == 3:
        rgb_t, depth_t = rgb_t[None], depth_t[None]
    x = torch.cat(
        [
            rgb_t.permute(0, 3, 1, 2).float() / 255.0,  # (B, 3, h, w)
            (
                torch.nan_to_num(depth_t, nan=DEPTH_SCALE_M).clamp(0.0, DEPTH_SCALE_M)
                / DEPTH_SCALE_M
            )[:, None],  # (B, 1, h, w)
        ],
        dim=1,
    )
    if x.shape[-2:] != (size, size):
        x = F.interpolate(x, size=(size, size), mode="bilinear", align_corners=False)
    return x


def goal_features(xy: np.ndarray | torch.Tensor) -> torch.Tensor:
    """Robot-frame goal (B,2) or (2,) -> (B, 6): x, y (/5 m), log-distance, bearing cos/sin, near."""
    g = torch.from_numpy(np.array(xy, dtype=np.float32)) if not torch.is_tensor(xy) else xy
    g = g.float().reshape(-1, 2)
    dist = g.norm(dim=-1, keepdim=True)  # (B, 1)
    bearing = torch.atan2(g[:, 1:2], g[:, 0:1])  # (B, 1)
    return torch.cat(
        [
            (g / 5.0).clamp(-3.0, 3.0),
            torch.log1p(dist),
            torch.cos(bearing),
            torch.sin(bearing),
            (dist < 1.0).float(),
        ],
        dim=-1,
    )


class ObsEncoder(torch.nn.Module):
    """Small CNN: RGB-D (B, 4, S, S) -> spatial tokens z_obs (B, (S/16)^2, d).

    `in_channels` > 4 appends further image channels (the critic's previous depth frame).

    Four stride-2 stages (S=64 -> 4x4 = 16 tokens), a learned position embedding per token.
    """

    def __init__(
        self, channels: tuple[int, ...], d: int, image_size: int = 64, in_channels: int = 4
    ) -> None:
        super().__init__()
        layers: list[torch.nn.Module] = []
        c_in = in_channels
        for i, c in enumerate(channels):
            k = 5 if i == 0 else 3
            layers += [torch.nn.Conv2d(c_in, c, k, stride=2, padding=k // 2), torch.nn.GELU()]
            if i in (1, 2):  # one extra conv at 16x16 and 8x8 for a little more capacity
                layers += [torch.nn.Conv2d(c, c, 3, padding=1), torch.nn.GELU()]
            c_in = c
        self.net = torch.nn.Sequential(*layers)
        side = image_size // 2 ** len(channels)
        self.n_tokens = side * side
        self.proj = torch.nn.Linear(c_in, d)
        self.pos = torch.nn.Parameter(torch.zeros(1, self.n_tokens, d))
        self.ln = torch.nn.LayerNorm(d)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        f = self.net(x)  # (B, C, s, s)
        f = f.flatten(2).transpose(1, 2)  # (B, s*s, C)
        return self.ln(self.proj(f) + self.pos)  # (B, T_obs, d)


MOTION_GAP_S = 0.5  # age of the previous frame the motion-aware critic compares with


def ego_motion(pose_now: np.ndarray, pose_prev: np.ndarray) -> np.ndarray:
    """Where the robot was `pose_prev` (world x, y, yaw) seen from `pose_now`: (..., 3) robot-frame
    dx, dy, dyaw — odometry, so the critic can tell its own motion from the pedestrians'."""
    now = np.asarray(pose_now, dtype=np.float64)
    prev = np.asarray(pose_prev, dtype=np.float64)
    d = prev[..., :2] - now[..., :2]
    c, s = np.cos(now[..., 2]), np.sin(now[..., 2])
    dyaw = np.angle(np.exp(1j * (prev[..., 2] - now[..., 2])))
    return np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1], dyaw], -1)


def depth_channel(depth: np.ndarray, size: int = 64) -> torch.Tensor:
    """float (h,w) or (B,h,w) depth (m) -> (B, 1, size, size) in [0, 1], as in `rgbd_tensor`."""
    d = torch.from_numpy(np.array(depth, dtype=np.float32, order="C"))
    if d.ndim == 2:
        d = d[None]
    x = (torch.nan_to_num(d, nan=DEPTH_SCALE_M).clamp(0.0, DEPTH_SCALE_M) / DEPTH_SCALE_M)[:, None]
    if x.shape[-2:] != (size, size):
        x = F.interpolate(x, size=(size, size), mode="bilinear", align_corners=False)
    return x


class MotionHistory:
    """Recent (time, depth, pose) observations; `previous(t)` = the newest one at least
    `MOTION_GAP_S` old as (depth, ego-motion), or (None, None) before there is one.

    Times are the caller's clock (sim or wall seconds); `reset()` at an episode boundary."""

    def __init__(self, gap_s: float = MOTION_GAP_S, keep: int = 64) -> None:
        self.gap_s = gap_s
        self.keep = keep
        self._items: list[tuple[float, np.ndarray, np.ndarray]] = []

    def reset(self) -> None:
        self._items.clear()

    def push(self, t: float, depth: np.ndarray, pose: np.ndarray) -> None:
        if self._items and t < self._items[-1][0]:
            self._items.clear()  # time went backwards: a new episode or clock
        self._items.append((float(t), np.asarray(depth), np.asarray(pose, dtype=np.float64)))
        if len(self._items) > self.keep:
            del self._items[: len(self._items) - self.keep]

    def previous(
        self, t: float, pose_now: np.ndarray
    ) -> tuple[np.ndarray | None, np.ndarray | None]:
        cutoff = float(t) - self.gap_s + 1e-6
        old = [item for item in self._items if item[0] <= cutoff]
        if not old:
            return None, None
        _, depth, pose = old[-1]
        return depth, ego_motion(pose_now, pose).astype(np.float32)
