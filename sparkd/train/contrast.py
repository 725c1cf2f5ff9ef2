"""Instruction-contrastive VLN samples: same observation, two instructions, two answers/trajectories.

For a random free pose (random yaw) in a TRAIN-split scene, the generator lists the objects the
robot sees (inside the FOV, < 5 m, line of sight on the occupancy grid — the same test as the
`target … visible` label of `sparkd.train.data.reasoning_labels`) and picks a PAIR whose bearings
differ by more than `min_sep_deg` and whose labels (colour + name) differ. For each object of the
pair it emits one sample of the current frame with

* an instruction naming that object (several templates of `sparkd.sim.instructions.TEMPLATES`,
  the direction word true to the pose),
* the privileged reasoning answer (`reasoning_labels`) computed with the world's goal moved to
  an approach point of that object (free cell within `goal_object_max_m` of its footprint,
  nearest to the robot), so `head`, `target … visible <side>`, `goal` and the action clause all
  refer to the named object,
* the privileged Expert's trajectory (`sparkd.sim.expert.Expert`) toward that approach point
  (robot frame, H = 12 waypoints at 0.25 s), and critic candidates / safety values built like
  `sparkd.train.data.rollout` does.

A pair is kept only if the two `head` words differ, each `head` points to its own object's side
and each expert trajectory heads closer to its own object than to the other one (so the two
members really contrast). Every sample gets its own episode id (pair p -> episodes 2p, 2p+1) and
t = 0, so `sparkd.train.data.history_index` yields the current frame repeated 8 times (as
`sparkd.train.evaluate.direction_check` feeds the VLM). The .npz has the keys/dtypes of
`data/train_vln.npz`. Only the train split (and val, for evaluation only) is accepted.

    python -m sparkd.train.contrast --pairs 3000 --out data/vln2/contrast.npz
"""

from __future__ import annotations

import logging
import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from sparkd.train.data import (
    _bearing,
    _line_of_sight,
    candidate_values,
    perturbed_candidates,
    reasoning_labels,
)

log = logging.getLogger(__name__)

ALLOWED_SPLITS = ("train", "val")
SEED_OFFSET = 20000  # train specs 20000.. differ from the existing VLN data (0..249)
KEYS = (
    "rgb",
    "depth",
    "pose",
    "goal",
    "traj",
    "cand",
    "value",
    "t",
    "episode",
    "answer",
    "instruction",
    "ep_success",
)
TEMPLATE_WEIGHTS = {  # towards_stop is the direction_check phrasing
    "towards_stop": 0.4,
    "turn_go": 0.1,
    "turn_walk": 0.1,
    "turn_approach": 0.1,
    "relative": 0.1,
    "room_front": 0.1,
    "find_wait": 0.1,
}
SIDE_WORDS = {
    "sharp left": 1,
    "left": 1,
    "ahead": 0,
    "right": -1,
    "sharp right": -1,
}


def is_visible(scene: Any, pose: np.ndarray, obj: Any, half_fov: float) -> bool:
    """The visibility test of `reasoning_labels`: in the FOV, < 5 m, line of sight."""
    b = _bearing(pose, obj.center)
    dist = float(obj.distance_to(pose[:2]))
    if abs(b) >= half_fov or dist >= 5.0:
        return False
    stop = float(np.linalg.norm(obj.center - pose[:2])) - dist + 0.1
    return _line_of_sight(scene, pose[:2], np.asarray(obj.center), stop)


def instruction_for(obj: Any, bearing_rad: float, rng: np.random.Generator) -> tuple[str, str]:
    """(template name, text) naming `obj` by colour + name and room."""
    from sparkd.sim.instructions import (
        _REL,
        _TURN,
        TEMPLATES,
        direction_class,
        direction_is_clear,
    )

    names = [
        n
        for n in TEMPLATE_WEIGHTS
        if "turn" not in TEMPLATES[n][1] or direction_is_clear(bearing_rad)
    ]
    w = np.array([TEMPLATE_WEIGHTS[n] for n in names])
    name = names[int(rng.choice(len(names), p=w / w.sum()))]
    d = direction_class(bearing_rad)
    text = TEMPLATES[name][0].format(
        obj=obj.label, room=obj.room, turn=_TURN[d], rel=_REL[d], landmark="", near=""
    )
    return name, text


def head_word(answer: str) -> str:
    return answer.split(" . ")[0][len("head ") :]


def traj_heading(traj: np.ndarray) -> float:
    p = traj[min(7, len(traj) - 1), :2]
    return math.atan2(float(p[1]), float(p[0]))


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


