"""The room recogniser: which kind of room each part of the robot's frame shows.

A small CNN over the 64×64 RGB-D frame (+ each pixel's height above the floor, the detector's
`height_channel`) that gives, for each of the 16×16 blocks of 4×4 pixels, a distribution over the
room kinds of the simulator (`ROOM_OBJECTS`' 12 labels). It is trained on privileged labels of
the TRAIN split (`sparkd.train.room_net`: each pixel back-projected by its depth into the scene's
room boxes) and reads nothing privileged at run time. The seek front-end places its blocks on the
own map (`sparkd.models.room_evidence`) to search toward, and to refuse estimates outside, the
room an instruction names (`Seeker(room_net=...)`).

Ported from `docs/recipes/2026-12-22d/room_net.py` (net B): the shipped weights are that net's,
rounded to fp16 on disk. Held-out block accuracy 57.8 % over val frames (chance: the commonest
label, ~20 %); docs/models-journal.md, session of 2026-12-22 08:26 UTC.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from sparkd.models.checkpoint import load_net, param_count, save_checkpoint, set_eval
from sparkd.models.detector import height_channel, rgbd_tensor
from sparkd.sim.furniture import ROOM_OBJECTS

ROOM_LABELS = tuple(sorted(ROOM_OBJECTS))


@dataclass(frozen=True)
class RoomNetConfig:
    width: tuple[int, ...] = (32, 64, 96, 128)  # channels of the four convolutions
    labels: tuple[str, ...] = ROOM_LABELS
    grid: int = 16  # blocks per side of the output
    height: bool = True  # a fifth input channel: each pixel's height above the floor
    camera_h_m: float = 1.0
    fov_deg: float = 90.0


class RoomNet(nn.Module):
    """Strides 2, 2, 2, 1 to an 8×8 map, a global context vector added back, upsampled to 16×16
    and fused with the 16×16 features of the second convolution."""

    def __init__(self, cfg: RoomNetConfig) -> None:
        super().__init__()
        if len(cfg.width) != 4:
            raise ValueError(f"RoomNet takes four widths, got {cfg.width}")
        self.cfg = cfg
        self.convs = nn.ModuleList()
        c = 5 if cfg.height else 4
        for w, s in zip(cfg.width, (2, 2, 2, 1), strict=True):
            self.convs.append(nn.Conv2d(c, w, 3, stride=s, padding=1))
            c = w
        self.ctx = nn.Sequential(nn.Linear(c, c), nn.GELU())
        self.head = nn.Sequential(
            nn.Conv2d(cfg.width[1] + c, 64, 3, padding=1),
            nn.GELU(),
            nn.Conv2d(64, len(cfg.labels), 1),
        )

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """x (B, 4|5, 64, 64) -> logits (B, K, 16, 16)."""
        feats = []
        for conv in self.convs:
            x = F.gelu(conv(x))
            feats.append(x)  # (B, 32, 32, 32), (B, 64, 16, 16), (B, 96, 8, 8), (B, 128, 8, 8)
        g = self.ctx(x.mean((2, 3)))[:, :, None, None]  # (B, 128, 1, 1)
        top = F.interpolate(x + g, scale_factor=2, mode="nearest")  # (B, 128, 16, 16)
        return self.head(torch.cat([feats[1], top], 1))  # type: ignore[no-any-return]


def room_input(rgb: np.ndarray, depth: np.ndarray, cfg: RoomNetConfig) -> torch.Tensor:
    """rgb (B, h, w, 3) uint8, depth (B, h, w) m -> the net's input (B, 4 or 5, h, w)."""
    x = rgbd_tensor(rgb, depth)
    if not cfg.height:
        return x
    z = height_channel(np.asarray(depth, np.float32), cfg.camera_h_m, cfg.fov_deg)
    return torch.cat([x, torch.from_numpy(z)[:, None]], 1)


class RoomRecogniser:
    """Inference wrapper: one frame -> per block P(room kind)."""

    name = "room_net"

    def __init__(self, net: RoomNet) -> None:
        self.net = set_eval(net)
        self.cfg = net.cfg

    @classmethod
    def load(cls, path: str | None = None) -> RoomRecogniser:
        """The checkpoint at `path`, else the shipped one (a random net when none is shipped)."""
        return cls(load_net(path, cls.name, RoomNetConfig, RoomNet))

    def save(self, path: str, train_meta: dict[str, object] | None = None) -> None:
        save_checkpoint(path, self.net, self.cfg, train_meta=train_meta)

    @property
    def params(self) -> int:
        return param_count(self.net)

    def label_index(self, room: str) -> int:
        if room not in self.cfg.labels:
            raise ValueError(f"room {room!r} is not one of {list(self.cfg.labels)}")
        return self.cfg.labels.index(room)

    @torch.inference_mode()
    def probs(self, rgb: np.ndarray, depth: np.ndarray) -> np.ndarray:
        """rgb (h, w, 3) uint8, depth (h, w) m -> (grid, grid, K) P(room kind) per block."""
        x = room_input(np.asarray(rgb)[None], np.asarray(depth, np.float32)[None], self.cfg)
        p = self.net(x).softmax(1)[0]  # (K, grid, grid)
        return p.permute(1, 2, 0).numpy()  # type: ignore[no-any-return]


__all__ = ["ROOM_LABELS", "RoomNet", "RoomNetConfig", "RoomRecogniser", "room_input"]
