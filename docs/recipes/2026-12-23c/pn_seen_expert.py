"""python docs/recipes/2026-12-23c/pn_seen_expert.py N OFFSET OUT [SPLIT] [people=all|seen] [memory=S]

A bound, not a policy: the privileged PointNav expert (true map, geodesic field; `sparkd.sim.expert`)
in closed loop, idealized, on N episodes from OFFSET. With people=all it sees every pedestrian's
true state, as it does when it makes the training data. With people=seen it plans only around the
pedestrians the robot's own camera shows: a walker counts as seen in a plan if removing it from the
frame takes pedestrian pixels away (`SceneRenderer.render_with_ids`, the robot's 64x64, 90°, 5 m
camera). A walker seen within the last `memory` seconds (default 0) is kept at its last seen state,
moved on at its last seen velocity. Everything else the expert uses (the map, the walker's intent
when it stands still) is unchanged, so the arms differ only in which walkers it knows about.
Writes OUT (per-episode rows + summary, the format of docs/recipes/2026-12-14/paired_test.py).
"""

import json
import sys
import time
from typing import Any

import numpy as np

from sparkd.sim import controllers
from sparkd.sim.episodes import make_episodes
from sparkd.sim.expert import Expert
from sparkd.sim.render import PEDESTRIAN_ID
from sparkd.train.evaluate import episode_line, run_pointnav, save_rows


class _SeenCrowd:
    """The crowd as the expert reads it, restricted to the known walkers `idx`."""

    def __init__(self, crowd: Any, idx: np.ndarray) -> None:
        self._crowd, self._idx = crowd, idx
        self.settings = crowd.settings
        self.preferred = np.asarray(crowd.preferred)[idx]
        self.distracted = np.asarray(crowd.distracted)[idx]


class _SeenWorld:
    def __init__(self, world: Any, states: np.ndarray, idx: np.ndarray) -> None:
        self._world, self._states = world, states
        self.crowd = _SeenCrowd(world.crowd, idx)

    def pedestrian_states(self) -> np.ndarray:
        return self._states

    def __getattr__(self, name: str) -> Any:
        return getattr(self._world, name)


class SeenExpert(Expert):
    """The expert planning around the walkers the robot's camera shows (plus a short memory)."""

    memory_s = 0.0
    seen_plans = 0
    plans = 0

    def __init__(self, world: Any) -> None:
        super().__init__(world)
        self._last: dict[int, tuple[float, np.ndarray]] = {}  # walker -> (time seen, state)

    def _visible(self, world: Any) -> list[int]:
        pose, pos, radius, w, h, fov = world._camera()
        ren = world.scene.renderer()
        ids = ren.render_with_ids(pose, pos, radius, w, h, fov)[2]
        n_all = int((ids == PEDESTRIAN_ID).sum())
        if n_all == 0:
            return []
        rel = pos - pose[:2]
        near = np.flatnonzero(np.linalg.norm(rel, axis=1) < world.settings.sim.depth_max + 1.0)
        seen = []
        for i in near:
            others = np.delete(pos, i, axis=0)
            n_wo = int((ren.render_with_ids(pose, others, radius, w, h, fov)[2] == PEDESTRIAN_ID).sum())
            if n_wo < n_all:
                seen.append(int(i))
        return seen

    def plan_full(self, world: Any):  # type: ignore[override]
        now = float(world.time)
        states = world.pedestrian_states()
        for i in self._visible(world):
            self._last[i] = (now, states[i].copy())
        idx, known = [], []
        for i, (t, s) in sorted(self._last.items()):
            age = now - t
            if age > self.memory_s + 1e-9:
                continue
            s = s.copy()
            s[:2] += age * s[2:]
            idx.append(i)
            known.append(s)
        SeenExpert.plans += 1
        SeenExpert.seen_plans += bool(idx)
        arr = np.asarray(known, dtype=np.float64).reshape(-1, 4)
        return super().plan_full(_SeenWorld(world, arr, np.asarray(idx, dtype=int)))


n, off, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
rest = sys.argv[4:]
split = rest.pop(0) if rest and "=" not in rest[0] else "val"
opt = dict(a.split("=", 1) for a in rest)
if set(opt) - {"people", "memory"}:
    raise SystemExit(f"unknown options {sorted(set(opt) - {'people', 'memory'})}")
people = opt.get("people", "all")
SeenExpert.memory_s = float(opt.get("memory", 0.0))
controllers.ORACLES["expert_seen"] = SeenExpert
name = {"all": "expert", "seen": "expert_seen"}[people]
print(f"people={people} memory_s={SeenExpert.memory_s}", flush=True)
rows = []
t0 = time.monotonic()
for i, spec in enumerate(make_episodes("pointnav", split, n, seed_offset=off)):
    r = run_pointnav(spec, None, controller=name)
    rows.append(r)
    print(episode_line(off + i, r), flush=True)
meta = dict(split=split, offset=off, options=opt, eval_s=round(time.monotonic() - t0, 1))
if people == "seen":
    meta["plans_with_a_known_walker"] = round(SeenExpert.seen_plans / max(SeenExpert.plans, 1), 3)
print(json.dumps(save_rows(out, rows, **meta)), flush=True)
