"""python docs/recipes/2026-12-22/extent_check.py SCENES OFFSET OUT [PRIOR|-] [TOP_TOL_M]

Offline check of `sparkd.models.extent` (no closed loop): in the scenes of the VLN val episodes
OFFSET.., views of every judged object from 0.8–3.5 m, facing it (±15°). Per view: the object's
`Extent` from its true pixels (the renderer's ids, as blocks) and from the shipped detector's
blocks for its own label, and for every same-colour other name that the frame does not show and
the detector fires on (visible > 0.5): the extent of what it fired on. Each is judged against the
prior as if three frames had measured the same (`SizePrior.check`). Prints the share that fits,
by name: the true object should fit (else a false veto), a look-alike should not (a true veto).
Writes OUT (JSON).
"""

import json
import sys
from collections import defaultdict

import numpy as np
import torch

from sparkd.models.detector import TargetDetector
from sparkd.models.extent import SizePrior, measure
from sparkd.sim.config import SimSettings
from sparkd.sim.episodes import make_episodes
from sparkd.sim.scenes import make_scene

torch.set_num_threads(1)
n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
prior = SizePrior.load(sys.argv[4] if len(sys.argv) > 4 and sys.argv[4] != "-" else None)
if len(sys.argv) > 5:  # another TOP_TOL_M to try
    import sparkd.models.extent as extent

    extent.TOP_TOL_M = float(sys.argv[5])
det = TargetDetector.load()
sim = SimSettings()
rng = np.random.default_rng(11)
fits: dict = defaultdict(list)  # (kind, name[, queried]) -> [fits]
errs: dict = defaultdict(list)  # name -> true-mask top error
seen = set()
for spec in make_episodes("vln", "val", n, seed_offset=off):
    if (spec.scene_kind, spec.scene_seed) in seen:
        continue
    seen.add((spec.scene_kind, spec.scene_seed))
    scene = make_scene(spec.scene_kind, spec.scene_seed, sim)
    ren = scene.renderer()
    cells = scene.cell_to_world(np.argwhere(scene.traversable))
    for k, o in enumerate(scene.objects):
        if not prior.judged(o.name) or o.name not in det.cfg.names or o.color not in det.cfg.colors:
            continue
        d = o.distance_to(cells)
        ok = np.flatnonzero((d > 0.8) & (d < 3.5))
        for i in rng.choice(ok, size=min(3, len(ok)), replace=False) if len(ok) else []:
            xy = cells[i]
            v = o.center - xy
            yaw = float(np.arctan2(v[1], v[0]) + rng.uniform(-0.26, 0.26))
            rgb, depth, ids = ren.render_with_ids(np.array([*xy, yaw]), np.zeros((0, 2)), 0.3, sim.image_width, sim.image_height, sim.fov_deg)
            px = (ids == k).reshape(16, 4, 16, 4).sum(axis=(1, 3))
            if (ids == k).sum() < 30:
                continue
            e = measure(depth, (px >= 3).astype(np.float32))
            if e is not None:
                fits[("true-mask", o.name)].append(bool(prior.check(o.name, [e] * 3)))
                if not e.cut_top:
                    errs[o.name].append(e.top_m - o.height)
            got = det.detect(rgb, depth, det.query(o.label))
            if got.visible > 0.5:
                e = measure(depth, got.blocks)
                if e is not None:
                    fits[("detector", o.name)].append(bool(prior.check(o.name, [e] * 3)))
            shown = {scene.objects[j].label for j in np.unique(ids[ids >= 0]) if (ids == j).sum() >= 6}
            for name in det.cfg.names:
                lab = f"{o.color} {name}"
                if name == o.name or lab in shown or not prior.judged(name):
                    continue
                got = det.detect(rgb, depth, det.query(lab))
                if got.visible <= 0.5:
                    continue
                e = measure(depth, got.blocks)
                if e is not None:
                    fits[("look-alike", o.name, name)].append(bool(prior.check(name, [e] * 3)))
res = {"|".join(k): [float(np.mean(v)), len(v)] for k, v in fits.items()}
res["top_error_true_mask"] = {k: [float(np.mean(v)), float(np.std(v)), len(v)] for k, v in errs.items()}
with open(out, "w") as fh:
    json.dump(res, fh, indent=0)
for kind in ("true-mask", "detector"):
    allv = [x for k, v in fits.items() if k[0] == kind for x in v]
    print(f"{kind}: fits {np.mean(allv):.3f} of {len(allv)}")
    for k, v in sorted(fits.items()):
        if k[0] == kind:
            print(f"   {k[1]:>10} {np.mean(v):.2f} ({len(v)})")
la = [x for k, v in fits.items() if k[0] == "look-alike" for x in v]
print(f"look-alikes fired on: fit {np.mean(la):.3f} of {len(la)} (vetoed {1 - np.mean(la):.3f})")
for k, v in sorted(fits.items(), key=lambda kv: -len(kv[1])):
    if k[0] == "look-alike" and len(v) >= 3:
        print(f"   {k[1]:>10} taken for {k[2]:<10} vetoed {1 - np.mean(v):.2f} ({len(v)})")
for k, v in sorted(errs.items()):
    print(f"   top error {k:>10} {np.mean(v):+.3f} ± {np.std(v):.3f} ({len(v)})")