class SceneCache:
    """Free cells and per-object approach points of one scene."""

    def __init__(self, scene: Any, robot_radius: float, approach_max: float) -> None:
        self.scene = scene
        ok = scene.traversable & (scene.esdf > robot_radius + 0.2)
        self.cells = scene.cell_to_world(np.argwhere(ok))  # pose candidates
        ok_goal = scene.traversable & (scene.esdf > robot_radius + 0.1)
        goal_cells = scene.cell_to_world(np.argwhere(ok_goal))
        self.approach: list[np.ndarray] = []
        for o in scene.objects:
            near = o.distance_to(goal_cells) <= approach_max
            self.approach.append(goal_cells[near])


def _pair_samples(
    world: Any, cache: SceneCache, i: int, j: int, rng: np.random.Generator, half_fov: float
) -> list[dict[str, Any]] | None:
    """The two samples of pair (i, j) at the world's current pose, or None if they don't contrast."""
    from sparkd.sim.expert import Expert
    from sparkd.sim.robot import world_to_robot

    pose = world.pose
    objs = world.scene.objects
    obs = world.observe()
    bear = {k: _bearing(pose, objs[k].center) for k in (i, j)}
    out = []
    for me, other in ((i, j), (j, i)):
        cand_goals = cache.approach[me]
        if not len(cand_goals):
            return None
        goal = cand_goals[int(np.argmin(np.linalg.norm(cand_goals - pose[:2], axis=1)))]
        world.goal = np.asarray(goal, dtype=np.float64)
        world._goal_field = None  # recompute the geodesic field for the new goal
        if world.geodesic_from(pose[:2]) < 1.3:  # "stop" heads carry no direction
            return None
        expert = Expert(world)
        plan = expert.plan_full(world)
        labels = reasoning_labels(world, objs[me], half_fov)
        answer = labels.answer()
        side = SIDE_WORDS.get(head_word(answer))
        b = bear[me]
        if side is None or (side != 0 and side != np.sign(b)) or (side == 0 and abs(b) > 0.6):
            return None
        if "not visible" in answer:
            return None
        h = traj_heading(plan.traj)
        if float(np.linalg.norm(plan.traj[-1, :2])) < 0.3:
            return None
        if abs(_wrap(h - b)) >= abs(_wrap(h - bear[other])):
            return None
        cand = perturbed_candidates(plan, rng)
        values = candidate_values(world, cand)
        _, text = instruction_for(objs[me], b, rng)
        out.append(
            {
                "rgb": obs.rgb,
                "depth": obs.depth.astype(np.float16),
                "pose": pose.astype(np.float32),
                "goal": world_to_robot(pose, world.goal).astype(np.float32),
                "traj": plan.traj.astype(np.float32),
                "cand": cand.astype(np.float16),
                "value": np.asarray(values, np.float32),
                "answer": answer,
                "instruction": text,
                "bearing": b,
            }
        )
    if head_word(out[0]["answer"]) == head_word(out[1]["answer"]):
        return None
    return out


def visible_pairs(
    scene: Any, pose: np.ndarray, half_fov: float, min_sep_deg: float
) -> list[tuple[int, int]]:
    objs = scene.objects
    vis = [k for k, o in enumerate(objs) if is_visible(scene, pose, o, half_fov)]
    pairs = []
    for a in range(len(vis)):
        for b in range(a + 1, len(vis)):
            i, j = vis[a], vis[b]
            if objs[i].label == objs[j].label:
                continue
            # the named label must be unambiguous among the visible objects
            if sum(objs[k].label == objs[i].label for k in vis) > 1:
                continue
            if sum(objs[k].label == objs[j].label for k in vis) > 1:
                continue
            sep = abs(_wrap(_bearing(pose, objs[i].center) - _bearing(pose, objs[j].center)))
            if sep > math.radians(min_sep_deg):
                pairs.append((i, j))
    return pairs


