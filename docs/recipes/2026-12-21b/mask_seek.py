"""python docs/recipes/2026-12-21b/mask_seek.py DET.pt N OFFSET OUT [SPLIT [K N]]

`evidence_seek.py` with the block detector of `mask_detector.py`: each of the 16×16 blocks of the
frame is placed on the world grid at its own median depth (at 5 m when clipped), so the target's
evidence lands where its pixels are, not at a column bin's median depth. A block adds the
log-odds of its probability (capped by the frame's "visible" probability; the training's
positive-block weight divided out) against PRIOR; blocks that show an obstacle within NEG_MAX_M
without the target refute their cell; per cell and frame the strongest positive, else the
weakest negative, counts. The stop needs a sure detection (> STOP_P) whose nearest target block
lies within NEAR_M (with K N: in K of the last N frames). Every other rule and constant is `evidence_seek.py`'s.
A diagnostic toward the reasoner's perception, not shipped.
"""

import importlib.util
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
import torch

from sparkd.models.planner import FlowPlanner
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import episode_line


def _module(name: str, path: str):  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
    spec.loader.exec_module(mod)  # type: ignore[union-attr]
    return mod


es = _module("evidence_seek", "docs/recipes/2026-12-21b/evidence_seek.py")
md = _module("mask_detector", "docs/recipes/2026-12-21b/mask_detector.py")
CAMERA_H, CEILING_H, DEPTH_MAX = 1.0, 2.5, 5.0


def _block_geometry(h: int, w: int, fov_deg: float) -> tuple[np.ndarray, np.ndarray]:
    """Per block: the bearing tangent of its centre column (16,) and the floor/ceiling plane's
    depth at its centre row (16,)."""
    f = (w / 2) / math.tan(math.radians(fov_deg) / 2)
    centre = (np.arange(md.GRID) + 0.5) * md.BLOCK
    u = (w / 2 - centre) / f
    dv = centre - h / 2
    with np.errstate(divide="ignore"):
        plane = np.where(dv > 0, CAMERA_H * f / dv, (CEILING_H - CAMERA_H) * f / -dv)
    return u, np.minimum(plane, DEPTH_MAX)


def perceive_blocks(det, rgb, depth, query, ev, pose) -> bool:  # type: ignore[no-untyped-def]
    with torch.inference_mode():
        v, _, bl = det(es.pd.tensor(rgb[None], depth[None]), *query)
    p_vis = float(torch.sigmoid(v))
    prob = np.minimum(torch.sigmoid(bl[0]).numpy(), p_vis)  # (16, 16)
    ev.last = (p_vis, prob)  # what this frame showed (read by 2026-12-21c/seek_stream.py)
    h, w = depth.shape
    g, b = md.GRID, md.BLOCK
    bd = np.median(depth.reshape(g, b, g, b).transpose(0, 2, 1, 3).reshape(g, g, -1), -1)
    u, plane = _block_geometry(h, w, 90.0)
    obstacle = (bd < 0.92 * plane[:, None]) & (bd < DEPTH_MAX - 0.05)
    odds = np.clip(prob, 1e-3, 1 - 1e-3)
    delta = np.log(odds / (1 - odds)) - math.log(md.POS_WEIGHT) - es.logit(es.PRIOR)
    keep = (delta > 0) | (obstacle & (bd <= es.NEG_MAX_M))
    fwd = np.minimum(bd, 5.0)
    cs, sn = math.cos(pose[2]), math.sin(pose[2])
    per_cell: dict[tuple[int, int], float] = {}
    for r, c in zip(*np.nonzero(keep), strict=True):
        x = pose[0] + cs * fwd[r, c] - sn * fwd[r, c] * u[c]
        y = pose[1] + sn * fwd[r, c] + cs * fwd[r, c] * u[c]
        rc = ev._cell(np.array([x, y]))
        if rc is None:
            continue
        dl = float(np.clip(delta[r, c], *es.STEP_CLIP))
        old = per_cell.get(rc)
        if old is None:
            per_cell[rc] = dl
        elif dl > 0:  # the strongest positive wins
            per_cell[rc] = max(old, dl)
        elif old < 0:  # no positive here: the weakest negative
            per_cell[rc] = min(old, dl)
    for rc, dl in per_cell.items():
        ev._add(rc, dl)
    target = prob > 0.5
    return p_vis > es.STOP_P and bool(target.any()) and float(bd[target].min()) <= es.NEAR_M


if __name__ == "__main__":
    torch.set_num_threads(1)
    det_path, n, off, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    split = sys.argv[5] if len(sys.argv) > 5 else "val"
    if len(sys.argv) > 7:  # K N: a sure detection in K of the last N frames to stop
        es.SURE_KN = (int(sys.argv[6]), int(sys.argv[7]))
    det = md.load_mask_detector(det_path)
    planner = FlowPlanner.load()
    rows, t0 = {}, time.monotonic()
    for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
        r, first, refuted = es.run(spec, planner, det, perceive_blocks)
        rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 3), r.end_reason,
                              round(first, 1), refuted]  # fmt: skip
        print(episode_line(off + i, r), "first_estimate", round(first, 1), "refuted", refuted,
              f"({time.monotonic() - t0:.0f} s)", flush=True)  # fmt: skip
        meta = dict(mode="mask_seek", det=det_path, sure_kn=es.SURE_KN, split=split, near_m=es.NEAR_M, prior=es.PRIOR,
                    go=es.GO, stop_p=es.STOP_P, eval_s=round(time.monotonic() - t0, 1),
                    columns=["success", "collision", "NE (m)", "end_reason", "first_estimate_s",
                             "refuted"])  # fmt: skip
        Path(out).write_text(json.dumps(dict(**meta, rows=rows), indent=1))
