"""Planner distillation: a narrower vector field that samples what a trained planner samples.

The student is a `FlowPlannerNet` with `PlannerConfig.vf_width` < d. It shares the teacher's
observation encoder, goal tokens and context LayerNorm (copied and frozen), so c_t, and with it
every bridge trained against the teacher, is unchanged; only the vector field (its waypoint
tokens, blocks, and the key/value projections of c_t) is new and trained.

Targets come from the teacher on the training data's observations and goals (point goals with
10 % no-goal, mirrored at random, and language slots of the frozen VLM's own answers through the
shipped bridges at random prefixes H^(1:k)):

* field matching: the teacher's velocity at the states of its own J-step Euler rollout from the
  same noise, and at random flow times on the straight line between that noise and the teacher's
  sample (its coupling);
* sample matching: the student's own J-step rollout from the same noise must end where the
  teacher's does (the student is judged by its samples, and this corrects drift between steps).

Both in normalised trajectory units (`PlannerConfig.traj_scale`).
"""

from __future__ import annotations

import dataclasses
import logging
from pathlib import Path
from typing import Any

import numpy as np
import torch

from sparkd.models.bridge import LatentBridgeNet
from sparkd.models.obs import goal_features
from sparkd.models.planner import LANG, NONE, POINT, FlowPlanner, FlowPlannerNet
from sparkd.train.common import fit, metadata, setup, state_file
from sparkd.train.planner import obs_batch

log = logging.getLogger(__name__)

# parameters of the condition c_t, shared with (and frozen to) the teacher's
SHARED_PREFIXES = ("encoder.", "ego.", "none_token", "w_g.", "modality.", "ln_ctx.")


def student_of(teacher: FlowPlannerNet, width: int, n_heads: int | None = None) -> FlowPlannerNet:
    """A planner with a `width`-wide vector field whose condition c_t is the teacher's (copied
    and frozen); its vector field starts from scratch."""
    if width % (n_heads or teacher.cfg.n_heads):
        raise ValueError(
            f"width {width} is not divisible by {n_heads or teacher.cfg.n_heads} heads"
        )
    cfg = dataclasses.replace(teacher.cfg, vf_width=width, n_heads=n_heads or teacher.cfg.n_heads)
    student = FlowPlannerNet(cfg)
    shared = {
        k: v.clone() for k, v in teacher.state_dict().items() if k.startswith(SHARED_PREFIXES)
    }
    missing, unexpected = student.load_state_dict(shared, strict=False)
    if unexpected or any(k.startswith(SHARED_PREFIXES) for k in missing):
        raise RuntimeError(f"copying c_t failed: missing {missing}, unexpected {unexpected}")
    for name, p in student.named_parameters():
        p.requires_grad_(not name.startswith(SHARED_PREFIXES))
    return student


@dataclasses.dataclass
class Condition:
    """A batch of c_t: observation tokens, goal tokens and the key padding mask of [z_obs; z_g]."""

    z_obs: torch.Tensor  # (B, T_obs, d)
    z_g: torch.Tensor  # (B, N, d)
    mask: torch.Tensor  # (B, T_obs + N) True = ignore

    def repeat(self, n: int) -> Condition:
        """Each row n times (n noise draws per observation)."""
        return Condition(
            *(t.repeat_interleave(n, dim=0) for t in (self.z_obs, self.z_g, self.mask))
        )


def point_condition(
    net: FlowPlannerNet, data: dict[str, np.ndarray], idx: np.ndarray, rng: np.random.Generator
) -> Condition:
    """PointNav observations with their point goals (10 % no-goal), mirrored at random."""
    flip = rng.random(len(idx)) < 0.5
    rgbd, goal, _ = obs_batch(data, idx, flip)
    modality = torch.where(torch.as_tensor(rng.random(len(idx)) < 0.1), NONE, POINT)
    return _condition(net, rgbd, modality, point=goal_features(goal))


