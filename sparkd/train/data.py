"""Training data from the TRAIN split: DAgger-style noisy rollouts of the privileged Expert.

For each train episode the robot executes the expert's plan, except during randomly placed
segments where it executes a perturbed plan (rotated, slowed, noisy) to visit off-expert states;
every state is relabelled by the expert (DART/DAgger-style). Every 0.5 s of sim time a sample is
recorded: the 64×64 RGB-D observation, the robot-frame goal, the expert trajectory (H,3), critic
candidates with their privileged safety values (`sparkd.models.critic.safety_value`), and for
VLN episodes the privileged reasoning answer (`sparkd.models.reasoning`). The VLM's 8-frame
history is the previous samples of the same episode (0.5 s apart, the reasoner's cycle).
Only `split="train"` (and "val" for model selection) is accepted; never the test split.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sparkd.models.critic import safety_value
from sparkd.models.reasoning import ReasoningLabels

log = logging.getLogger(__name__)

RECORD_EVERY = 10  # ticks (0.5 s at dt = 0.05)
REPLAN_EVERY = 5  # ticks (0.25 s)
N_CRITIC = 16  # critic candidates per sample
AT_GOAL_M = 1.0  # "stop" once this close (geodesic) to the goal
ALLOWED_SPLITS = ("train", "val")
VISIBILITY = ("geometric", "pixels")
VISIBLE_MIN_PX = 6  # pixels of a 64×64 frame that make the target "visible" (visibility=pixels)


@dataclass(frozen=True)
class DataSettings:
    noise_prob: float = 0.3  # chance that a 1 s segment executes a perturbed plan
    max_stop_s: float = 2.0  # keep recording this long once at the goal, then end
    seed: int = 0
    # DAgger / on-policy critic data: a planner checkpoint folder ("" = shipped) executes its own
    # randomly selected candidate (the expert takes over for `beta` of the 1 s segments); the
    # recorded critic candidates are then that planner's N_c samples, and `traj` stays the
    # expert's relabel of the visited state.
    policy: str | None = None
    beta: float = 0.2
    # share of pedestrians that do not see the robot in these rollouts (None: the world's own,
    # 0.15); raised, it makes walkers closing in on the robot, and the expert's escapes, common
    distracted_share: float | None = None
    # what "the target is visible" means in the reasoning answer: "geometric" (its centre inside
    # the camera cone, < 5 m, line of sight on the occupancy grid; the shipped checkpoints'
    # data) or "pixels" (at least `VISIBLE_MIN_PX` of the frame show it, at any distance, as the
    # camera does: `SceneRenderer.render_with_ids`)
    visibility: str = "geometric"

    def __post_init__(self) -> None:
        if self.visibility not in VISIBILITY:
            raise ValueError(f"visibility must be one of {VISIBILITY}, got {self.visibility!r}")


# --- trajectory perturbations (critic negatives and DAgger noise) -------------------------------
def rotate(traj: np.ndarray, ang: float) -> np.ndarray:
    c, s = math.cos(ang), math.sin(ang)
    out = traj.copy()
    out[:, 0] = c * traj[:, 0] - s * traj[:, 1]
    out[:, 1] = s * traj[:, 0] + c * traj[:, 1]
    out[:, 2] = traj[:, 2] + ang
    return out


def perturb(
    traj: np.ndarray, rng: np.random.Generator, other: np.ndarray | None = None
) -> np.ndarray:
    """One random perturbation of a robot-frame (H,3) trajectory."""
    kind = rng.integers(4)
    if kind == 0:  # rotated ±60°
        return rotate(traj, float(rng.uniform(-math.pi / 3, math.pi / 3)))
    if kind == 1:  # scaled speed
        out = traj.copy()
        out[:, :2] *= rng.uniform(0.2, 1.6)
        return out
    if kind == 2 and other is not None:  # blended with another candidate
        a = float(rng.uniform(0.2, 0.8))
        return (a * traj + (1 - a) * other).astype(traj.dtype)
    out = traj.copy()  # smooth noise
    noise = np.cumsum(rng.normal(0, 0.05, (len(traj), 2)), axis=0)
    out[:, :2] += noise
    d = np.diff(np.concatenate([np.zeros((1, 2)), out[:, :2]]), axis=0)
    out[:, 2] = np.arctan2(d[:, 1], d[:, 0] + 1e-6)
    return out


def perturbed_candidates(plan: Any, rng: np.random.Generator, n: int = N_CRITIC) -> np.ndarray:
    """Critic candidates around an expert plan: its trajectory + n-1 perturbations of it (60 %)
    or of random lattice candidates, each possibly blended with another one: (n, H, 3)."""
    lattice = plan.candidates
    cands = [plan.traj]
    for _ in range(n - 1):
        base = plan.traj if rng.random() < 0.6 else lattice[rng.integers(len(lattice))]
        other = lattice[rng.integers(len(lattice))]
        cands.append(perturb(base, rng, other).astype(np.float32))
    return np.stack(cands)


def candidate_values(world: Any, cand: np.ndarray) -> np.ndarray:
    """Privileged `safety_value` of robot-frame candidates (n, H, 3) in the world's current state."""
    from sparkd.sim.robot import robot_to_world

    pose = world.pose
    tw = robot_to_world(pose, cand)
    return safety_value(
        tw,
        world.esdf(tw[..., :2]),
        world.pedestrian_states(),
        pose[:2],
        ped_radius=float(world.crowd.settings.radius),
        robot_radius=float(world.robot.settings.radius),
    )


