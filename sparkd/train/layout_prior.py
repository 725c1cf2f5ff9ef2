"""Layout-prior training: the robot's own maps, labelled with the scene's true walls.

`gen_layout_data` runs the shipped `s1` (own-map route, stall recovery) on PointNav episodes of a
split and records its own map every `every` plans: the kept-occupied and observed masks at the
prior's 0.2 m cells, with the label (privileged, for training only) of every cell: wall or
building structure (`Box.obj == -1`) or outside the building. Each record is a fixed window of
`WINDOW` × `WINDOW` prior cells around the robot (cells off the own map: no label). Maps recorded
along the robot's own episodes, wrong turns included, are the maps the prior will be asked about.
`train_layout_prior` fits `LayoutNet` with a weighted binary cross-entropy (never-observed cells
weigh 1, observed ones `KNOWN_WEIGHT`) over random crops under the eight axis symmetries of the
floor plans (AdamW, `sparkd.train.common.fit`'s warm-up and cosine schedule; resumable).
`evaluate_layout_prior` reports, on held-out records, the never-observed cells' loss and how well
the probability ranks wall against open (ROC AUC).
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F
from scipy import ndimage

from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.layout_prior import LayoutNet, LayoutNetConfig, LayoutPrior, pool_max
from sparkd.sim.grid import rasterize_boxes
from sparkd.train.common import fit, load_arrays, metadata, save_arrays

log = logging.getLogger(__name__)

ALLOWED_SPLITS = ("train", "val")  # never the test split
WINDOW = 128  # prior cells per side of a record (25.6 m)
CROP = 80  # prior cells per side of a training crop (16 m)
KNOWN_WEIGHT = 0.2
OCC, KNOWN, WALL, VALID = 1, 2, 4, 8  # bits of a record cell


def wall_label(
    scene: Any, egomap: EgoMap, extra: Sequence[tuple[float, float, float, float]] = ()
) -> np.ndarray:
    """bool (H, W) over the own map's cells: wall or structure of the scene (and the `extra`
    boxes xmin, ymin, xmax, ymax), or outside it."""
    h, w = egomap.kept.shape
    res = egomap.cfg.resolution
    rows, cols = np.mgrid[0:h, 0:w]
    xy = egomap.origin + (np.stack([cols, rows], -1) + 0.5) * res
    rc = scene.world_to_cell(xy)
    sh, sw = scene.shape
    inside = (rc[..., 0] >= 0) & (rc[..., 0] < sh) & (rc[..., 1] >= 0) & (rc[..., 1] < sw)
    rc = np.clip(rc, 0, [sh - 1, sw - 1])
    boxes = [(b.xmin, b.ymin, b.xmax, b.ymax) for b in scene.boxes if b.blocking and b.obj == -1]
    walls = rasterize_boxes(scene.shape, scene.resolution, [*boxes, *extra])
    return ~inside | walls[rc[..., 0], rc[..., 1]]  # type: ignore[no-any-return]


def encode_record(
    egomap: EgoMap, label: np.ndarray, pose_xy: np.ndarray, factor: int
) -> np.ndarray:
    """uint8 (WINDOW, WINDOW) bits (OCC | KNOWN | WALL | VALID) of the window around the robot."""
    occ = pool_max(egomap.kept, factor)
    known = pool_max(egomap.known, factor)
    wall = pool_max(label, factor)
    bits = (occ * OCC | known * KNOWN | wall * WALL | VALID).astype(np.uint8)
    cell = np.floor((pose_xy - egomap.origin) / (egomap.cfg.resolution * factor)).astype(int)
    out = np.zeros((WINDOW, WINDOW), np.uint8)
    r0, c0 = int(cell[1]) - WINDOW // 2, int(cell[0]) - WINDOW // 2
    h, w = bits.shape
    rs, cs = max(r0, 0), max(c0, 0)
    re, ce = min(r0 + WINDOW, h), min(c0 + WINDOW, w)
    if re > rs and ce > cs:
        out[rs - r0 : re - r0, cs - c0 : ce - c0] = bits[rs:re, cs:ce]
    return out


class _Recorder:
    """`run_pointnav`'s `on_map` for one episode: a record every `every` own-map updates."""

    def __init__(self, every: int, max_plans: int | None, factor: int) -> None:
        self.every, self.max_plans, self.factor = every, max_plans, factor
        self.count = 0
        self.label: np.ndarray | None = None  # the own map's extent is fixed per episode
        self.records: list[np.ndarray] = []

    def on_map(self, world: Any, egomap: EgoMap) -> None:
        self.count += 1
        if self.max_plans is not None and self.count >= self.max_plans:
            world.stop()
        if self.count % self.every:
            return
        if self.label is None:
            self.label = wall_label(world.scene, egomap)
        self.records.append(encode_record(egomap, self.label, world.pose[:2], self.factor))


