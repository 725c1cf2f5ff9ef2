"""python docs/recipes/2026-12-18g/vln_dagger.py N OFFSET OUT.npz [BRIDGE] [--beta B]

DAgger data for the language path, TRAIN split only: the shipped VLM + BRIDGE + planner drive
VLN `stream` (run_vln's timings; the VLM's "stop" does not end the episode, so the states after
a wrong stop are visited too), the privileged expert takes over 1 s segments with probability
beta (as the PointNav DAgger data), and every 0.5 s reasoner cycle is recorded as a sample with
the privileged label answer (`reasoning_labels`) and the expert's trajectory, in the format of
`sparkd.train.data.generate` (rgb, depth, pose, goal, traj, t, episode, answer, instruction),
plus the VLM's own answer (`own`).
"""

import argparse
import math
from pathlib import Path

import numpy as np
import torch

from sparkd.models.bridge import LatentBridge
from sparkd.models.planner import FlowPlanner, SlotGoal
from sparkd.models.vlm import VlmReasoner
from sparkd.sim.episodes import make_episodes
from sparkd.sim.expert import Expert
from sparkd.sim.robot import world_to_robot
from sparkd.sim.world import World
from sparkd.train.data import find_target, reasoning_labels
from sparkd.train.evaluate import PLAN_EVERY

torch.set_num_threads(1)
ap = argparse.ArgumentParser()
ap.add_argument("n", type=int)
ap.add_argument("offset", type=int)
ap.add_argument("out", type=Path)
ap.add_argument("bridge", nargs="?", default=None)
ap.add_argument("--beta", type=float, default=0.2)
a = ap.parse_args()
reasoner, planner = VlmReasoner.load(), FlowPlanner.load()
bridge = LatentBridge.load(a.bridge)
CYCLE_S, PREFILL_S, TOKEN_S = 0.5, 0.15, 0.03
keys = ("rgb", "depth", "pose", "goal", "traj", "t", "episode", "answer", "instruction", "own")
rec: dict[str, list] = {k: [] for k in keys}
for i, spec in enumerate(make_episodes("vln", "train", a.n, seed_offset=a.offset)):
    rng = np.random.default_rng([7, int(spec.seed)])
    world = World(spec)
    expert = Expert(world)
    half_fov = math.radians(world.settings.sim.fov_deg) / 2
    target = find_target(spec, world.scene)
    frames: list[np.ndarray] = []
    hidden: list[np.ndarray] = []
    slots = traj = None
    cycle_t, t, tick, expert_until = -1e9, 0.0, 0, -1
    while not world.done:
        if tick % PLAN_EVERY == 0:
            plan = expert.plan_full(world)
        if t - cycle_t >= CYCLE_S - 1e-9:
            obs = world.observe()
            frames = [*frames, obs.rgb][-reasoner.cfg.n_frames :]
            steps = list(reasoner.generate(np.stack(frames), spec.instruction))
            hidden = [s.hidden for s in steps]
            cycle_t = t
            pose = world.pose
            for k, v in (("rgb", obs.rgb), ("depth", obs.depth.astype(np.float16)),
                         ("pose", pose.astype(np.float32)),
                         ("goal", world_to_robot(pose, world.goal).astype(np.float32)),
                         ("traj", plan.traj.astype(np.float32)), ("t", tick), ("episode", i),
                         ("answer", reasoning_labels(world, target, half_fov).answer()),
                         ("instruction", spec.instruction),
                         ("own", " ".join(s.text for s in steps))):  # fmt: skip
                rec[k].append(v)
        if tick % PLAN_EVERY == 0:
            if tick >= expert_until and rng.random() < a.beta / 5:
                expert_until = tick + 10  # 1 s of the expert
            k = int((t - cycle_t - PREFILL_S) / TOKEN_S) + 1
            if k >= 1:
                slots = bridge(np.stack(hidden[: min(k, len(hidden))]))
            if tick < expert_until:
                traj = plan.traj
            elif slots is not None:
                obs = world.observe()
                traj = planner.plan(obs.rgb, obs.depth, SlotGoal(slots), seed=tick).traj
        world.step(traj)
        tick += 1
        t += world.dt
    tr = world.trace()
    print(f"{spec.seed} {len(rec['t'])} samples, end {tr.end_reason} ne {tr.geodesic_end:.2f}",
          flush=True)  # fmt: skip
    out = {k: np.asarray(v) for k, v in rec.items()}  # saved after every episode
    out["rgb"] = out["rgb"].astype(np.uint8)
    out["t"] = out["t"].astype(np.int32)
    out["episode"] = out["episode"].astype(np.int32)
    np.savez(a.out, **out)
print(f"{len(rec['t'])} samples -> {a.out}")
