"""python docs/recipes/2026-12-21e/confusion.py SCENES OFFSET OUT [DETECTOR]

Which names the detector takes for which: random poses (20 per scene) in the scenes of the VLN
val episodes OFFSET.. OFFSET+SCENES-1; for every object the frame shows (>= 30 pixels) the
detector is asked for its own label and for its colour with every other name not shown.
Prints P(visible > 0.5) per (shown name -> queried name) pair, by the object's distance, and
writes OUT (JSON)."""

import json
import sys
from collections import defaultdict

import numpy as np
import torch

from sparkd.models.detector import TargetDetector, detector_input
from sparkd.sim.config import SimSettings
from sparkd.sim.episodes import make_episodes
from sparkd.sim.scenes import make_scene

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
det = TargetDetector.load(sys.argv[4] if len(sys.argv) > 4 else None)
cfg, sim = det.cfg, SimSettings()
rng = np.random.default_rng(5)
hits: dict = defaultdict(list)  # (shown, queried, near) -> [fired]
seen = set()
for spec in make_episodes("vln", "val", n, seed_offset=off):
    if (spec.scene_kind, spec.scene_seed) in seen:
        continue
    seen.add((spec.scene_kind, spec.scene_seed))
    scene = make_scene(spec.scene_kind, spec.scene_seed, sim)
    ren = scene.renderer()
    cells = scene.cell_to_world(np.argwhere(scene.traversable))
    labels = [o.label for o in scene.objects]
    for _ in range(20):
        xy = cells[rng.integers(len(cells))]
        rgb, depth, ids = ren.render_with_ids(np.array([*xy, rng.uniform(-np.pi, np.pi)]), np.zeros((0, 2)), 0.3, sim.image_width, sim.image_height, sim.fov_deg)
        counts = np.bincount(ids[ids >= 0].ravel(), minlength=len(labels))
        shown_labels = {labels[i] for i in np.flatnonzero(counts >= cfg.min_px)}
        qs = []
        for i in np.flatnonzero(counts >= 30):
            o = scene.objects[i]
            if o.name not in cfg.names or o.color not in cfg.colors:
                continue
            near = bool(np.median(depth[ids == i]) < 2.0)
            for name in cfg.names:
                lab = f"{o.color} {name}"
                if name != o.name and lab in shown_labels:
                    continue
                qs.append((o.name, name, near, cfg.colors.index(o.color), cfg.names.index(name)))
        if not qs:
            continue
        x = detector_input(rgb[None], depth[None], cfg).expand(len(qs), -1, -1, -1)
        with torch.inference_mode():
            v, _, _ = det.net(x, torch.tensor([q[3] for q in qs]), torch.tensor([q[4] for q in qs]))
        for q, p in zip(qs, torch.sigmoid(v).tolist(), strict=True):
            hits[(q[0], q[1], q[2])].append(p > 0.5)
res = {f"{a}->{b}|{'near' if c else 'far'}": [float(np.mean(h)), len(h)] for (a, b, c), h in hits.items()}
json.dump(res, open(out, "w"), indent=0)
for near in (True, False):
    own = [np.mean(h) for (a, b, c), h in hits.items() if a == b and c == near]
    other = [x for (a, b, c), h in hits.items() if a != b and c == near for x in h]
    print(f"{'near (< 2 m)' if near else 'far'}: recall {np.mean([x for (a, b, c), h in hits.items() if a == b and c == near for x in h]):.3f}  FP other names {np.mean(other):.3f} ({len(other)})")
worst = sorted(((np.mean(h), a, b, c, len(h)) for (a, b, c), h in hits.items() if a != b and len(h) >= 10), reverse=True)[:25]
for m, a, b, c, k in worst:
    print(f"  {a:>10} taken for {b:<10} {'near' if c else 'far '} {m:.2f} ({k})")
