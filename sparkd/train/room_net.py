"""Room-recogniser training: frames whose blocks are labelled by the room their surface lies in.

`gen_room_data` draws random poses (as the detector's data: uniform over the traversable space
and yaw, 0–3 pedestrians within 6 m) in the scenes of a split's VLN episodes and labels each of
the 16×16 blocks with the majority room kind of its pixels, each pixel back-projected to the
floor plan by its own depth into the scene's room boxes (privileged, for training only; walls,
people, nothing within the depth clip and surfaces outside every room box: no label, -1).
`train_room_net` fits `sparkd.models.room_net.RoomNet` with cross-entropy over the labelled
blocks (horizontal mirror on every other step; AdamW, `sparkd.train.common.fit`'s warm-up and
cosine schedule; resumable). `evaluate_room_net` reports block accuracy on held-out frames.

Ported from `docs/recipes/2026-12-22d/room_net.py` (`gen`, `train`, `eval`): `gen` draws the same
frames and labels as the recipe for the same arguments; the recipe's training used a one-cycle
schedule and drew batches from one generator, so this stage does not reproduce the shipped
weights bit for bit.
"""

from __future__ import annotations

import logging
import math
import time
import zlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F

from sparkd.models.room_net import RoomNet, RoomNetConfig, RoomRecogniser, room_input
from sparkd.sim.render import PEDESTRIAN_ID, WALL_ID
from sparkd.train.common import fit, load_arrays, metadata, save_arrays

log = logging.getLogger(__name__)

ALLOWED_SPLITS = ("train", "val")  # never the test split
BLOCK, MIN_PX = 4, 6  # a block is 4×4 pixels; it needs this many labelled pixels
DEPTH_CLIP_M = 5.0
PED_RADIUS, MAX_PEDS, PED_RANGE_M = 0.3, 3, (0.6, 6.0)
EVAL_CHUNK = 256


def pixel_rooms(
    scene: Any, pose: np.ndarray, depth: np.ndarray, ids: np.ndarray, fov_deg: float,
    labels: tuple[str, ...],
) -> np.ndarray:  # fmt: skip
    """(h, w) room-kind index per pixel (-1: none): the first room box holding the point the
    pixel's depth shows."""
    h, w = depth.shape
    f = (w / 2) / math.tan(math.radians(fov_deg) / 2)
    u = (w / 2 - (np.arange(w) + 0.5)) / f  # (w,) tan of each column's bearing
    d = depth.astype(np.float64)
    c, s = math.cos(pose[2]), math.sin(pose[2])
    x = pose[0] + c * d - s * d * u[None]  # (h, w) world m
    y = pose[1] + s * d + c * d * u[None]
    out = np.full((h, w), -1, np.int64)
    for r in scene.rooms:
        k = labels.index(r.label) if r.label in labels else -1
        inside = (x >= r.xmin) & (x <= r.xmax) & (y >= r.ymin) & (y <= r.ymax)
        out[inside & (out < 0)] = k
    out[(ids == WALL_ID) | (ids == PEDESTRIAN_ID) | (d >= DEPTH_CLIP_M - 0.05)] = -1
    return out


def block_labels(rooms: np.ndarray, grid: int) -> np.ndarray:
    """(h, w) per-pixel room index -> (grid, grid) the majority of each block's labelled pixels
    (-1 with fewer than MIN_PX of them)."""
    b = rooms.reshape(grid, BLOCK, grid, BLOCK).transpose(0, 2, 1, 3).reshape(grid, grid, -1)
    lab = np.full((grid, grid), -1, np.int64)
    for i in range(grid):
        for j in range(grid):
            v = b[i, j][b[i, j] >= 0]
            if len(v) >= MIN_PX:
                lab[i, j] = np.bincount(v).argmax()
    return lab


def gen_room_data(
    split: str,
    scenes: int,
    poses: int,
    seed_offset: int = 0,
    progress: Callable[[int], None] | None = None,
    *,
    cfg: RoomNetConfig | None = None,
) -> dict[str, np.ndarray]:
    """`poses` random frames in each distinct scene of the VLN episodes `seed_offset`..
    `seed_offset + scenes - 1` of `split`; `progress(1)` after each episode. Keys: rgb (N, 64, 64,
    3) uint8, depth (N, 64, 64) float16, lab (N, 16, 16) int8 room index (-1: none)."""
    from sparkd.sim.config import SimSettings
    from sparkd.sim.episodes import make_episodes
    from sparkd.sim.scenes import make_scene

    if split not in ALLOWED_SPLITS:
        raise ValueError(f"room data may come only from {ALLOWED_SPLITS}, not {split!r}")
    if scenes < 1 or poses < 1:
        raise ValueError(f"scenes ({scenes}) and poses ({poses}) must be >= 1")
    cfg = cfg or RoomNetConfig()
    sim = SimSettings()
    crc = zlib.crc32(split.encode()) % 1000  # not hash(): the same draws in every process
    rng = np.random.default_rng([23, seed_offset, scenes, poses, crc])  # the recipe's
    out: dict[str, list[np.ndarray]] = {"rgb": [], "depth": [], "lab": []}
    seen: set[tuple[str, int]] = set()
    t0 = time.monotonic()
    for spec in make_episodes("vln", split, scenes, seed_offset=seed_offset):
        key = (spec.scene_kind, spec.scene_seed)
        if key not in seen:
            seen.add(key)
            scene = make_scene(spec.scene_kind, spec.scene_seed, sim)
            ren = scene.renderer()
            cells = scene.cell_to_world(np.argwhere(scene.traversable))  # (K, 2) m
            for _ in range(poses):
                xy = cells[rng.integers(len(cells))]
                yaw = rng.uniform(-np.pi, np.pi)
                peds = cells[rng.integers(len(cells), size=int(rng.integers(0, MAX_PEDS + 1)))]
                dist = np.hypot(*(peds - xy).T)
                peds = peds[(dist > PED_RANGE_M[0]) & (dist < PED_RANGE_M[1])]
                pose = np.array([*xy, yaw])
                rgb, depth, ids = ren.render_with_ids(
                    pose, peds, PED_RADIUS, sim.image_width, sim.image_height, sim.fov_deg
                )
                rooms = pixel_rooms(scene, pose, depth, ids, sim.fov_deg, cfg.labels)
                out["rgb"].append(rgb)
                out["depth"].append(depth.astype(np.float16))
                out["lab"].append(block_labels(rooms, cfg.grid).astype(np.int8))
        if progress is not None:
            progress(1)
    data = {k: np.stack(v) for k, v in out.items()}
    log.info(
        "room data %s: %d scenes x %d poses (offset %d): %d frames, %.0f %% blocks labelled, %.0f s",
        split, len(seen), poses, seed_offset, len(data["lab"]),
        100 * float((data["lab"] >= 0).mean()), time.monotonic() - t0,
    )  # fmt: skip
    return data