# --- privileged reasoning labels ----------------------------------------------------------------
def _descend(world: Any, xy: np.ndarray, dist: float = 1.5, step: float = 0.1) -> np.ndarray:
    """Follow the geodesic field downhill for `dist` metres (the reference direction)."""
    from sparkd.sim.grid import bilinear

    field = world.goal_field
    f = np.where(np.isfinite(field), field, np.nanmax(np.where(np.isfinite(field), field, 0)) + 5)
    origin, res = np.asarray(world.scene.origin), float(world.scene.resolution)
    p = np.asarray(xy, dtype=np.float64).copy()
    for _ in range(int(dist / step)):
        e = 0.5 * res
        g = np.array(
            [
                bilinear(f, origin, res, p + np.array([e, 0.0]))
                - bilinear(f, origin, res, p - np.array([e, 0.0])),
                bilinear(f, origin, res, p + np.array([0.0, e]))
                - bilinear(f, origin, res, p - np.array([0.0, e])),
            ],
            dtype=np.float64,
        ).reshape(2)
        n = float(np.linalg.norm(g))
        if n < 1e-9 or float(bilinear(f, origin, res, p)) < step:
            break
        p = p - step * g / n
    return p


def _line_of_sight(scene: Any, a: np.ndarray, b: np.ndarray, stop_short: float) -> bool:
    d = float(np.linalg.norm(b - a))
    n = max(2, int((d - stop_short) / 0.05))
    if d - stop_short <= 0:
        return True
    pts = a + (b - a) * (np.linspace(0, (d - stop_short) / d, n)[:, None])
    rc = np.asarray(scene.world_to_cell(pts)).reshape(-1, 2).astype(np.int64)
    h, w = scene.occupancy.shape
    ok = (rc[:, 0] >= 0) & (rc[:, 0] < h) & (rc[:, 1] >= 0) & (rc[:, 1] < w)
    return not bool(scene.occupancy[rc[ok, 0], rc[ok, 1]].any())


def _bearing(pose: np.ndarray, xy: np.ndarray) -> float:
    a = math.atan2(xy[1] - pose[1], xy[0] - pose[0]) - pose[2]
    return (a + math.pi) % (2 * math.pi) - math.pi


def target_pixels(world: Any, target: Any) -> np.ndarray:
    """Bool (h, w) mask of the pixels of the current frame that show `target` (one of
    `world.scene.objects`), occlusion by walls, furniture and pedestrians included."""
    index = next(i for i, o in enumerate(world.scene.objects) if o is target)
    return np.asarray(world.surface_ids() == index)


def pixel_bearing(mask: np.ndarray, fov_deg: float) -> float:
    """Bearing (rad, > 0 left) of the mean column of a non-empty pixel mask."""
    w = mask.shape[1]
    f = (w / 2) / math.tan(math.radians(fov_deg) / 2)
    col = float(np.nonzero(mask)[1].mean()) + 0.5
    return math.atan((w / 2 - col) / f)


