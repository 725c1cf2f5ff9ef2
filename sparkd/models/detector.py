"""Target detector: where in the frame the object an instruction names is (the seek front-end's eyes).

A query-conditioned CNN over the 64×64 RGB-D frame. The query is the target's colour and name
(words of the benchmark's vocabulary, read from the instruction by `target_phrase`); FiLM layers
condition every convolution on it. Three heads:

* `visible`: one logit, "at least `min_px` pixels of the frame show the queried target";
* `bins`: 8 column-bin logits (which eighth of the frame's width shows it);
* `blocks`: a 16×16 grid of 4×4-pixel blocks (a block is the target's when ≥ `min_block_px` of
  its 16 pixels show it), from the stride-4 features and the final ones upsampled, so each
  block's own depth places the target on the robot's map (`sparkd.models.evidence`).

Trained by `sparkd train detector` on frames the renderer labels per pixel
(`SceneRenderer.render_with_ids`), not on the reasoning labels' geometric "visible" test, which
misses about half of the frames that show the target (docs/models-journal.md, 2026-12-21).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from sparkd.models.checkpoint import load_net, param_count, save_checkpoint, set_eval
from sparkd.sim.instructions import COLOR_WORDS, OBJECT_WORDS

DEPTH_MAX_M = 5.0  # depth is clipped here and scaled to [0, 1]


@dataclass(frozen=True)
class DetectorConfig:
    width: tuple[int, ...] = (32, 64, 96, 128)  # conv channels, strides 2, 2, 2, 1: 64 -> 8
    query_dim: int = 32  # per word (colour, name)
    grid: int = 16  # blocks per side
    block: int = 4  # pixels per block side
    min_px: int = 6  # pixels of the target for "visible"
    min_block_px: int = 3  # pixels of a block for "the target's block"
    pos_weight: float = 5.0  # the block loss's weight on the rare positive blocks
    # a fifth input channel: each pixel's height above the floor, from its depth and row
    # (`height_channel`), so the net reads an object's top and so its kind (a 0.75 m table, a
    # 0.9 m counter, a 1.3 m plant) directly; needs the camera's height and field of view
    height: bool = False
    camera_h_m: float = 1.0
    fov_deg: float = 90.0
    colors: tuple[str, ...] = field(default_factory=lambda: tuple(sorted(COLOR_WORDS)))
    names: tuple[str, ...] = field(default_factory=lambda: tuple(sorted(OBJECT_WORDS)))


class QueryError(ValueError):
    """The target label is not a colour and a name of the detector's vocabulary."""


