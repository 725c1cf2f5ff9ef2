"""Benchmark episodes: seeded PointNav and VLN specs with reference paths and pedestrian patrols.

Episode i of a split uses seed `split_start + seed_offset + i`; everything about it (scene kind
and seed, start, goal, instruction, patrols) follows from that seed, so any process regenerates
the same episode. Specs are frozen, JSON-able, and stored one per line in `.jsonl` split files.
"""

from __future__ import annotations

import json
import math
import zlib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sparkd.sim.config import SCENE_KINDS, TASKS, SimSettings
from sparkd.sim.instructions import InstructionContext, bearing, compose
from sparkd.sim.patrols import PatrolSpec, make_patrols
from sparkd.sim.scenes import Scene, SceneObject, make_scene

__all__ = [
    "EpisodeSpec",
    "PatrolSpec",
    "make_episode",
    "make_episodes",
    "read_split_jsonl",
    "write_split_jsonl",
]


@dataclass(frozen=True, eq=False)
class EpisodeSpec:
    episode_id: str
    task: str
    split: str
    seed: int
    scene_kind: str
    scene_seed: int
    start: tuple[float, float, float]  # x, y, yaw
    goal: tuple[float, float]
    instruction: str | None
    target_object: str | None  # "green couch"
    reference_path: np.ndarray  # (P, 2)
    geodesic_m: float
    success_radius: float
    max_steps: int
    pedestrians: tuple[PatrolSpec, ...] = field(default_factory=tuple)
    target_index: int | None = None  # index into Scene.objects
    template: str | None = None  # instruction template name

    def scene(self, settings: SimSettings | None = None) -> Scene:
        return make_scene(self.scene_kind, self.scene_seed, settings)

    def to_dict(self) -> dict[str, object]:
        d = {k: getattr(self, k) for k in self.__dataclass_fields__}
        d["start"], d["goal"] = list(self.start), list(self.goal)
        d["reference_path"] = self.reference_path.tolist()
        d["pedestrians"] = [p.to_dict() for p in self.pedestrians]
        return d

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), separators=(",", ":"))

    @classmethod
    def from_dict(cls, d: dict[str, object]) -> EpisodeSpec:
        unknown = set(d) - set(cls.__dataclass_fields__)
        if unknown:
            raise ValueError(f"unknown episode fields {sorted(unknown)}")
        kw = dict(d)
        kw["start"] = tuple(float(v) for v in d["start"])  # type: ignore[attr-defined]
        kw["goal"] = tuple(float(v) for v in d["goal"])  # type: ignore[attr-defined]
        kw["reference_path"] = np.asarray(d["reference_path"], dtype=np.float64).reshape(-1, 2)
        kw["pedestrians"] = tuple(PatrolSpec.from_dict(p) for p in d.get("pedestrians", ()))  # type: ignore[attr-defined]
        if kw["task"] not in TASKS or kw["scene_kind"] not in SCENE_KINDS:
            raise ValueError(f"bad task / scene kind in episode {d.get('episode_id')!r}")
        return cls(**kw)  # type: ignore[arg-type]

    @classmethod
    def from_json(cls, text: str) -> EpisodeSpec:
        return cls.from_dict(json.loads(text))


def _target_choices(scene: Scene) -> list[int]:
    """Objects an instruction can name unambiguously by colour, name and room."""
    keys = [(o.color, o.name, o.room) for o in scene.objects]
    return [
        i
        for i, o in enumerate(scene.objects)
        if o.name not in ("door", "window", "whiteboard", "tv") and keys.count(keys[i]) == 1
    ]


def _object_phrase(scene: Scene, o: SceneObject) -> str:
    same = [p for p in scene.objects if p.name == o.name]
    return o.name if len(same) == 1 else o.label


def _sample_start(
    scene: Scene, goal: np.ndarray, cells: np.ndarray, rng: np.random.Generator, s: SimSettings
) -> tuple[np.ndarray, float] | None:
    g = scene.geodesic_to(goal)
    rc = scene.world_to_cell(cells)
    d = g[rc[:, 0], rc[:, 1]]
    target = float(rng.uniform(*s.geodesic_target_m))
    ok = (d >= s.geodesic_min_m) & (d <= s.geodesic_max_m)
    if not ok.any():
        return None
    near = ok & (np.abs(d - target) < 0.5)
    idx = np.flatnonzero(near) if near.any() else np.flatnonzero(ok)
    if not near.any():  # closest reachable distance to the target
        idx = idx[np.argsort(np.abs(d[idx] - target))[:20]]
    k = int(rng.choice(idx))
    return cells[k], float(d[k])