def reasoning_labels(
    world: Any, target: Any | None, half_fov: float, visibility: str = "geometric"
) -> ReasoningLabels:
    pose = world.pose
    geo = float(world.geodesic_from(pose[:2]))
    ahead = _descend(world, pose[:2])
    target_bearing = None
    if target is not None and visibility == "pixels":
        mask = target_pixels(world, target)
        if int(mask.sum()) >= VISIBLE_MIN_PX:
            target_bearing = pixel_bearing(mask, world.settings.sim.fov_deg)
    elif target is not None:
        b = _bearing(pose, target.center)
        dist = float(target.distance_to(pose[:2]))
        if abs(b) < half_fov and dist < 5.0:
            stop = float(np.linalg.norm(target.center - pose[:2])) - dist + 0.1
            if _line_of_sight(world.scene, pose[:2], np.asarray(target.center), stop):
                target_bearing = b
    peds = world.pedestrian_states()
    person_b = person_d = None
    if len(peds):
        d = np.linalg.norm(peds[:, :2] - pose[:2], axis=1)
        for i in np.argsort(d):
            b = _bearing(pose, peds[i, :2])
            if abs(b) < half_fov:
                person_b, person_d = b, float(d[i])
                break
    free = 0.0
    c, s = math.cos(pose[2]), math.sin(pose[2])
    for r in np.arange(0.05, 1.0, 0.05):
        if float(world.esdf(pose[:2] + r * np.array([c, s]))) < world.robot.settings.radius + 0.05:
            break
        free = float(r)
    return ReasoningLabels(
        path_bearing=_bearing(pose, ahead),
        at_goal=geo < AT_GOAL_M,
        target=target.label if target is not None else None,
        target_bearing=target_bearing,
        person_bearing=person_b,
        person_dist=person_d,
        goal_dist=geo,
        free_m=free,
    )


def find_target(spec: Any, scene: Any) -> Any | None:
    if spec.target_index is not None and 0 <= spec.target_index < len(scene.objects):
        return scene.objects[spec.target_index]
    if not spec.target_object:
        return None
    cands = [o for o in scene.objects if o.label == spec.target_object]
    if not cands:
        return None
    return min(cands, key=lambda o: float(np.linalg.norm(o.center - np.asarray(spec.goal))))


# --- one episode ---------------------------------------------------------------------------------
def _world_settings(settings: DataSettings) -> Any:
    from sparkd.sim.config import SimSettings
    from sparkd.sim.world import WorldSettings

    if settings.distracted_share is None:
        return None
    return WorldSettings(sim=SimSettings(ped_distracted_share=settings.distracted_share))


def rollout(spec: Any, settings: DataSettings, episode_index: int) -> dict[str, np.ndarray]:
    """Samples of one episode (arrays with a leading sample axis) and its expert outcome."""
    from sparkd.sim.expert import Expert
    from sparkd.sim.robot import world_to_robot
    from sparkd.sim.world import World

    rng = np.random.default_rng([settings.seed, int(spec.seed), episode_index])
    world = World(spec, _world_settings(settings))
    expert = Expert(world)
    target = find_target(spec, world.scene)
    half_fov = math.radians(world.settings.sim.fov_deg) / 2
    rec: dict[str, list[Any]] = {
        k: [] for k in ("rgb", "depth", "pose", "goal", "traj", "cand", "value", "answer", "t")
    }
    noisy_until = -1
    expert_until = -1
    executed: np.ndarray | None = None
    planner = _policy(settings.policy) if settings.policy is not None else None
    at_goal_ticks = 0
    tick = 0
    while not world.done:
        if tick % REPLAN_EVERY == 0:
            plan = expert.plan_full(world)
            own: np.ndarray | None = None
            if planner is not None:
                from sparkd.models.planner import PointGoal

                obs = world.observe()
                g = world_to_robot(world.pose, world.goal).astype(np.float32)
                own = planner.plan(
                    obs.rgb,
                    obs.depth,
                    PointGoal(g),
                    n_candidates=N_CRITIC,
                    seed=tick + 7919 * episode_index,
                    select="random",
                ).candidates  # (N_c, H, 3)
                if tick >= expert_until and rng.random() < settings.beta / 5:
                    expert_until = tick + 20
                idx = int(rng.integers(len(own)))
                executed = plan.traj if tick < expert_until else own[idx]
            else:
                if tick >= noisy_until and rng.random() < settings.noise_prob / 5:
                    noisy_until = tick + 20
                if tick < noisy_until:
                    executed = perturb(plan.traj, rng).astype(np.float32)
                else:
                    executed = plan.traj
            if tick % RECORD_EVERY == 0:
                obs = world.observe()
                pose = world.pose
                if own is not None:
                    cand = own.astype(np.float32)  # the planner's own candidates
                else:
                    cand = perturbed_candidates(plan, rng)  # (M, H, 3)
                values = candidate_values(world, cand)
                rec["rgb"].append(obs.rgb)
                rec["depth"].append(obs.depth.astype(np.float16))
                rec["pose"].append(pose.astype(np.float32))
                rec["goal"].append(world_to_robot(pose, world.goal).astype(np.float32))
                rec["traj"].append(plan.traj)
                rec["cand"].append(cand.astype(np.float16))
                rec["value"].append(values)
                rec["t"].append(tick)
                rec["answer"].append(
                    reasoning_labels(world, target, half_fov, settings.visibility).answer()
                    if spec.task == "vln"
                    else ""
                )
        world.step(executed)
        tick += 1
        if world.geodesic_from(world.pose[:2]) < AT_GOAL_M:
            at_goal_ticks += 1
            if at_goal_ticks * world.dt >= settings.max_stop_s:
                world.stop()
    trace = world.trace()
    n = len(rec["t"])
    out = {
        "rgb": np.asarray(rec["rgb"], np.uint8).reshape(n, *np.shape(obs.rgb)),
        "depth": np.asarray(rec["depth"], np.float16).reshape(n, *np.shape(obs.depth)),
        "pose": np.asarray(rec["pose"], np.float32).reshape(n, 3),
        "goal": np.asarray(rec["goal"], np.float32).reshape(n, 2),
        "traj": np.asarray(rec["traj"], np.float32).reshape(n, -1, 3),
        "cand": np.asarray(rec["cand"], np.float16).reshape(n, N_CRITIC, -1, 3),
        "value": np.asarray(rec["value"], np.float32).reshape(n, N_CRITIC),
        "t": np.asarray(rec["t"], np.int32),
        "episode": np.full(n, episode_index, np.int32),
        "answer": np.asarray(rec["answer"], dtype=object),
        "instruction": np.asarray([spec.instruction or ""] * n, dtype=object),
        "ep_success": np.asarray([trace.success], bool),
    }
    return out


