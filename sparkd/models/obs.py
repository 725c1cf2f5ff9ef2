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

    Four stride-2 stages (S=64 -> 4x4 = 16 tokens), a learned position embedding per token.
    """

    def __init__(self, channels: tuple[int, ...], d: int, image_size: int = 64) -> None:
        super().__init__()
        layers: list[torch.nn.Module] = []
        c_in = 4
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