def slot_condition(
    net: FlowPlannerNet,
    bridge: LatentBridgeNet,
    data: dict[str, np.ndarray],
    hidden: np.ndarray,
    lengths: np.ndarray,
    idx: np.ndarray,
    rng: np.random.Generator,
) -> Condition:
    """VLN observations with the slots of the VLM's answer prefix H^(1:k), k ~ U[1, K]."""
    k = np.minimum(rng.integers(1, lengths[idx] + 1), lengths[idx])
    h = torch.as_tensor(hidden[idx, : int(k.max())].astype(np.float32))  # (B, kmax, L, D)
    slots = bridge(h, torch.as_tensor(k))  # (B, N, d)
    rgbd, _, _ = obs_batch(data, idx, np.zeros(len(idx), bool))
    return _condition(net, rgbd, torch.full((len(idx),), LANG), slots=slots)


def _condition(
    net: FlowPlannerNet,
    rgbd: torch.Tensor,
    modality: torch.Tensor,
    point: torch.Tensor | None = None,
    slots: torch.Tensor | None = None,
) -> Condition:
    z_obs = net.encode(rgbd)
    z_g, mask_g = net.goal_tokens(modality, point, slots)
    obs_mask = torch.zeros(rgbd.shape[0], z_obs.shape[1], dtype=torch.bool)
    return Condition(z_obs, z_g, torch.cat([obs_mask, mask_g], dim=1))


def euler(
    net: FlowPlannerNet, c: Condition, tau0: torch.Tensor, steps: int
) -> tuple[torch.Tensor, list[torch.Tensor], list[torch.Tensor]]:
    """J-step Euler from tau0 (normalised): the end, the states visited and the velocities there."""
    kv = net.context_kv(c.z_obs, c.z_g)
    tau, states, vels = tau0, [], []
    for j in range(steps):
        s = torch.full((tau.shape[0],), j / steps)
        v = net.velocity(tau, s, kv, c.mask)
        states.append(tau)
        vels.append(v)
        tau = tau + v / steps
    return tau, states, vels


def distill_loss(
    teacher: FlowPlannerNet,
    student: FlowPlannerNet,
    c: Condition,
    rng: torch.Generator,
    steps: int = 5,
    sample_w: float = 1.0,
) -> torch.Tensor:
    """Field matching on the teacher's rollout and its coupling + `sample_w` × sample matching."""
    b, h = c.z_obs.shape[0], teacher.cfg.horizon
    tau0 = torch.randn(b, h, 3, generator=rng)
    with torch.no_grad():
        end_t, states, vels_t = euler(teacher, c, tau0, steps)
        s_mid = torch.rand(b, generator=rng)
        tau_mid = (1 - s_mid[:, None, None]) * tau0 + s_mid[:, None, None] * end_t
        kv_t = teacher.context_kv(c.z_obs, c.z_g)
        v_mid_t = teacher.velocity(tau_mid, s_mid, kv_t, c.mask)
    kv_s = student.context_kv(c.z_obs, c.z_g)
    field = torch.stack(
        [
            ((student.velocity(x, torch.full((b,), j / steps), kv_s, c.mask) - v) ** 2).mean()
            for j, (x, v) in enumerate(zip(states, vels_t, strict=True))
        ]
    ).mean()
    field = (
        0.5 * field + 0.5 * ((student.velocity(tau_mid, s_mid, kv_s, c.mask) - v_mid_t) ** 2).mean()
    )
    if sample_w <= 0.0:
        return field
    end_s, _, _ = euler(student, c, tau0, steps)
    return field + sample_w * ((end_s - end_t) ** 2).mean()