class DetectorNet(nn.Module):
    def __init__(self, cfg: DetectorConfig) -> None:
        super().__init__()
        self.cfg = cfg
        strides = (2, 2, 2, 1)
        self.convs = nn.ModuleList()
        c = 5 if cfg.height else 4  # RGB + depth (+ height)
        for w, s in zip(cfg.width, strides, strict=True):
            self.convs.append(nn.Conv2d(c, w, 3, stride=s, padding=1))
            c = w
        self.color = nn.Embedding(len(cfg.colors), cfg.query_dim)
        self.name = nn.Embedding(len(cfg.names), cfg.query_dim)
        self.film = nn.ModuleList(nn.Linear(2 * cfg.query_dim, 2 * w) for w in cfg.width)
        self.bin_head = nn.Conv1d(c, 1, 3, padding=1)
        self.vis_head = nn.Sequential(nn.Linear(2 * c, 128), nn.GELU(), nn.Linear(128, 1))
        self.block_head = nn.Sequential(
            nn.Conv2d(cfg.width[1] + c, 48, 3, padding=1), nn.GELU(), nn.Conv2d(48, 1, 1)
        )

    def forward(
        self, rgbd: torch.Tensor, color: torch.Tensor, name: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """rgbd (B, 4, 64, 64), color / name (B,) -> visible (B,), bins (B, 8), blocks (B, 16, 16)
        logits."""
        q = torch.cat([self.color(color), self.name(name)], -1)  # (B, 2q)
        x, feats = rgbd, []
        for conv, film in zip(self.convs, self.film, strict=True):
            g, b = film(q).chunk(2, -1)
            x = F.gelu(conv(x) * (1 + g[:, :, None, None]) + b[:, :, None, None])
            feats.append(x)
        cols = x.amax(dim=2)  # (B, C, 8)
        bins = self.bin_head(cols)[:, 0]  # (B, 8)
        vis = self.vis_head(torch.cat([cols.amax(-1), cols.mean(-1)], -1))[:, 0]  # (B,)
        up = F.interpolate(x, scale_factor=2, mode="nearest")  # (B, C, 16, 16)
        blocks = self.block_head(torch.cat([feats[1], up], 1))[:, 0]  # (B, 16, 16)
        return vis, bins, blocks


def rgbd_tensor(rgb: np.ndarray, depth: np.ndarray) -> torch.Tensor:
    """rgb (B, h, w, 3) uint8, depth (B, h, w) m -> (B, 4, h, w) float in [0, 1]."""
    x = torch.from_numpy(np.array(rgb, np.uint8)).float().permute(0, 3, 1, 2) / 255.0  # a copy
    d = np.clip(np.asarray(depth, np.float32), 0.0, DEPTH_MAX_M) / DEPTH_MAX_M
    return torch.cat([x, torch.from_numpy(d)[:, None]], 1)


HEIGHT_MAX_M = 2.5  # the height channel is scaled to [0, 1] by this (the ceiling)


def height_channel(depth: np.ndarray, camera_h_m: float, fov_deg: float) -> np.ndarray:
    """depth (B, h, w) m (perpendicular, as rendered) -> (B, h, w) height above the floor of
    each pixel's surface, in [0, 1] of HEIGHT_MAX_M; 0 where the depth is clipped (nothing seen
    within DEPTH_MAX_M)."""
    d = np.asarray(depth, np.float32)
    h, w = d.shape[-2:]
    f = (w / 2) / np.tan(np.radians(fov_deg) / 2)
    up = (h / 2 - (np.arange(h, dtype=np.float32) + 0.5)) / f  # (h,) tan of each row's elevation
    z = camera_h_m + d * up[:, None]
    z = np.where(d < DEPTH_MAX_M - 1e-3, z, 0.0)
    return np.clip(z / HEIGHT_MAX_M, 0.0, 1.0).astype(np.float32)  # type: ignore[no-any-return]


def detector_input(rgb: np.ndarray, depth: np.ndarray, cfg: DetectorConfig) -> torch.Tensor:
    """rgb (B, h, w, 3) uint8, depth (B, h, w) m -> the net's input (B, 4 or 5, h, w)."""
    x = rgbd_tensor(rgb, depth)
    if not cfg.height:
        return x
    z = height_channel(np.asarray(depth, np.float32), cfg.camera_h_m, cfg.fov_deg)
    return torch.cat([x, torch.from_numpy(z)[:, None]], 1)


@dataclass(frozen=True)
class Query:
    name: str  # "couch"
    colors: tuple[int, ...]  # colour indices to try (all of them when the phrase names none)
    name_index: int


@dataclass(frozen=True)
class Detection:
    visible: float  # P(the frame shows the target)
    blocks: np.ndarray  # (16, 16) P(block shows the target), capped by `visible`
    color: str  # the query's colour that is most likely shown


class TargetDetector:
    """Inference wrapper: one frame and a target label ("green couch") -> `Detection`."""

    name = "detector"

    def __init__(self, net: DetectorNet) -> None:
        self.net = set_eval(net)
        self.cfg = net.cfg

    @classmethod
    def load(cls, path: str | None = None) -> TargetDetector:
        return cls(load_net(path, cls.name, DetectorConfig, DetectorNet))

    def save(self, path: str, train_meta: dict[str, object] | None = None) -> None:
        save_checkpoint(path, self.net, self.cfg, train_meta=train_meta)

    @property
    def params(self) -> int:
        return param_count(self.net)

    def query(self, phrase: str) -> Query:
        """ "green couch" -> that colour and name; a bare "couch" (the instruction names no colour:
        the only couch of the scene) -> the name with every colour. QueryError on other words."""
        parts = phrase.split()
        name = parts[-1] if parts else ""
        color = parts[0] if len(parts) == 2 else None
        if (
            len(parts) not in (1, 2)
            or name not in self.cfg.names
            or (color is not None and color not in self.cfg.colors)
        ):
            raise QueryError(
                f"target {phrase!r} is not '[<colour>] <name>' with a colour of "
                f"{list(self.cfg.colors)} and a name of {list(self.cfg.names)}"
            )
        colors = (color,) if color is not None else self.cfg.colors
        return Query(
            name, tuple(self.cfg.colors.index(c) for c in colors), self.cfg.names.index(name)
        )

    @torch.inference_mode()
    def detect_any(self, rgb: np.ndarray, depth: np.ndarray, queries: list[Query]) -> Detection:
        """Any of several targets, in one batch: per block the most likely of every query's
        colours (each capped by its own visible), `visible` the most likely overall, `color`
        that query's."""
        pairs = [(c, q.name_index) for q in queries for c in q.colors]
        if not pairs:
            raise QueryError("detect_any needs at least one query")
        n = len(pairs)
        x = detector_input(rgb[None], np.asarray(depth, np.float32)[None], self.cfg)
        x = x.expand(n, -1, -1, -1)
        color, name = (torch.tensor(v) for v in zip(*pairs, strict=True))
        vis, _, blocks = self.net(x, color, name)
        p = torch.sigmoid(vis)  # (n,)
        prob = torch.minimum(torch.sigmoid(blocks), p[:, None, None]).amax(0).numpy()
        i = int(torch.argmax(p))
        return Detection(float(p[i]), prob, self.cfg.colors[pairs[i][0]])

    @torch.inference_mode()
    def detect(self, rgb: np.ndarray, depth: np.ndarray, query: Query) -> Detection:
        """rgb (h, w, 3) uint8, depth (h, w) m; the most likely of the query's colours."""
        n = len(query.colors)
        x = detector_input(rgb[None], np.asarray(depth, np.float32)[None], self.cfg)
        x = x.expand(n, -1, -1, -1)
        vis, _, blocks = self.net(x, torch.tensor(query.colors), torch.full((n,), query.name_index))
        p = torch.sigmoid(vis).numpy()  # (n,) one per colour
        i = int(np.argmax(p))
        p_vis = float(p[i])
        prob = np.minimum(torch.sigmoid(blocks[i]).numpy(), p_vis)  # (16, 16)
        return Detection(p_vis, prob, self.cfg.colors[query.colors[i]])


__all__ = [
    "Detection",
    "DetectorConfig",
    "DetectorNet",
    "Query",
    "QueryError",
    "TargetDetector",
    "detector_input",
    "height_channel",
    "rgbd_tensor",
]
