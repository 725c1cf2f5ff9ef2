"""A learned prior over the room layout the robot has not seen yet.

The own map (`sparkd.models.egomap`) knows only what the depth camera has shown; its route counts
every never-observed cell as free, so a goal behind a seen wall is routed through the wall's
unseen continuation or around the outside of the building, and the robot finds out only on
arrival. The floor plans of the simulator follow rules (a rectangular building, walls that run
across a whole room with one door each), and `LayoutNet` learns them: a small fully convolutional
net over the own map (what is seen occupied, what is seen at all; 0.2 m cells) that gives, for
every cell, the probability that it is wall or outside the building. It is trained on the TRAIN
split's layouts (`sparkd.train.layout_prior`: own maps recorded along the robot's own episodes,
labelled with the scene's true walls) and reads nothing privileged at run time.

`EgoMap` uses it as a cost, not a wall (`EgoMapConfig.layout_cost`): a never-observed cell the
prior calls wall is slower to cross, so the route prefers ways the robot has seen or the prior
expects open, yet still crosses a predicted wall where no other way is known (a door it has not
seen yet may be anywhere along the wall).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from sparkd.models.checkpoint import load_net, param_count, save_checkpoint, set_eval


@dataclass(frozen=True)
class LayoutNetConfig:
    width: tuple[int, ...] = (8, 24, 48, 64)  # channels at scales 1, 1/2, 1/4, 1/8
    factor: int = 2  # own-map cells per prior cell (0.1 m -> 0.2 m)


def _block(c_in: int, c_out: int, stride: int = 1, dilation: int = 1) -> nn.Sequential:
    return nn.Sequential(
        nn.Conv2d(c_in, c_out, 3, stride=stride, padding=dilation, dilation=dilation),
        nn.GELU(),
    )


class LayoutNet(nn.Module):
    """A U-Net: three stride-2 stages, dilated convolutions at 1/8 (1.6 m cells; the receptive
    field spans a building), and skip connections back up to the input's resolution."""

    def __init__(self, cfg: LayoutNetConfig) -> None:
        super().__init__()
        if len(cfg.width) != 4:
            raise ValueError(f"LayoutNet takes four widths, got {cfg.width}")
        self.cfg = cfg
        w0, w1, w2, w3 = cfg.width
        self.enc = nn.ModuleList(
            [
                nn.Sequential(_block(2, w0), _block(w0, w0)),
                nn.Sequential(_block(w0, w1, 2), _block(w1, w1)),
                nn.Sequential(_block(w1, w2, 2), _block(w2, w2)),
                nn.Sequential(
                    _block(w2, w3, 2), _block(w3, w3, 1, 2), _block(w3, w3, 1, 4),
                    _block(w3, w3, 1, 8),
                ),
            ]
        )  # fmt: skip
        self.dec = nn.ModuleList([_block(w3 + w2, w2), _block(w2 + w1, w1), _block(w1 + w0, w0)])
        self.head = nn.Conv2d(w0, 1, 1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """x (B, 2, H, W) with H, W multiples of 8 -> logits (B, H, W)."""
        skips = []
        for stage in self.enc:
            x = stage(x)
            skips.append(x)
        x = skips.pop()
        for dec in self.dec:
            x = F.interpolate(x, scale_factor=2, mode="nearest")
            x = dec(torch.cat([x, skips.pop()], 1))
        return self.head(x)[:, 0]  # type: ignore[no-any-return]


def pool_max(mask: np.ndarray, k: int) -> np.ndarray:
    """bool (H, W) -> bool (ceil(H/k), ceil(W/k)): True where any cell of the k×k block is."""
    h, w = mask.shape
    ph, pw = -h % k, -w % k
    m = np.pad(mask, ((0, ph), (0, pw)))
    return m.reshape(m.shape[0] // k, k, m.shape[1] // k, k).any(axis=(1, 3))


def layout_input(occupied: np.ndarray, known: np.ndarray, factor: int) -> np.ndarray:
    """The own map's kept-occupied and observed masks (H, W) at 0.1 m -> float32 (2, h, w) at
    `factor` × the cell size (a block is occupied / observed when any of its cells is)."""
    return np.stack([pool_max(occupied, factor), pool_max(known, factor)]).astype(np.float32)


class LayoutPrior:
    """The trained net behind `EgoMap`'s layout cost: `wall_probability` per own-map cell."""

    def __init__(self, net: LayoutNet) -> None:
        self.net = set_eval(net)
        self.cfg = net.cfg

    @classmethod
    def load(cls, path: str | Path | None = None) -> LayoutPrior:
        """The shipped prior (`sparkd/assets/layout_prior`), or a checkpoint directory."""
        return cls(load_net(path, "layout_prior", LayoutNetConfig, LayoutNet))

    def save(self, path: str | Path, train_meta: dict[str, object]) -> None:
        save_checkpoint(path, self.net, self.cfg, train_meta=train_meta)

    @property
    def n_params(self) -> int:
        return param_count(self.net)

    @torch.no_grad()
    def wall_probability(self, occupied: np.ndarray, known: np.ndarray) -> np.ndarray:
        """float32 (H, W) at the own map's cells: P(wall or outside the building) per cell."""
        k = self.cfg.factor
        x = layout_input(occupied, known, k)
        _, h, w = x.shape
        ph, pw = -h % 8, -w % 8
        t = torch.from_numpy(np.pad(x, ((0, 0), (0, ph), (0, pw))))[None]
        p = torch.sigmoid(self.net(t))[0, :h, :w].numpy()
        full = np.repeat(np.repeat(p, k, axis=0), k, axis=1)
        return full[: occupied.shape[0], : occupied.shape[1]].astype(np.float32)
