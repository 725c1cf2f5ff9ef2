"""Target-detector training: frames labelled by what the camera shows, and the three-head loss.

`gen_detector_data` draws random poses in the scenes of a split's episodes and labels one query
per frame (colour + name) from the renderer's per-pixel object ids
(`SceneRenderer.render_with_ids`): `vis` (≥ `min_px` pixels show it), 16 column `bins`, and the
bit-packed pixel `mask` from which the 16×16 `blocks` are derived. `train_detector` fits all
three heads of `sparkd.models.detector.DetectorNet` (BCE on visible, on 8 column bins and, with
`pos_weight`, on the rare target blocks; horizontal mirror augmentation; AdamW + one-cycle).
Ported from `docs/recipes/2026-12-21/pixel_detector.py` (`gen`, `train`) and
`docs/recipes/2026-12-21b/mask_detector.py` (block labels and loss, `evaluate`): `gen` draws the
same frames as the recipe for the same arguments.
"""

from __future__ import annotations

import dataclasses
import logging
import signal
import threading
import time
import warnings
import zlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F

from sparkd.models.detector import DetectorConfig, DetectorNet, TargetDetector, detector_input
from sparkd.train.common import load_arrays, load_state, metadata, save_arrays, save_state

log = logging.getLogger(__name__)

ALLOWED_SPLITS = ("train", "val")  # never the test split
LABEL_BINS = 16  # column bins of the generated labels
HEAD_BINS = 8  # column bins of the detector's head (pairs of label bins)
BIN_MIN_PX = 2  # pixels of a column bin that make it the target's
PED_RADIUS = 0.3  # m, the rendered pedestrians' radius
MAX_PEDS = 3  # 0..3 pedestrians per frame
PED_RANGE_M = (0.6, 6.0)  # pedestrians this far from the camera are kept
EVAL_CHUNK = 512


# --- data -----------------------------------------------------------------------------------
def _query(
    rng: np.random.Generator,
    shown: dict[str, int],
    labels: list[str],
    hard: float,
    cfg: DetectorConfig,
) -> str:
    """One query label, drawn as the recipe does: a shown label half of the time; with `hard`, a
    share `hard` of near misses (a shown object's colour with another name or its name with
    another colour, not shown); else a label of the scene, else one of the vocabulary."""
    r = rng.random()
    if shown and r < 0.5:
        return sorted(shown)[int(rng.integers(len(shown)))]
    if hard > 0 and shown and r < 0.5 + hard:
        c0, n0 = sorted(shown)[int(rng.integers(len(shown)))].split()
        near = [f"{c0} {x}" for x in cfg.names if x != n0]
        near += [f"{x} {n0}" for x in cfg.colors if x != c0]
        near = [q for q in near if q not in shown]
        return near[int(rng.integers(len(near)))]
    if labels and r < max(0.8, 0.5 + hard):
        return labels[int(rng.integers(len(labels)))]
    c = cfg.colors[int(rng.integers(len(cfg.colors)))]  # often not in the scene
    return f"{c} {cfg.names[int(rng.integers(len(cfg.names)))]}"