def gen_layout_data(
    out: str | Path,
    split: str = "train",
    episodes: int = 100,
    seed_offset: int = 0,
    every: int = 30,
    variant: str = "fast",
    max_plans: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    """Record the own map of the shipped `s1` every `every` plans on `episodes` PointNav
    episodes of `split` (train or val) from `seed_offset`, each cut after `max_plans` plans
    (None: run to its end); writes `records` (N, WINDOW, WINDOW) and `episode` (N,) to `out`
    (.npz)."""
    from sparkd.models.planner import FlowPlanner
    from sparkd.models.recovery import RecoveryConfig
    from sparkd.sim.episodes import make_episodes
    from sparkd.train.evaluate import run_pointnav

    if split not in ALLOWED_SPLITS:
        raise ValueError(f"layout data comes from {ALLOWED_SPLITS}, never {split!r}")
    planner = FlowPlanner.load(variant=variant)
    factor = LayoutNetConfig().factor
    records: list[np.ndarray] = []
    owner: list[int] = []
    specs = make_episodes("pointnav", split, episodes, seed_offset=seed_offset)
    for i, spec in enumerate(specs):
        rec = _Recorder(every, max_plans, factor)
        run_pointnav(
            spec, planner, route=EgoMapConfig(), recovery=RecoveryConfig(), on_map=rec.on_map
        )
        records += rec.records
        owner += [seed_offset + i] * len(rec.records)
        if progress is not None:
            progress(i + 1, episodes)
        log.info("layout data: episode %d/%d, %d records", i + 1, episodes, len(records))
    data = {
        "records": np.stack(records) if records else np.zeros((0, WINDOW, WINDOW), np.uint8),
        "episode": np.asarray(owner, np.int64),
    }
    return save_arrays(out, data)


def _dihedral(x: torch.Tensor, k: int) -> torch.Tensor:
    """One of the eight axis symmetries of (..., H, W) (k in 0..7)."""
    if k & 4:
        x = x.transpose(-1, -2)
    return torch.rot90(x, k & 3, dims=(-2, -1))


def decode(
    records: np.ndarray, dilate: int = 0, outside_weight: float = 1.0
) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """uint8 (B, H, W) records -> input (B, 2, H, W), target (B, H, W), weight (B, H, W).

    `dilate`: the target is "wall within this many cells" (a band, as the route's inflation
    will spread it anyway). `outside_weight`: the weight of never-observed cells in the large
    labelled blobs (outside the building: what survives an opening by 5 x 5 cells, which thin
    walls do not), so the many easy outside cells do not drown the interior walls."""
    known = (records & KNOWN) > 0
    wall = (records & WALL) > 0
    target = wall
    if dilate > 0:
        k = 2 * dilate + 1
        target = ndimage.binary_dilation(wall, structure=np.ones((1, k, k), bool))
    weight = np.where(known, KNOWN_WEIGHT, 1.0)
    if outside_weight != 1.0:
        outside = ndimage.binary_opening(wall, structure=np.ones((1, 5, 5), bool))
        weight = np.where(outside & ~known, outside_weight, weight)
    weight = weight * ((records & VALID) > 0)
    occ = (records & OCC) > 0
    x = torch.from_numpy(np.stack([occ, known], 1).astype(np.float32))
    return (
        x,
        torch.from_numpy(target.astype(np.float32)),
        torch.from_numpy(weight.astype(np.float32)),
    )


def _loss(net: LayoutNet, x: torch.Tensor, y: torch.Tensor, w: torch.Tensor) -> torch.Tensor:
    logits = net(x)
    bce = F.binary_cross_entropy_with_logits(logits, y, reduction="none")
    return (bce * w).sum() / w.sum().clamp_min(1.0)


def train_layout_prior(
    data_path: str | Path | Sequence[str | Path],
    out: str | Path,
    steps: int = 3000,
    batch: int = 32,
    lr: float = 3e-3,
    seed: int = 0,
    cfg: LayoutNetConfig | None = None,
    crop: int = CROP,
    dilate: int = 0,
    outside_weight: float = 1.0,
    held_out: float = 0.1,
    state_path: Path | None = None,
    resume: bool = False,
    progress: bool = True,
) -> dict[str, Any]:
    """Fit the prior on the records (one `gen_layout_data` file or several) of whole episodes
    (the last `held_out` fraction of episodes is kept out for `evaluate_layout_prior`); saves
    the checkpoint to `out`, returns its metadata."""
    paths = [data_path] if isinstance(data_path, str | Path) else list(data_path)
    parts = [load_arrays(p) for p in paths]
    records = np.concatenate([d["records"] for d in parts])
    episode = np.concatenate([d["episode"] for d in parts])
    eps = np.unique(episode)
    cut = eps[int(len(eps) * (1 - held_out))] if len(eps) > 1 and held_out > 0 else eps[-1] + 1
    train_idx = np.nonzero(episode < cut)[0]
    test_idx = np.nonzero(episode >= cut)[0]
    if not len(train_idx):
        raise ValueError(f"{paths}: no training records")
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    net = LayoutNet(cfg or LayoutNetConfig())

    def loss_fn(step: int) -> torch.Tensor:
        idx = rng.choice(train_idx, size=batch)
        o = rng.integers(0, WINDOW - crop + 1, size=2)
        x, y, w = decode(
            records[idx, o[0] : o[0] + crop, o[1] : o[1] + crop], dilate, outside_weight
        )
        k = int(rng.integers(8))
        return _loss(net, _dihedral(x, k), _dihedral(y, k), _dihedral(w, k))

    t0 = time.monotonic()
    final = fit(
        {"layout_prior": net}, loss_fn, steps=steps, lr=lr, state_path=state_path, resume=resume,
        weight_decay=1e-4, progress=progress, desc="layout_prior",
    )  # fmt: skip
    prior = LayoutPrior(net)
    scores = evaluate_layout_prior(prior, records[test_idx], dilate) if len(test_idx) else {}
    meta = metadata(
        model="layout_prior", data=[str(p) for p in paths], records=len(records),
        train_records=len(train_idx), held_out_records=len(test_idx), steps=steps,
        batch=batch, crop=crop, dilate=dilate, outside_weight=outside_weight, lr=lr, seed=seed, final_loss=final,
        train_s=round(time.monotonic() - t0, 1), params=prior.n_params, held_out=scores,
    )  # fmt: skip
    prior.save(out, meta)
    return meta


def _auc(score: np.ndarray, positive: np.ndarray) -> float:
    """ROC AUC of `score` for the boolean `positive` (rank statistic; ties count half)."""
    n_pos, n_neg = int(positive.sum()), int((~positive).sum())
    if not n_pos or not n_neg:
        return float("nan")
    order = np.argsort(score, kind="mergesort")
    ranks = np.empty(len(score))
    s = score[order]
    i = 0
    while i < len(s):  # average ranks over ties
        j = i
        while j + 1 < len(s) and s[j + 1] == s[i]:
            j += 1
        ranks[order[i : j + 1]] = 0.5 * (i + j) + 1
        i = j + 1
    return float((ranks[positive].sum() - n_pos * (n_pos + 1) / 2) / (n_pos * n_neg))


@torch.no_grad()
def evaluate_layout_prior(
    prior: LayoutPrior, records: np.ndarray, dilate: int = 0
) -> dict[str, float]:
    """On records (B, WINDOW, WINDOW): never-observed cells' mean BCE for the prior and for a
    constant (the cells' wall rate), their wall rate, and the ROC AUC of the probability;
    `interior_auc`: the AUC over the never-observed cells inside the building only (interior
    walls against floor; outside = the label's blobs that survive a 5 x 5 opening). `dilate` as
    the prior was trained (`decode`)."""
    x, y, w = decode(records, dilate)
    unknown = (x[:, 1] == 0) & (w > 0)
    probs = []
    for i in range(0, len(x), 32):
        probs.append(torch.sigmoid(prior.net(x[i : i + 32])))
    p = torch.cat(probs)[unknown].numpy().astype(np.float64)
    t = y[unknown].numpy() > 0
    outside = ndimage.binary_opening((records & WALL) > 0, structure=np.ones((1, 5, 5), bool))
    inside = ~torch.from_numpy(outside)[unknown].numpy()
    rate = float(t.mean()) if len(t) else float("nan")
    eps = 1e-6
    bce = -np.mean(t * np.log(p + eps) + (~t) * np.log(1 - p + eps))
    base = -(rate * np.log(rate + eps) + (1 - rate) * np.log(1 - rate + eps))
    sub = np.random.default_rng(0).choice(len(p), size=min(len(p), 200_000), replace=False)
    return {
        "unknown_cells": len(t),
        "wall_rate": round(rate, 4),
        "bce": round(float(bce), 4),
        "bce_constant": round(float(base), 4),
        "auc": round(_auc(p[sub], t[sub]), 4),
        "interior_auc": round(_auc(p[inside][:200_000], t[inside][:200_000]), 4),
    }