def distill_planner(
    teacher: FlowPlannerNet,
    point_data: dict[str, np.ndarray],
    out: Path,
    *,
    width: int = 64,
    n_heads: int | None = None,
    vln: dict[str, np.ndarray] | None = None,
    hidden: np.ndarray | None = None,
    lengths: np.ndarray | None = None,
    bridges: list[LatentBridgeNet] | None = None,
    lang_share: float = 0.5,
    steps: int = 3000,
    batch: int = 64,
    lr: float = 1e-3,
    euler_steps: int = 5,
    sample_w: float = 1.0,
    seed: int = 0,
    resume: bool = False,
    state_dir: Path | None = None,
    progress: bool = False,
    data_meta: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Train a `width`-wide student of `teacher` and save it (a planner checkpoint) to `out`.

    `vln`, `hidden`, `lengths`, `bridges`: VLN samples, the frozen VLM's hidden states of its own
    answers (`sparkd.train.bridge.vlm_hidden`) and the bridges whose slots the student must
    follow; `lang_share` of each batch is then slot-conditioned. Without them, point goals only."""
    np_rng = setup(seed)
    gen = torch.Generator().manual_seed(seed)
    teacher.eval().requires_grad_(False)
    student = student_of(teacher, width, n_heads)
    use_lang = vln is not None and hidden is not None and lengths is not None and bool(bridges)
    for br in bridges or []:
        br.eval().requires_grad_(False)
    n_lang = round(lang_share * batch) if use_lang else 0

    def loss(_s: int) -> torch.Tensor:
        conds = []
        with torch.no_grad():
            if batch - n_lang > 0:
                idx = np_rng.integers(len(point_data["t"]), size=batch - n_lang)
                conds.append(point_condition(teacher, point_data, idx, np_rng))
            if n_lang > 0:
                assert vln is not None and hidden is not None and lengths is not None and bridges
                idx = np_rng.integers(len(lengths), size=n_lang)
                br = bridges[int(np_rng.integers(len(bridges)))]
                conds.append(slot_condition(teacher, br, vln, hidden, lengths, idx, np_rng))
        c = Condition(
            *(torch.cat([getattr(x, f) for x in conds]) for f in ("z_obs", "z_g", "mask"))
        )
        return distill_loss(teacher, student, c, gen, euler_steps, sample_w)

    stats = fit(
        {"student": student},
        loss,
        steps=steps,
        lr=lr,
        state_path=state_file(out, state_dir),
        resume=resume,
        progress=progress,
        desc=f"distill[w{width}]",
        save_every=100,
    )
    meta = metadata(
        model="planner[distilled]",
        width=width,
        n_heads=student.cfg.n_heads,
        seed=seed,
        batch=batch,
        lang_share=n_lang / batch,
        lr=lr,
        euler_steps=euler_steps,
        sample_w=sample_w,
        point_samples=len(point_data["t"]),
        lang_samples=0 if lengths is None else len(lengths),
        data=data_meta,
        **stats,
    )
    FlowPlanner(student).save(str(out), train_meta=meta)
    log.info("distilled planner saved to %s: %s", out, stats)
    return meta


@torch.inference_mode()
def sample_agreement(
    teacher: FlowPlanner,
    student: FlowPlanner,
    rgb: np.ndarray,
    depth: np.ndarray,
    goals: list[Any],
    n_candidates: int = 16,
    steps: int = 5,
) -> dict[str, float]:
    """Held-out check: plan each (observation, goal) with both planners from the same seed;
    mean endpoint distance of same-noise candidates (m), of τ* (m), and how often τ* is the
    same candidate."""
    cand_d, star_d, same = [], [], []
    for i, goal in enumerate(goals):
        a = teacher.plan(rgb[i], depth[i], goal, n_candidates=n_candidates, steps=steps, seed=i)
        b = student.plan(rgb[i], depth[i], goal, n_candidates=n_candidates, steps=steps, seed=i)
        cand_d.append(
            float(np.linalg.norm(a.candidates[:, -1, :2] - b.candidates[:, -1, :2], axis=-1).mean())
        )
        star_d.append(float(np.linalg.norm(a.traj[-1, :2] - b.traj[-1, :2])))
        same.append(float(a.index == b.index))
    return {
        "candidate_end_m": float(np.mean(cand_d)),
        "tau_star_end_m": float(np.mean(star_d)),
        "same_index": float(np.mean(same)),
        "n": float(len(goals)),
    }