def _landmarks(scene: Scene, ref: np.ndarray, target: int) -> tuple[str | None, str | None]:
    """An object passed in the middle of the path, and one next to the target (if any)."""
    tgt = scene.objects[target]
    mid = ref[len(ref) // 4 : 3 * len(ref) // 4]
    landmark = near = None
    best_l = best_n = 1e9
    for i, o in enumerate(scene.objects):
        if i == target or o.name in ("door",):
            continue
        if len(mid):
            dl = float(np.min(o.distance_to(mid)))
            if dl < 1.2 and dl < best_l and np.hypot(*(o.center - tgt.center)) > 2.5:
                landmark, best_l = _object_phrase(scene, o), dl
        dn = float(np.hypot(*(o.center - tgt.center)))
        if dn < 2.5 and dn < best_n and o.name != tgt.name:
            near, best_n = _object_phrase(scene, o), dn
    return landmark, near


def _through_door(scene: Scene, ref: np.ndarray) -> bool:
    return any(float(np.min(np.hypot(*(ref - np.array(d.center)).T))) < 0.5 for d in scene.doors)


def make_episode(
    task: str, split: str, seed: int, settings: SimSettings | None = None
) -> EpisodeSpec:
    """The episode of `seed` (deterministic); raises RuntimeError if no valid one is found."""
    if task not in TASKS:
        raise ValueError(f"unknown task {task!r}; expected one of {TASKS}")
    s = settings or SimSettings()
    rng = np.random.default_rng([zlib.crc32(task.encode()), int(seed)])
    kind = SCENE_KINDS[int(rng.integers(len(SCENE_KINDS)))]
    for attempt in range(8):
        scene_seed = int(seed) * 8 + attempt
        scene = make_scene(kind, scene_seed, s)
        ok = scene.traversable & (scene.esdf > s.robot_radius + 0.2)
        cells = scene.cell_to_world(np.argwhere(ok))
        target: int | None = None
        for _ in range(6):
            if task == "vln":
                choices = _target_choices(scene)
                if not choices:
                    break
                target = int(rng.choice(choices))
                near = scene.objects[target].distance_to(cells) <= s.goal_object_max_m
                if not near.any():
                    continue
                goal = cells[int(rng.choice(np.flatnonzero(near)))]
            else:
                goal = cells[int(rng.integers(len(cells)))]
            found = _sample_start(scene, goal, cells, rng, s)
            if found is not None:
                break
        else:
            continue
        if found is None:
            continue
        start_xy, geo = found
        yaw = float(rng.uniform(-math.pi, math.pi))
        start = (round(float(start_xy[0]), 3), round(float(start_xy[1]), 3), round(yaw, 4))
        goal_t = (round(float(goal[0]), 3), round(float(goal[1]), 3))
        ref = np.round(scene.shortest_path(np.array(start[:2]), np.array(goal_t)), 3)
        instruction = target_name = template = None
        if task == "vln" and target is not None:
            o = scene.objects[target]
            landmark, near_obj = _landmarks(scene, ref, target)
            start_room = scene.room_at(start_xy)
            ctx = InstructionContext(
                obj=_object_phrase(scene, o),
                room=o.room,
                bearing_rad=bearing(start, o.center),
                landmark=landmark,
                near=near_obj,
                start_room=start_room if start_room not in (None, o.room) else None,
                door=_through_door(scene, ref),
            )
            template, instruction = compose(ctx, rng)
            target_name = o.label
        peds = make_patrols(scene, ref, rng, s)
        return EpisodeSpec(
            episode_id=f"{task}-{split}-{seed}",
            task=task,
            split=split,
            seed=int(seed),
            scene_kind=kind,
            scene_seed=scene_seed,
            start=start,
            goal=goal_t,
            instruction=instruction,
            target_object=target_name,
            reference_path=ref,
            geodesic_m=round(geo, 4),
            success_radius=s.success_radius(task),
            max_steps=s.episode_max_steps(geo),
            pedestrians=tuple(peds),
            target_index=target,
            template=template,
        )
    raise RuntimeError(f"no valid {task} episode for seed {seed} in a {kind} scene")


def make_episodes(
    task: str, split: str, n: int, seed_offset: int = 0, settings: SimSettings | None = None
) -> list[EpisodeSpec]:
    """Episodes 0..n-1 of a split: seeds split_start + seed_offset + i."""
    s = settings or SimSettings()
    lo, hi = s.split_range(split)
    if seed_offset < 0 or lo + seed_offset + n > hi:
        raise ValueError(
            f"{split} split holds seeds [{lo}, {hi}); offset {seed_offset} + n {n} overflows"
        )
    return [make_episode(task, split, lo + seed_offset + i, s) for i in range(n)]


def write_split_jsonl(path: str | Path, specs: Iterable[EpisodeSpec]) -> int:
    """Write one spec per line; returns the count."""
    n = 0
    with Path(path).open("w", encoding="utf-8") as f:
        for spec in specs:
            f.write(spec.to_json() + "\n")
            n += 1
    return n


def read_split_jsonl(path: str | Path) -> list[EpisodeSpec]:
    lines: Sequence[str] = Path(path).read_text(encoding="utf-8").splitlines()
    return [EpisodeSpec.from_json(line) for line in lines if line.strip()]