def save_room_data(path: str | Path, data: dict[str, np.ndarray]) -> Path:
    """Write `gen_room_data`'s arrays to a compressed .npz (no pickle)."""
    return save_arrays(path, {k: data[k] for k in ("rgb", "depth", "lab")})


def load_room_data(path: str | Path) -> dict[str, np.ndarray]:
    return load_arrays(path)


def room_loss(
    net: RoomNet, data: dict[str, np.ndarray], idx: np.ndarray, flip: bool
) -> torch.Tensor:
    """Cross-entropy over the labelled blocks of frames `idx` (mirrored when `flip`)."""
    x = room_input(data["rgb"][idx], data["depth"][idx], net.cfg)  # (B, C, 64, 64)
    y = torch.from_numpy(data["lab"][idx].astype(np.int64))  # (B, 16, 16)
    if flip:
        x, y = x.flip(3), y.flip(2)
    return F.cross_entropy(net(x), y, ignore_index=-1)


def train_room_net(
    data: dict[str, np.ndarray],
    steps: int,
    *,
    held: dict[str, np.ndarray] | None = None,
    batch: int = 64,
    lr: float = 2e-3,
    seed: int = 0,
    cfg: RoomNetConfig | None = None,
    state_path: Path | None = None,
    resume: bool = False,
    progress: bool = False,
    data_meta: dict[str, Any] | None = None,
) -> tuple[RoomRecogniser, dict[str, Any]]:
    """`steps` AdamW steps on random batches of `data` (a per-step generator: a resumed run
    draws what the uninterrupted one would). Returns the recogniser and its metadata (loss,
    time, data, held-out `evaluate_room_net`)."""
    if not (data["lab"] >= 0).any():
        raise ValueError("the room data has no labelled block to learn from")
    torch.manual_seed(seed)
    net = RoomNet(cfg or RoomNetConfig())

    def loss(step: int) -> torch.Tensor:
        rng = np.random.default_rng([seed, step])
        idx = rng.integers(0, len(data["lab"]), batch)
        return room_loss(net, data, idx, flip=bool(step % 2))

    fitted = fit(
        {"room_net": net}, loss, steps=steps, lr=lr, state_path=state_path, resume=resume,
        weight_decay=1e-4, progress=progress, desc="room_net",
    )  # fmt: skip
    rec = RoomRecogniser(net)
    meta = metadata(
        model="room_net", batch=batch, lr=lr, seed=seed, **fitted,
        data={**(data_meta or {}), "frames": len(data["lab"])},
    )  # fmt: skip
    if held is not None:
        meta["held_out"] = {"frames": len(held["lab"]), **evaluate_room_net(rec, held)}
    return rec, meta


@torch.inference_mode()
def evaluate_room_net(rec: RoomRecogniser, data: dict[str, np.ndarray]) -> dict[str, Any]:
    """Block accuracy over the labelled blocks, and that of always saying the commonest label."""
    preds = []
    for k in range(0, len(data["lab"]), EVAL_CHUNK):
        s = slice(k, k + EVAL_CHUNK)
        preds.append(rec.net(room_input(data["rgb"][s], data["depth"][s], rec.cfg)).argmax(1))
    pred = torch.cat(preds).numpy()  # (N, 16, 16)
    lab = data["lab"].astype(np.int64)
    m = lab >= 0
    if not m.any():
        return {"labelled_blocks": 0, "block_accuracy": None, "majority_accuracy": None}
    common = np.bincount(lab[m]).max()
    return {
        "labelled_blocks": int(m.sum()),
        "block_accuracy": round(float((pred[m] == lab[m]).mean()), 4),
        "majority_accuracy": round(float(common / m.sum()), 4),
    }


__all__ = [
    "block_labels",
    "evaluate_room_net",
    "gen_room_data",
    "load_room_data",
    "pixel_rooms",
    "room_loss",
    "save_room_data",
    "train_room_net",
]
