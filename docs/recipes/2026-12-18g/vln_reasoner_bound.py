"""python docs/recipes/2026-12-18g/vln_reasoner_bound.py MODE N OFFSET OUT [BRIDGE [VLM]]

VLN `stream` in process on the VAL split (`run_vln`'s loop and timings: a reasoner cycle every
0.5 s on the 8 newest frames, 0.15 s prefill + 0.03 s per token, the planner every 0.1 s on the
growing prefix through the shipped bridge; the episode ends once a "stop" answer's last token is
out). What the reasoner's answer is, per MODE:

  vlm      the shipped VLM's own greedy answer (= `run_vln`, without its early-intent side plans)
  label    the privileged answer the VLM was trained to give (`reasoning_labels`: the direction of
           the geodesic path, target visibility, people, goal distance, the action), teacher-forced
           through the shipped VLM so the bridge gets that answer's hidden states -- a bound on a
           perfect reasoner, NOT a method
  route    the label's answer teacher-forced (as `label`), but the episode ends only on the VLM's
           own "stop" (generated alongside): perfect direction, the VLM's own arrival judgement
           -- a bound, NOT a method
  seen     the label's answer while the target is in view in the label's sense (< 5 m, camera
           cone, line of sight), the VLM's own answer otherwise -- a bound on perfect perception
           of a target in view, NOT a method

BRIDGE, VLM: checkpoint folders instead of the shipped ones ("" = shipped). Diagnostic only: nothing shipped
uses it. OUT: {"rows": {seed: [success, collision, ne, end]}}.
"""

import json
import math
import sys
from pathlib import Path

import numpy as np
import torch

from sparkd.models.bridge import LatentBridge
from sparkd.models.planner import FlowPlanner, SlotGoal
from sparkd.models.vlm import VlmReasoner, frames_tensor
from sparkd.runtime.simulator import says_stop
from sparkd.sim.episodes import make_episodes
from sparkd.sim.world import World
from sparkd.train.data import find_target, reasoning_labels
from sparkd.train.evaluate import PLAN_EVERY, _result, episode_line

torch.set_num_threads(1)
mode, n, off, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), Path(sys.argv[4])
assert mode in ("vlm", "label", "route", "seen"), mode
reasoner = VlmReasoner.load(sys.argv[6] if len(sys.argv) > 6 and sys.argv[6] else None)
planner = FlowPlanner.load()
bridge = LatentBridge.load(sys.argv[5] if len(sys.argv) > 5 and sys.argv[5] else None)
CYCLE_S, PREFILL_S, TOKEN_S = 0.5, 0.15, 0.03


def forced(frames: np.ndarray, instruction: str, text: str) -> tuple[list[np.ndarray], str]:
    """Hidden states (one (L, D) per answer token) of `text` teacher-forced through the VLM."""
    r = reasoner
    ids = [*r.tokenizer.encode(text), r.tokenizer.eos_id]
    x = frames_tensor(frames, r.cfg.n_frames, r.cfg.image_size)
    prompt = torch.tensor([r.tokenizer.prompt(instruction, r.cfg.max_instr_words)])
    r.streamer.reset()
    hidden = []
    with torch.inference_mode():
        _, cache = r.model(x, prompt)
        for k, tok in enumerate(ids):
            hidden.append(r.streamer.step()[0].numpy())
            if k + 1 < len(ids):
                _, cache = r.model(None, torch.tensor([[tok]]), cache)
    return hidden, text


def own(frames: np.ndarray, instruction: str) -> tuple[list[np.ndarray], str]:
    steps = list(reasoner.generate(frames, instruction))
    return [s.hidden for s in steps], " ".join(s.text for s in steps)


rows: dict[str, list] = {}
half_fov = None
for i, spec in enumerate(make_episodes("vln", "val", n, seed_offset=off)):
    world = World(spec)
    half_fov = math.radians(world.settings.sim.fov_deg) / 2
    target = find_target(spec, world.scene)
    frames: list[np.ndarray] = []
    hidden: list[np.ndarray] = []
    slots = traj = None
    cycle_t, t, tick, stop_at = -1e9, 0.0, 0, math.inf
    forced_cycles = cycles = 0
    while not world.done:
        if t >= stop_at - 1e-9:
            world.stop()
            break
        if t - cycle_t >= CYCLE_S - 1e-9:
            obs = world.observe()
            frames = [*frames, obs.rgb][-reasoner.cfg.n_frames :]
            lab = reasoning_labels(world, target, half_fov)
            use_label = mode in ("label", "route") or (
                mode == "seen" and lab.target_bearing is not None
            )
            if use_label:
                hidden, text = forced(np.stack(frames), spec.instruction, lab.answer())
                forced_cycles += 1
            else:
                hidden, text = own(np.stack(frames), spec.instruction)
            if mode == "route":  # the stop is the VLM's own
                text = own(np.stack(frames), spec.instruction)[1]
            cycles += 1
            cycle_t = t
            if says_stop(text):
                stop_at = t + PREFILL_S + TOKEN_S * (len(hidden) - 1)
        if tick % PLAN_EVERY == 0:
            k = int((t - cycle_t - PREFILL_S) / TOKEN_S) + 1
            if k >= 1:
                slots = bridge(np.stack(hidden[: min(k, len(hidden))]))
            if slots is not None:
                obs = world.observe()
                traj = planner.plan(obs.rgb, obs.depth, SlotGoal(slots), seed=tick).traj
        world.step(traj)
        tick += 1
        t += world.dt
    r = _result(world)
    rows[str(off + i)] = [int(r.success), int(r.collision), round(r.geodesic_end, 2),
                          r.end_reason, forced_cycles, cycles]  # fmt: skip
    print(episode_line(off + i, r), f"forced {forced_cycles}/{cycles}", flush=True)
    out.write_text(json.dumps({"mode": mode, "rows": rows}))
s = np.array([v[0] for v in rows.values()], float)
print(f"{mode}: SR {100 * s.mean():.1f} over {len(s)}")
