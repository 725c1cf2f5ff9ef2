"""Expert planner S1: conditional rectified flow over robot-frame trajectories (SPARK-VLN §3.3).

c_t = [z_obs; z_g]: z_obs are RGB-D spatial tokens from a small CNN (computed once per plan and
cached, keys/values included, across the J Euler steps); z_g is a learned no-goal token, a point
goal token W_g·g (g = robot-frame x, y plus distance/bearing features), or the N language slots
R_t from the latent bridge, each plus a modality embedding. The vector field v_ψ(τ_s, s, c_t) is a
small transformer over the H waypoint tokens (+ flow-time embedding) cross-attending to c_t.
Training: eq. 16 on trajectories normalised by a fixed per-axis scale. Sampling: eq. 17 for N_c
noise draws in one batch; the safety critic picks τ* (eq. 18).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import torch
from torch import nn

from sparkd.models.checkpoint import (
    config_from_dict,
    load_weights,
    read_config,
    resolve,
    save_checkpoint,
    set_eval,
)
from sparkd.models.critic import SafetyCritic
from sparkd.models.layers import Block, sinusoidal
from sparkd.models.obs import ObsEncoder, depth_channel, goal_features, rgbd_tensor

NONE, POINT, LANG = 0, 1, 2  # goal modalities m
# shipped planners: asset folders. "wide" (vector field at d = 128) is the one every bridge was
# trained against and the teacher of "fast" (width 64, distilled), which the daemon and the
# benchmark run by default since 2026-12-23 (`planner.variant`); "default" is wide's old name.
VARIANTS = {"wide": "planner", "fast": "planner_fast"}
VARIANT_ALIASES = {"default": "wide"}

# (previous depth (B, 1, S, S) in [0, 1], ego-motion (B, 3) robot-frame dx, dy (m), dyaw (rad))
Motion = tuple[torch.Tensor, torch.Tensor]
EGO_SCALE = (2.0, 2.0, 1.0)  # odometry over 0.5 s is ≲ 0.5 m: brought to order one


@dataclass(frozen=True)
class PlannerConfig:
    horizon: int = 12  # H waypoints at 0.25 s
    d: int = 128  # planner width = slot dimension d
    image_size: int = 64
    enc_channels: tuple[int, ...] = (32, 64, 96, 128)
    n_slots: int = 8  # N language slots
    n_layers: int = 2
    n_heads: int = 4
    mlp_ratio: float = 2.0
    goal_dim: int = 6  # goal_features() width
    traj_scale: tuple[float, float, float] = (1.5, 1.5, 1.0)  # x, y (m), yaw (rad)
    # select="critic": "argmax" (eq. 18), "filter" or "mode", see FlowPlanner
    critic_rule: str = "argmax"
    safe_threshold: float = -1.0  # "filter": critic scores below this are vetoed
    # "filter": also veto all but this best-scored share; "mode": the share nearest the mode
    keep_fraction: float = 1.0
    # the depth frame `MOTION_GAP_S` earlier as a fifth image channel and the odometry since then
    # added to every observation token (as the motion-aware critic has), so the flow can tell a
    # walker closing in from one walking away; see `with_motion`
    motion: bool = False
    # PointNav: τ* is executed this many times faster along the same path (`retime`); 1 = as
    # the flow made it. No-goal plans are never retimed.
    point_pace: float = 1.0
    # the same for slot (VLN) goals
    slot_pace: float = 1.0
    # the critic scores the candidates as they will be executed, retimed by the goal's pace
    # (False: as the flow made them, at pace 1, and only τ* is retimed after the choice)
    score_paced: bool = False
    # the vector field's own width (None = d): a narrower field cross-attends to the same
    # d-wide context c_t (observation tokens, slots) through its key/value projections, so the
    # encoder, the goal tokens and the bridge are shared with a d-wide planner (see `distill`)
    vf_width: int | None = None


@dataclass(frozen=True)
class PointGoal:
    xy: np.ndarray  # (2,) robot frame, m


@dataclass(frozen=True)
class SlotGoal:
    slots: np.ndarray  # (N, d)


Goal = PointGoal | SlotGoal | None


@dataclass(frozen=True)
class PlanResult:
    traj: np.ndarray  # (H, 3) τ*
    candidates: np.ndarray  # (Nc, H, 3)
    scores: np.ndarray  # (Nc,)
    index: int = 0  # which candidate is τ*


class FlowPlannerNet(nn.Module):
    def __init__(self, cfg: PlannerConfig) -> None:
        super().__init__()
        self.cfg = cfg
        d = cfg.d
        self.encoder = ObsEncoder(
            cfg.enc_channels, d, cfg.image_size, in_channels=5 if cfg.motion else 4
        )
        self.ego = nn.Linear(3, d) if cfg.motion else None
        self.none_token = nn.Parameter(torch.zeros(1, d))
        self.w_g = nn.Linear(cfg.goal_dim, d)  # point goal projection W_g
        self.modality = nn.Embedding(3, d)
        self.ln_ctx = nn.LayerNorm(d)
        w = cfg.vf_width or d  # the vector field's width
        self.traj_in = nn.Linear(3, w)
        self.pos = nn.Parameter(torch.zeros(1, cfg.horizon, w))
        self.time_mlp = nn.Sequential(nn.Linear(w, w), nn.GELU(), nn.Linear(w, w))
        self.blocks = nn.ModuleList(
            Block(w, cfg.n_heads, cfg.mlp_ratio, cross=True, d_ctx=d) for _ in range(cfg.n_layers)
        )
        self.ln_f = nn.LayerNorm(w)
        self.traj_out = nn.Linear(w, 3)
        nn.init.normal_(self.pos, std=0.02)
        nn.init.normal_(self.none_token, std=0.02)
        nn.init.zeros_(self.traj_out.weight)
        nn.init.zeros_(self.traj_out.bias)
        if self.ego is not None:  # zero at init: a widened planner starts as its source
            nn.init.zeros_(self.ego.weight)
            nn.init.zeros_(self.ego.bias)
        self.register_buffer("scale", torch.tensor(cfg.traj_scale, dtype=torch.float32))

    # --- condition c_t ---------------------------------------------------------------------
    def encode(self, rgbd: torch.Tensor, motion: Motion | None = None) -> torch.Tensor:
        """rgbd (B, 4, S, S) [+ motion] -> z_obs (B, T_obs, d); `motion` is ignored without
        `cfg.motion`, and None there means "nothing moved" (the current depth, zero odometry)."""
        if self.ego is None:
            return self.encoder(rgbd)  # type: ignore[no-any-return]
        if motion is None:
            motion = (rgbd[:, 3:4], torch.zeros(rgbd.shape[0], 3))
        prev, ego = motion
        z = self.encoder(torch.cat([rgbd, prev.expand(rgbd.shape[0], -1, -1, -1)], dim=1))
        e = self.ego(ego.expand(rgbd.shape[0], -1) * torch.tensor(EGO_SCALE))  # (B, d)
        return z + e[:, None]  # type: ignore[no-any-return]

    def goal_tokens(
        self,
        modality: torch.Tensor,  # (B,) NONE | POINT | LANG
        point: torch.Tensor | None = None,  # (B, goal_dim) goal_features
        slots: torch.Tensor | None = None,  # (B, N, d)
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Goal tokens padded to N, and a key padding mask (True = ignore): (B,N,d), (B,N)."""
        b, n, d = modality.shape[0], self.cfg.n_slots, self.cfg.d
        single = self.none_token.expand(b, d)  # (B, d)
        if point is not None:
            single = torch.where((modality == POINT)[:, None], self.w_g(point), single)
        tokens = torch.zeros(b, n, d, device=modality.device)
        tokens[:, 0] = single
        if slots is not None:
            tokens = torch.where((modality == LANG)[:, None, None], slots, tokens)
        tokens = tokens + self.modality(modality)[:, None]  # (B, N, d)
        mask = torch.ones(b, n, dtype=torch.bool, device=modality.device)
        mask[:, 0] = False
        mask = mask & (modality != LANG)[:, None]
        return tokens, mask

    def context_kv(
        self, z_obs: torch.Tensor, z_g: torch.Tensor
    ) -> list[tuple[torch.Tensor, torch.Tensor]]:
        """Per-block cross-attention keys/values of c_t = [z_obs; z_g] (cached across steps)."""
        ctx = self.ln_ctx(torch.cat([z_obs, z_g], dim=1))  # (B, T_obs + T_g, d)
        return [blk.xattn.project_kv(ctx) for blk in self.blocks]

    # --- vector field v_ψ ------------------------------------------------------------------
    def time_embedding(self, s: torch.Tensor) -> torch.Tensor:
        """Flow time (B,) -> its embedding (B, d)."""
        return self.time_mlp(sinusoidal(s, self.cfg.vf_width or self.cfg.d))  # type: ignore[no-any-return]

    def velocity(
        self,
        tau: torch.Tensor,  # (B, H, 3) normalised
        s: torch.Tensor,  # (B,) flow time in [0, 1]
        ctx_kv: list[tuple[torch.Tensor, torch.Tensor]],
        ctx_mask: torch.Tensor | None = None,  # (B, T_ctx) True = ignore
        temb: torch.Tensor | None = None,  # (B or 1, d) `time_embedding(s)`, if computed already
    ) -> torch.Tensor:
        if temb is None:
            temb = self.time_embedding(s)  # (B, d)
        x = self.traj_in(tau) + self.pos + temb[:, None]  # (B, H, d)
        for blk, kv in zip(self.blocks, ctx_kv, strict=True):
            x = x + blk.attn(blk.ln1(x))
            x = x + blk.xattn(blk.ln_x(x), kv=kv, key_padding_mask=ctx_mask)
            x = x + blk.mlp(blk.ln2(x))
        return self.traj_out(self.ln_f(x))  # (B, H, 3)

    # --- training (eq. 16) -------------------------------------------------------------------
    def loss(
        self,
        rgbd: torch.Tensor,  # (B, 4, S, S)
        traj: torch.Tensor,  # (B, H, 3) metric expert trajectory τ_1
        modality: torch.Tensor,  # (B,)
        point: torch.Tensor | None = None,  # (B, goal_dim)
        slots: torch.Tensor | None = None,  # (B, N, d)
        motion: Motion | None = None,
    ) -> torch.Tensor:
        b = traj.shape[0]
        z_g, mask_g = self.goal_tokens(modality, point, slots)
        z_obs = self.encode(rgbd, motion)  # (B, T_obs, d)
        mask = torch.cat(
            [torch.zeros(b, z_obs.shape[1], dtype=torch.bool, device=traj.device), mask_g], dim=1
        )
        tau1 = traj / self.scale  # (B, H, 3)
        tau0 = torch.randn_like(tau1)
        s = torch.rand(b, device=traj.device)
        tau_s = (1 - s[:, None, None]) * tau0 + s[:, None, None] * tau1
        v = self.velocity(tau_s, s, self.context_kv(z_obs, z_g), mask)
        return ((v - (tau1 - tau0)) ** 2).mean()

    # --- sampling (eq. 17) -------------------------------------------------------------------
    def sample(
        self,
        ctx_kv: list[tuple[torch.Tensor, torch.Tensor]],
        n: int,
        steps: int,
        generator: torch.Generator | None = None,
        noise_scale: float = 1.0,
    ) -> torch.Tensor:
        """N_c candidates from a shared (batch-1) cached context: (n, H, 3) metric.

        noise_scale < 1 starts the Euler integration from a narrower prior (lower temperature:
        fewer, more likely modes)."""
        tau = noise_scale * torch.randn(n, self.cfg.horizon, 3, generator=generator)
        s = torch.arange(steps, dtype=torch.float32) / steps  # (J,) the Euler steps' flow times
        temb = self.time_embedding(s)  # (J, d): the same for every candidate, computed once
        for j in range(steps):
            tau = tau + self.velocity(tau, s[j : j + 1], ctx_kv, temb=temb[j : j + 1]) / steps
        return tau * self.scale