def _scene_frames(
    scene: Any,
    poses: int,
    rng: np.random.Generator,
    hard: float,
    cfg: DetectorConfig,
    sim: Any,
    out: dict[str, list[Any]],
) -> None:
    """Append `poses` random frames of `scene`, one query each, to `out` (the recipe's draws)."""
    ren = scene.renderer()
    cells = scene.cell_to_world(np.argwhere(scene.traversable))  # (K, 2) m
    obj_labels = [o.label for o in scene.objects]
    vocab_c, vocab_n = set(cfg.colors), set(cfg.names)
    labels = sorted({o.label for o in scene.objects if o.color in vocab_c and o.name in vocab_n})
    for _ in range(poses):
        xy = cells[rng.integers(len(cells))]
        yaw = rng.uniform(-np.pi, np.pi)
        peds = cells[rng.integers(len(cells), size=int(rng.integers(0, MAX_PEDS + 1)))]
        dist = np.hypot(*(peds - xy).T)
        peds = peds[(dist > PED_RANGE_M[0]) & (dist < PED_RANGE_M[1])]
        rgb, depth, ids = ren.render_with_ids(
            np.array([*xy, yaw]), peds, PED_RADIUS, sim.image_width, sim.image_height, sim.fov_deg
        )  # ids (h, w): the scene object index per pixel, < 0 for walls, people, floor
        counts = np.bincount(ids[ids >= 0].ravel(), minlength=len(obj_labels))  # per object
        shown: dict[str, int] = {}
        for i, c in enumerate(counts.tolist()):
            if c >= cfg.min_px and obj_labels[i] in labels:
                shown[obj_labels[i]] = shown.get(obj_labels[i], 0) + c
        label = _query(rng, shown, labels, hard, cfg)
        mask = np.isin(ids, [i for i, lab in enumerate(obj_labels) if lab == label])  # (h, w)
        c, n = label.split()
        out["rgb"].append(rgb)
        out["depth"].append(depth.astype(np.float16))
        out["color"].append(cfg.colors.index(c))
        out["name"].append(cfg.names.index(n))
        out["px"].append(int(mask.sum()))
        out["mask"].append(np.packbits(mask))