_POLICIES: dict[str, Any] = {}


def _policy(path: str) -> Any:
    """The planner (without critic use: random selection) that drives DAgger rollouts, cached."""
    if path not in _POLICIES:
        import torch

        from sparkd.models.planner import FlowPlanner

        torch.set_num_threads(1)
        _POLICIES[path] = FlowPlanner.load(path or None)
    return _POLICIES[path]


def _worker(args: tuple[str, str, int, int, DataSettings]) -> dict[str, np.ndarray]:
    from sparkd.sim.config import SimSettings
    from sparkd.sim.episodes import make_episode

    task, split, seed, index, settings = args
    s = SimSettings()
    lo, _ = s.split_range(split)
    spec = make_episode(task, split, lo + seed, s)
    return rollout(spec, settings, index)


def generate(
    task: str,
    split: str,
    n_episodes: int,
    out: str | Path,
    *,
    seed_offset: int = 0,
    workers: int = 2,
    settings: DataSettings | None = None,
    progress: Callable[[int], None] | None = None,
) -> dict[str, Any]:
    """Roll out `n_episodes` of `task` from `split` and save them to `out` (.npz)."""
    if split not in ALLOWED_SPLITS:
        raise ValueError(f"training data may come only from {ALLOWED_SPLITS}, not {split!r}")
    settings = settings or DataSettings()
    jobs = [(task, split, seed_offset + i, i, settings) for i in range(n_episodes)]
    parts: list[dict[str, np.ndarray]] = []
    if workers <= 1:
        for j in jobs:
            parts.append(_worker(j))
            if progress:
                progress(1)
    else:
        import multiprocessing as mp

        with mp.get_context("spawn").Pool(workers) as pool:
            for part in pool.imap(_worker, jobs):
                parts.append(part)
                if progress:
                    progress(1)
    data = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    np.savez(out, **{k: (v.astype(str) if v.dtype == object else v) for k, v in data.items()})
    meta = {
        "task": task,
        "split": split,
        "episodes": n_episodes,
        "seed_offset": seed_offset,
        "samples": len(data["t"]),
        "expert_sr": float(np.mean(data["ep_success"])),
        "data_seed": settings.seed,
    }
    log.info("wrote %s: %s", out, meta)
    return meta


def load(path: str | Path) -> dict[str, np.ndarray]:
    with np.load(path, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


def history_index(episode: np.ndarray, n_frames: int) -> np.ndarray:
    """(S, n_frames) sample indices of each sample's frame history, oldest first; samples of one
    episode are contiguous, and the history is clamped at the episode's first sample."""
    idx = np.arange(len(episode))
    starts = np.r_[0, np.flatnonzero(np.diff(episode)) + 1]
    first = starts[np.searchsorted(starts, idx, side="right") - 1]  # (S,)
    back = np.arange(n_frames - 1, -1, -1)  # (n_frames,)
    return np.maximum(idx[:, None] - back[None, :], first[:, None])