def retime(traj: np.ndarray, pace: float) -> np.ndarray:
    """(..., H, 3) robot-frame waypoints at times 1..H (any unit) -> the same path at `pace` ×
    its speed: waypoint j is the trajectory's point at pace · j (linear interpolation from the
    robot's pose at time 0, yaw unwrapped), and its end once pace · j passes the horizon. Leading
    axes are a batch (e.g. all N_c candidates at once)."""
    if pace <= 0:
        raise ValueError(f"pace must be > 0, got {pace}")
    traj = np.asarray(traj, np.float64)
    h = traj.shape[-2]
    pts = np.concatenate([np.zeros((*traj.shape[:-2], 1, 3)), traj], axis=-2)  # (..., H+1, 3)
    pts[..., 2] = np.unwrap(pts[..., 2], axis=-1)
    t = np.minimum(pace * np.arange(1, h + 1, dtype=np.float64), float(h))  # in waypoint units
    i = np.minimum(np.floor(t).astype(np.int64), h - 1)  # the knot before t (t = H: the last span)
    f = (t - i)[:, None]  # (H, 1) the share of the way to the next knot
    out = pts[..., i, :] * (1.0 - f) + pts[..., i + 1, :] * f
    return out.astype(np.float32)


def with_motion(net: FlowPlannerNet) -> FlowPlannerNet:
    """A copy of `net` widened to `PlannerConfig.motion`: the previous-depth channel's first-conv
    weights and the odometry projection start at zero, so it plans exactly as `net` until trained."""
    import dataclasses

    if net.cfg.motion:
        raise ValueError("the planner already has the motion input")
    wide = FlowPlannerNet(dataclasses.replace(net.cfg, motion=True))
    state = {k: v.clone() for k, v in net.state_dict().items()}
    key = "encoder.net.0.weight"
    w = state[key]  # (C, 4, k, k)
    state[key] = torch.cat([w, torch.zeros_like(w[:, :1])], dim=1)
    missing, unexpected = wide.load_state_dict(state, strict=False)
    if unexpected or set(missing) != {"ego.weight", "ego.bias"}:
        raise RuntimeError(f"widening failed: missing {missing}, unexpected {unexpected}")
    return wide