def gen_detector_data(
    split: str,
    scenes: int,
    poses: int,
    seed_offset: int = 0,
    seed: int = 17,
    hard: float = 0.0,
    progress: Callable[[int], None] | None = None,
    *,
    cfg: DetectorConfig | None = None,
) -> dict[str, np.ndarray]:
    """`poses` random frames (uniform over the traversable space and yaw, 0–3 pedestrians within
    6 m) in each distinct scene of the VLN episodes `seed_offset`.. `seed_offset + scenes - 1` of
    `split`, one query each. `progress(1)` after each episode. Keys: rgb (N, 64, 64, 3) uint8,
    depth (N, 64, 64) float16, color / name (N,) vocabulary indices, vis (N,) bool, bins (N, 16)
    bool, px (N,) target pixels, mask (N, 512) uint8 (`np.packbits` of the (64, 64) pixels)."""
    from sparkd.sim.config import SimSettings
    from sparkd.sim.episodes import make_episodes
    from sparkd.sim.scenes import make_scene

    if split not in ALLOWED_SPLITS:
        raise ValueError(f"detector data may come only from {ALLOWED_SPLITS}, not {split!r}")
    if not 0.0 <= hard <= 0.5:  # the other half of the queries are targets in view
        raise ValueError(f"hard must be a share in [0, 0.5], got {hard}")
    cfg = cfg or DetectorConfig()
    sim = SimSettings()
    crc = zlib.crc32(split.encode()) % 1000  # not hash(): the same draws in every process
    rng = np.random.default_rng([seed, seed_offset, scenes, poses, crc])
    out: dict[str, list[Any]] = {k: [] for k in ("rgb", "depth", "color", "name", "px", "mask")}
    done: set[tuple[str, int]] = set()  # episodes that share a scene give it one set of frames
    t0 = time.monotonic()
    for spec in make_episodes("vln", split, scenes, seed_offset=seed_offset):
        if (spec.scene_kind, spec.scene_seed) not in done:
            done.add((spec.scene_kind, spec.scene_seed))
            scene = make_scene(spec.scene_kind, spec.scene_seed, sim)
            _scene_frames(scene, poses, rng, hard, cfg, sim, out)
        if progress is not None:
            progress(1)
    data: dict[str, np.ndarray] = {k: np.stack(out[k]) for k in ("rgb", "depth", "mask")}
    data |= {k: np.array(out[k], np.int64) for k in ("color", "name", "px")}
    h, w = data["rgb"].shape[1:3]
    pixels = np.unpackbits(data["mask"], axis=1)[:, : h * w].reshape(-1, h, w)
    data["vis"] = data["px"] >= cfg.min_px
    cols = pixels.reshape(-1, h, LABEL_BINS, w // LABEL_BINS).sum(axis=(1, 3))  # (N, 16)
    data["bins"] = cols >= BIN_MIN_PX
    log.info(
        "detector data %s %d scenes x %d poses (offset %d): %d frames, %.2f visible, %.0f s",
        split, len(done), poses, seed_offset, len(data["vis"]), float(data["vis"].mean()),
        time.monotonic() - t0,
    )  # fmt: skip
    return data


def save_detector_data(path: str | Path, data: dict[str, np.ndarray]) -> Path:
    """Write `gen_detector_data`'s arrays to a compressed .npz (no pickle)."""
    return save_arrays(path, data)


def load_detector_data(path: str | Path) -> dict[str, np.ndarray]:
    return load_arrays(path)


# --- labels ---------------------------------------------------------------------------------
def head_bins(bins: np.ndarray) -> np.ndarray:
    """(N, 16) label bins -> (N, 8) head bins (a head bin is the target's if either half is)."""
    return np.asarray(bins.reshape(len(bins), HEAD_BINS, -1).any(-1))


def block_labels(
    mask_bits: np.ndarray, cfg: DetectorConfig, h: int = 64, w: int = 64
) -> np.ndarray:
    """Packed pixel masks (N, bytes) -> bool (N, 16, 16): ≥ `min_block_px` of a block's pixels."""
    g, b = cfg.grid, cfg.block
    m = np.unpackbits(mask_bits, axis=1)[:, : h * w].reshape(-1, g, b, g, b)
    return np.asarray(m.sum(axis=(2, 4)) >= cfg.min_block_px)


def nearest_depth(depth: np.ndarray, blocks: np.ndarray, cfg: DetectorConfig) -> float:
    """The median depth of the nearest target block (inf without any): depth (64, 64) m."""
    g, b = cfg.grid, cfg.block
    d = np.median(depth.reshape(g, b, g, b).transpose(0, 2, 1, 3).reshape(g, g, -1), -1)  # (g, g)
    return float(d[blocks].min()) if blocks.any() else float("inf")


# --- training -------------------------------------------------------------------------------
def with_height_channel(det: TargetDetector) -> TargetDetector:
    """A copy of `det` that also reads the height channel (`DetectorConfig.height`); the new
    input's first-layer weights start at zero, so the copy computes what `det` does until
    trained."""
    if det.cfg.height:
        raise ValueError("the detector already reads the height channel")
    net = DetectorNet(dataclasses.replace(det.cfg, height=True))
    state = det.net.state_dict()
    w = state["convs.0.weight"]  # (C, 4, 3, 3)
    state["convs.0.weight"] = torch.cat([w, torch.zeros_like(w[:, :1])], 1)
    net.load_state_dict(state)
    return TargetDetector(net)


def detector_loss(
    net: DetectorNet, data: dict[str, np.ndarray], idx: np.ndarray, flip: bool
) -> torch.Tensor:
    """BCE(visible) + BCE(8 column bins) + BCE(blocks, pos_weight) on the samples `idx`."""
    x = detector_input(data["rgb"][idx], data["depth"][idx], net.cfg)  # (B, 4 or 5, 64, 64)
    y_vis = torch.from_numpy(data["vis"][idx].astype(np.float32))  # (B,)
    y_bins = torch.from_numpy(head_bins(data["bins"][idx]).astype(np.float32))  # (B, 8)
    y_blk = torch.from_numpy(
        block_labels(data["mask"][idx], net.cfg).astype(np.float32)
    )  # (B, 16, 16)
    if flip:  # mirror the frame and its column labels
        x, y_bins, y_blk = x.flip(-1), y_bins.flip(-1), y_blk.flip(-1)
    color = torch.from_numpy(data["color"][idx].astype(np.int64))
    name = torch.from_numpy(data["name"][idx].astype(np.int64))
    vis, bins, blocks = net(x, color, name)
    loss = F.binary_cross_entropy_with_logits(vis, y_vis)
    loss = loss + F.binary_cross_entropy_with_logits(bins, y_bins)
    pw = torch.tensor(net.cfg.pos_weight)
    return loss + F.binary_cross_entropy_with_logits(blocks, y_blk, pos_weight=pw)


def _describe(data: dict[str, np.ndarray]) -> dict[str, Any]:
    return {"samples": len(data["vis"]), "visible": round(float(data["vis"].mean()), 4)}


def _steps(
    net: DetectorNet,
    data: dict[str, np.ndarray],
    opt: torch.optim.Optimizer,
    sched: torch.optim.lr_scheduler.LRScheduler,
    span: tuple[int, int],
    batch: int,
    seed: int,
    state_path: Path | None,
    save_every: int,
    log_every: int,
    progress: bool,
) -> list[float]:
    """Optimiser steps span[0]..span[1]-1; the losses. SIGTERM or Ctrl-C ends the current step,
    saves the resumable state (when `state_path`) and raises KeyboardInterrupt."""
    start, steps = span
    losses: list[float] = []
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=steps, initial=start, desc="detector", dynamic_ncols=True)
    stop = {"now": False}

    def _on_signal(_signum: int, _frame: Any) -> None:
        stop["now"] = True

    main = threading.current_thread() is threading.main_thread()
    old = (
        {sig: signal.signal(sig, _on_signal) for sig in (signal.SIGTERM, signal.SIGINT)}
        if main
        else {}
    )
    step = start
    try:
        for step in range(start, steps):
            if stop["now"]:
                raise KeyboardInterrupt(f"detector interrupted at step {step}")
            rng = np.random.default_rng([seed, step])  # the same batch whenever step `step` runs
            idx = rng.integers(0, len(data["vis"]), batch)
            loss = detector_loss(net, data, idx, flip=bool(rng.random() < 0.5))
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            sched.step()
            losses.append(float(loss.detach()))
            if bar is not None:
                bar.update(1)
                if step % 20 == 0:
                    bar.set_postfix(loss=f"{np.mean(losses[-50:]):.4f}")
            if (step + 1) % log_every == 0:
                log.info("detector step %d loss %.4f", step + 1, np.mean(losses[-log_every:]))
            if state_path is not None and (step + 1) % save_every == 0:
                save_state(state_path, {"detector": net}, opt, step + 1)
    except KeyboardInterrupt:
        if state_path is not None:  # steps start..step-1 are done
            save_state(state_path, {"detector": net}, opt, step)
            log.info("detector: interrupted, state saved at step %d to %s", step, state_path)
        raise
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)
        if bar is not None:
            bar.close()
    if state_path is not None and steps > start:
        save_state(state_path, {"detector": net}, opt, steps)
    return losses


