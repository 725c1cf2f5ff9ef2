"""python docs/recipes/2026-12-21b/onpolicy_frames.py DET.pt N OFFSET OUT.npz [SPLIT]

DAgger for the target detector: the frames that `mask_seek.py`'s closed loop itself visits
(driven by DET), every EVERY-th plan, labelled by what the camera shows (`World.surface_ids`:
`vis`, `bins`, `mask` as `pixel_detector.py gen` makes them) for the episode's own query, and
for one near-miss query (a colour or name of an object in the frame, not the target's). In
closed loop the detector stops at a brown bench for a brown desk, a teal desk for a teal
cabinet: close-up views of look-alikes, which random poses rarely give. Use with a TRAIN split.
"""

import importlib.util
import sys
import time

import numpy as np
import torch


def _module(name: str, path: str):  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
    spec.loader.exec_module(mod)  # type: ignore[union-attr]
    return mod


ms = _module("mask_seek", "docs/recipes/2026-12-21b/mask_seek.py")
es, md, pd = ms.es, ms.md, ms.es.pd
EVERY = 3  # plans

if __name__ == "__main__":
    from sparkd.models.planner import FlowPlanner
    from sparkd.sim.episodes import make_episodes

    torch.set_num_threads(1)
    det_path, n, off, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    split = sys.argv[5] if len(sys.argv) > 5 else "train"
    det = md.load_mask_detector(det_path)
    planner = FlowPlanner.load()
    keep: dict[str, list] = {k: [] for k in ("rgb", "depth", "color", "name", "vis", "bins", "px", "mask")}
    rng = np.random.default_rng(off)
    count = [0]

    def record(det_, rgb, depth, query, ev, pose, world):  # type: ignore[no-untyped-def]
        count[0] += 1
        if count[0] % EVERY:
            return
        ids = world.surface_ids()
        objs = world.scene.objects
        shown = {objs[i].label for i in np.unique(ids[ids >= 0])}
        c0, n0 = world.spec.target_object.split()
        queries = [(c0, n0)]
        near = [(c, n) for lab in sorted(shown) for c, n in [lab.split()]
                if (c == c0) != (n == n0) and c in pd.COLORS and n in pd.NAMES]  # fmt: skip
        if near:
            c, n = near[int(rng.integers(len(near)))]
            queries.append((c, n))
        for c, n in queries:
            mask = np.zeros(ids.shape, bool)
            for i, o in enumerate(objs):
                if o.label == f"{c} {n}":
                    mask |= ids == i
            keep["rgb"].append(rgb)
            keep["depth"].append(depth.astype(np.float16))
            keep["color"].append(pd.COLORS.index(c))
            keep["name"].append(pd.NAMES.index(n))
            keep["px"].append(int(mask.sum()))
            keep["vis"].append(int(mask.sum()) >= pd.MIN_PX)
            keep["bins"].append(mask.reshape(ids.shape[0], pd.BINS, -1).sum(axis=(0, 2)) >= 2)
            keep["mask"].append(np.packbits(mask))

    t0 = time.monotonic()
    for i, spec in enumerate(make_episodes("vln", split, n, seed_offset=off)):
        world_ref: list = []

        def perceive(det_, rgb, depth, query, ev, pose):  # type: ignore[no-untyped-def]
            record(det_, rgb, depth, query, ev, pose, world_ref[0])
            return ms.perceive_blocks(det_, rgb, depth, query, ev, pose)

        import sparkd.sim.world as W

        orig_init = W.World.__init__

        def init(self, *a, **k):  # type: ignore[no-untyped-def]
            orig_init(self, *a, **k)
            world_ref[:] = [self]

        W.World.__init__ = init  # the recipe's `run` builds the world itself
        try:
            r, _, _ = es.run(spec, planner, det, perceive)
        finally:
            W.World.__init__ = orig_init
        print(f"{off + i} success {int(r.success)} {r.end_reason}: {len(keep['vis'])} samples, "
              f"{np.mean(keep['vis']):.2f} visible ({time.monotonic() - t0:.0f} s)", flush=True)  # fmt: skip
        np.savez(out, **{k: np.stack(v) if k in ("rgb", "depth", "bins", "mask") else np.array(v)
                         for k, v in keep.items()})  # fmt: skip  (after every episode)
    print(f"{out}: {len(keep['vis'])} samples")