def generate_pairs(
    n_pairs: int,
    *,
    split: str = "train",
    seed_offset: int = SEED_OFFSET,
    seed: int = 0,
    poses_per_spec: int = 12,
    min_sep_deg: float = 40.0,
    max_specs: int | None = None,
    progress: bool = False,
    for_eval: bool = False,
) -> dict[str, np.ndarray]:
    """`n_pairs` contrastive pairs (2 samples each) from specs seed_offset.. of `split`.

    `for_eval=True` builds an evaluation set (e.g. the instruction-sensitivity check of
    `sparkd.train.evaluate.visible_direction_check`), which may come from the test split; training
    data never does."""
    if split not in ALLOWED_SPLITS and not (for_eval and split == "test"):
        raise ValueError(f"contrastive data may come only from {ALLOWED_SPLITS}, not {split!r}")
    from sparkd.sim.config import SimSettings
    from sparkd.sim.episodes import make_episode
    from sparkd.sim.world import World

    s = SimSettings()
    lo, hi = s.split_range(split)
    rng = np.random.default_rng([seed, seed_offset, 7])
    half_fov = math.radians(s.fov_deg) / 2
    samples: list[dict[str, Any]] = []
    n_specs = tries = 0
    t0 = time.monotonic()
    while len(samples) < 2 * n_pairs:
        if max_specs is not None and n_specs >= max_specs:
            break
        if lo + seed_offset + n_specs >= hi:
            raise ValueError(f"{split} split exhausted at offset {seed_offset + n_specs}")
        spec = make_episode("vln", split, lo + seed_offset + n_specs, s)
        n_specs += 1
        try:
            world = World(spec)
        except ValueError as e:  # a patrol route the scene cannot realise: skip the spec
            log.warning("skip %s: %s", spec.episode_id, e)
            continue
        cache = SceneCache(world.scene, s.robot_radius, s.goal_object_max_m)
        if not len(cache.cells):
            continue
        for _ in range(poses_per_spec):
            if len(samples) >= 2 * n_pairs:
                break
            tries += 1
            xy = cache.cells[int(rng.integers(len(cache.cells)))]
            yaw = float(rng.uniform(-math.pi, math.pi))
            world.robot.pose[:] = np.array([xy[0], xy[1], yaw])
            world.robot.set_plan(None)
            world.robot.v = world.robot.w = 0.0
            pairs = visible_pairs(world.scene, world.pose, half_fov, min_sep_deg)
            if not pairs:
                continue
            for pi in rng.permutation(len(pairs))[:3]:  # at most one pair per pose
                i, j = pairs[int(pi)]
                try:
                    got = _pair_samples(world, cache, i, j, rng, half_fov)
                except ValueError as e:
                    log.warning("skip pair in %s: %s", spec.episode_id, e)
                    got = None
                if got is not None:
                    samples.extend(got)
                    break
        if progress and n_specs % 20 == 0:
            log.info(
                "specs %d poses %d pairs %d (%.1f s)",
                n_specs,
                tries,
                len(samples) // 2,
                time.monotonic() - t0,
            )
    return _pack(samples, n_specs=n_specs, poses=tries, seconds=time.monotonic() - t0)


def _pack(samples: list[dict[str, Any]], **meta: Any) -> dict[str, np.ndarray]:
    n = len(samples)
    if n == 0:
        raise RuntimeError("no contrastive pairs found")
    out: dict[str, np.ndarray] = {
        "rgb": np.stack([x["rgb"] for x in samples]).astype(np.uint8),
        "depth": np.stack([x["depth"] for x in samples]).astype(np.float16),
        "pose": np.stack([x["pose"] for x in samples]).astype(np.float32),
        "goal": np.stack([x["goal"] for x in samples]).astype(np.float32),
        "traj": np.stack([x["traj"] for x in samples]).astype(np.float32),
        "cand": np.stack([x["cand"] for x in samples]).astype(np.float16),
        "value": np.stack([x["value"] for x in samples]).astype(np.float32),
        "t": np.zeros(n, np.int32),
        "episode": np.arange(n, dtype=np.int32),  # pair p = episodes 2p, 2p+1
        "answer": np.asarray([x["answer"] for x in samples]).astype(str),
        "instruction": np.asarray([x["instruction"] for x in samples]).astype(str),
        "ep_success": np.ones(n, bool),
        "bearing": np.asarray([x["bearing"] for x in samples], np.float32),
    }
    out["_meta"] = np.asarray(str(meta))
    return out


def save(data: dict[str, np.ndarray], path: str | Path) -> None:
    """Write the train_vln.npz keys (+ `bearing` of the named object, robot frame, rad)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez(path, **{k: v for k, v in data.items() if not k.startswith("_")})


def main(argv: list[str] | None = None) -> int:
    import argparse

    ap = argparse.ArgumentParser(description="instruction-contrastive VLN pairs (train split)")
    ap.add_argument("--pairs", type=int, default=3000)
    ap.add_argument("--out", default="data/vln2/contrast.npz")
    ap.add_argument("--split", default="train", choices=ALLOWED_SPLITS)
    ap.add_argument("--seed-offset", type=int, default=SEED_OFFSET)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--poses-per-spec", type=int, default=12)
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
    import torch

    torch.set_num_threads(1)
    t0 = time.monotonic()
    data = generate_pairs(
        args.pairs,
        split=args.split,
        seed_offset=args.seed_offset,
        seed=args.seed,
        poses_per_spec=args.poses_per_spec,
        progress=True,
    )
    save(data, args.out)
    log.info(
        "wrote %s: %d samples (%d pairs) in %.1f s; %s",
        args.out,
        len(data["t"]),
        len(data["t"]) // 2,
        time.monotonic() - t0,
        data["_meta"],
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