def train_detector(
    data: dict[str, np.ndarray],
    steps: int,
    *,
    held: dict[str, np.ndarray] | None = None,
    batch: int = 64,
    lr: float = 2e-3,
    seed: int = 0,
    init: TargetDetector | None = None,
    cfg: DetectorConfig | None = None,
    state_path: Path | None = None,
    resume: bool = False,
    save_every: int = 500,
    log_every: int = 100,
    progress: bool = False,
    data_meta: dict[str, Any] | None = None,
) -> tuple[TargetDetector, dict[str, Any]]:
    """`steps` AdamW steps (one-cycle LR to `lr`) of `detector_loss` on random batches of `data`,
    from scratch (`cfg`) or from a copy of `init`. Batches are drawn from a per-step generator,
    so a run resumed from `state_path` (`--resume`) draws what the uninterrupted one would.
    Returns the detector and its metadata (loss, time, data, held-out `evaluate_detector`)."""
    torch.manual_seed(seed)
    if init is not None:
        net = DetectorNet(init.cfg)  # a trainable copy: the caller's detector stays as it is
        net.load_state_dict(init.net.state_dict())
    else:
        net = DetectorNet(cfg or DetectorConfig())
    opt = torch.optim.AdamW(net.parameters(), lr=lr, weight_decay=1e-4)
    start = 0
    if resume and state_path is not None and state_path.exists():
        start = min(steps, load_state(state_path, {"detector": net}, opt))
        log.info("detector: resumed at step %d from %s", start, state_path)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=lr, total_steps=max(1, steps))
    with warnings.catch_warnings():  # replaying the schedule without optimiser steps is intended
        warnings.simplefilter("ignore", UserWarning)
        for _ in range(start):
            sched.step()
    net.train()
    t0 = time.monotonic()
    losses = _steps(
        net, data, opt, sched, (start, steps), batch, seed, state_path, save_every, log_every,
        progress,
    )  # fmt: skip
    det = TargetDetector(net)  # eval mode, frozen
    k = max(1, min(50, len(losses) // 4))
    meta = metadata(
        model="detector",
        steps=steps,
        resumed_at=start or None,
        batch=batch,
        lr=lr,
        seed=seed,
        init=None if init is None else "given",
        first_loss=float(np.mean(losses[:k])) if losses else None,
        final_loss=float(np.mean(losses[-k:])) if losses else None,
        train_s=round(time.monotonic() - t0, 1),
        data={**(data_meta or {}), **_describe(data)},
    )
    if held is not None:
        meta["held_out"] = {**_describe(held), **evaluate_detector(det, held)}
    log.info("detector: %d steps, loss %s -> %s", steps, meta["first_loss"], meta["final_loss"])
    return det, meta


# --- evaluation -----------------------------------------------------------------------------
@torch.inference_mode()
def evaluate_detector(
    det: TargetDetector, data: dict[str, np.ndarray], thr: float = 0.5
) -> dict[str, Any]:
    """Precision / recall of "visible" and of the target blocks (each at `thr`), and the error of
    the target's nearest depth read through the predicted blocks on the true detections."""
    cfg = det.cfg
    vp, bp = [], []
    for k in range(0, len(data["vis"]), EVAL_CHUNK):
        s = slice(k, k + EVAL_CHUNK)
        v, _, bl = det.net(
            detector_input(data["rgb"][s], data["depth"][s], cfg),
            torch.from_numpy(data["color"][s].astype(np.int64)),
            torch.from_numpy(data["name"][s].astype(np.int64)),
        )
        vp.append(torch.sigmoid(v).numpy())
        bp.append(torch.sigmoid(bl).numpy())
    p, lab = np.concatenate(vp) > thr, data["vis"].astype(bool)
    blk, blab = np.concatenate(bp) > thr, block_labels(data["mask"], cfg)
    tp, btp = float((p & lab).sum()), float((blk & blab).sum())
    errs = []
    for i in np.flatnonzero(p & lab):
        dep = data["depth"][i].astype(np.float32)
        a, b = nearest_depth(dep, blk[i], cfg), nearest_depth(dep, blab[i], cfg)
        if np.isfinite(a) and np.isfinite(b):
            errs.append(abs(a - b))
    return {
        "visible_precision": round(tp / max(1.0, float(p.sum())), 4),
        "visible_recall": round(tp / max(1.0, float(lab.sum())), 4),
        "blocks_precision": round(btp / max(1.0, float(blk.sum())), 4),
        "blocks_recall": round(btp / max(1.0, float(blab.sum())), 4),
        "nearest_target_depth_abs_error_median_m": round(float(np.median(errs)), 3)
        if errs
        else None,
        "p90_m": round(float(np.percentile(errs, 90)), 3) if errs else None,
        "true_detections": len(errs),
    }


__all__ = [
    "block_labels",
    "detector_loss",
    "evaluate_detector",
    "gen_detector_data",
    "head_bins",
    "load_detector_data",
    "nearest_depth",
    "save_detector_data",
    "train_detector",
    "with_height_channel",
]