class FlowPlanner:
    """Runtime wrapper (numpy in/out): flow candidates + critic selection."""

    name = "planner"

    def __init__(self, net: FlowPlannerNet, critic: SafetyCritic | None = None) -> None:
        self.net = set_eval(net)
        self.cfg = net.cfg
        self.critic = critic
        self.noise_scale = 1.0  # sampling temperature of the prior, see FlowPlannerNet.sample
        # select="critic" rule: "argmax" = τ* = argmax of the critic (eq. 18); "filter" = the
        # critic only vetoes: candidates scoring below `safe_threshold` (or, if all do, all but
        # the best) are dropped and τ* is the planner's own consensus (medoid) of the rest;
        # "mode" = the other way round: the planner's `keep_fraction` of candidates nearest its
        # mode are kept and the critic picks the best of those.
        self.critic_rule = net.cfg.critic_rule
        self.safe_threshold = net.cfg.safe_threshold
        self.keep_fraction = net.cfg.keep_fraction
        self.point_pace = net.cfg.point_pace  # PointNav τ* speed-up, see `retime`
        self.slot_pace = net.cfg.slot_pace  # the same for slot (VLN) goals
        self.score_paced = net.cfg.score_paced  # the critic judges the retimed candidates
        for name in ("point_pace", "slot_pace"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)}")

    @classmethod
    def load(
        cls, path: str | None = None, critic_path: str | None = None, variant: str = "wide"
    ) -> FlowPlanner:
        """`path` = planner checkpoint folder (None = the shipped `variant`: "wide", the one
        the bridges were trained against, or "fast", the distilled narrow vector field in
        `planner_fast`, which the daemon runs by default); the critic likewise."""
        variant = VARIANT_ALIASES.get(variant, variant)
        if variant not in VARIANTS:
            raise ValueError(f"planner variant must be one of {sorted(VARIANTS)}, got {variant!r}")
        ckpt = resolve(path, VARIANTS[variant])
        if ckpt is None and variant != "wide":
            raise FileNotFoundError(f"no shipped {VARIANTS[variant]} checkpoint")
        if ckpt is None:
            net = FlowPlannerNet(PlannerConfig())
        else:
            net = FlowPlannerNet(config_from_dict(PlannerConfig, read_config(ckpt)))
            load_weights(ckpt, net)
        return cls(net, SafetyCritic.load(critic_path))

    def save(self, path: str, train_meta: dict[str, object] | None = None) -> None:
        save_checkpoint(path, self.net, self.cfg, train_meta=train_meta)

    @property
    def slot_shape(self) -> tuple[int, int]:
        return (self.cfg.n_slots, self.cfg.d)

    def motion_tensor(self, prev_depth: np.ndarray | None, ego: np.ndarray | None) -> Motion | None:
        """Numpy previous depth (h,w) m and ego-motion (3,) -> the network's motion input."""
        if not self.cfg.motion or prev_depth is None or ego is None:
            return None
        e = torch.from_numpy(np.asarray(ego, dtype=np.float32).reshape(1, 3))
        return depth_channel(prev_depth, self.cfg.image_size), e

    def _goal(self, goal: Goal) -> torch.Tensor:
        net = self.net
        if goal is None:
            tok = net.none_token + net.modality.weight[NONE]  # (1, d)
        elif isinstance(goal, PointGoal):
            feat = goal_features(np.asarray(goal.xy, dtype=np.float32).reshape(1, 2))
            tok = net.w_g(feat) + net.modality.weight[POINT]  # (1, d)
        elif isinstance(goal, SlotGoal):
            slots = torch.from_numpy(np.array(goal.slots, dtype=np.float32))
            if slots.shape != self.slot_shape:
                raise ValueError(f"slots shape {tuple(slots.shape)} != {self.slot_shape}")
            tok = slots + net.modality.weight[LANG]  # (N, d)
        else:
            raise TypeError(f"unsupported goal {goal!r}")
        return tok[None]  # (1, T_g, d)

    def _mode_select(self, cands: torch.Tensor, scores: torch.Tensor) -> int:
        """Planner consensus first, critic second: among the `keep_fraction` of candidates
        nearest the planner's own mode (least mean waypoint distance to the others), the one the
        critic scores best."""
        flat = cands[..., :2].reshape(cands.shape[0], -1)  # (Nc, 2H)
        dist = torch.cdist(flat, flat).mean(dim=1)  # (Nc,)
        n_keep = max(1, round(self.keep_fraction * cands.shape[0]))
        near = torch.topk(-dist, n_keep).indices
        return int(near[torch.argmax(scores[near])])

    def _filter_select(self, cands: torch.Tensor, scores: torch.Tensor) -> int:
        """Critic veto + planner consensus: the medoid (least mean waypoint distance to all
        candidates) among the candidates the critic deems safe (score ≥ `safe_threshold` and,
        with `keep_fraction` < 1, among that share of the best-scored)."""
        keep = scores >= self.safe_threshold
        if self.keep_fraction < 1.0:
            n_keep = max(1, round(self.keep_fraction * scores.shape[0]))
            keep = keep & (scores >= torch.topk(scores, n_keep).values[-1])
        if not bool(keep.any()):
            keep = scores >= scores.max()
        flat = cands[..., :2].reshape(cands.shape[0], -1)  # (Nc, 2H)
        dist = torch.cdist(flat, flat).mean(dim=1)  # (Nc,)
        return int(torch.argmin(torch.where(keep, dist, torch.full_like(dist, float("inf")))))

    @torch.inference_mode()
    def plan(
        self,
        rgb: np.ndarray,
        depth: np.ndarray,
        goal: Goal,
        *,
        n_candidates: int = 16,
        steps: int = 5,
        seed: int = 0,
        select: Literal["critic", "random"] = "critic",
        noise_scale: float | None = None,
        prev_depth: np.ndarray | None = None,
        ego: np.ndarray | None = None,
    ) -> PlanResult:
        """rgb uint8 (h,w,3), depth (h,w) m, goal -> τ* (H,3), candidates (Nc,H,3), scores (Nc,).

        `prev_depth` / `ego`: the previous frame and odometry of the motion-aware critic and
        planner (see `sparkd.models.critic`); ignored by a model without motion input."""
        rgbd = rgbd_tensor(rgb, depth, self.cfg.image_size)  # (1, 4, S, S)
        z_obs = self.net.encode(rgbd, self.motion_tensor(prev_depth, ego))  # once per plan
        ctx_kv = self.net.context_kv(z_obs, self._goal(goal))
        gen = torch.Generator().manual_seed(int(seed))
        scale = self.noise_scale if noise_scale is None else noise_scale
        cands = self.net.sample(ctx_kv, n_candidates, steps, gen, scale)  # (Nc, H, 3)
        pace = (
            self.point_pace
            if isinstance(goal, PointGoal)
            else self.slot_pace
            if isinstance(goal, SlotGoal)
            else 1.0
        )
        if self.critic is not None:
            motion = self.critic.motion_tensor(prev_depth, ego)
            judged = cands
            if self.score_paced and pace != 1.0:  # what will be executed, not the flow's timing
                judged = torch.from_numpy(retime(cands.numpy(), pace))
            scores = self.critic.score_tensor(rgbd, judged, motion)  # (Nc,)
        else:
            scores = torch.zeros(n_candidates)
        if select == "critic" and self.critic_rule == "filter":
            index = self._filter_select(cands, scores)
        elif select == "critic" and self.critic_rule == "mode":
            index = self._mode_select(cands, scores)
        elif select == "critic":
            index = int(torch.argmax(scores))
        elif select == "random":
            index = int(torch.randint(n_candidates, (1,), generator=gen))
        else:
            raise ValueError(f"select must be 'critic' or 'random', got {select!r}")
        c = cands.numpy().astype(np.float32)
        traj = c[index].copy()
        if pace != 1.0:
            traj = retime(traj, pace)
        return PlanResult(traj, c, scores.numpy().astype(np.float32), index)
