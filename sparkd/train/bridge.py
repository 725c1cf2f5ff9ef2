"""Bridge (+ planner language path) training on hidden states of the FROZEN trained VLM.

1. `vlm_hidden`: the trained VLM answers every VLN train sample greedily (batched, KV cache) and
   the streamer records H^(1:K) (the VLM's own tokens, exactly what it streams at run time).
2. `train_bridge`: each step draws VLN samples with a RANDOM prefix length k ∈ [1, K_i], builds
   slots R = bridge(H^(1:k)) and applies the rectified-flow loss of the planner conditioned on
   the slots only (modality "language", no goal coordinate), jointly updating the bridge and the
   planner; a point-goal batch is mixed into every step so the PointNav path keeps working.
   The `meanpool` ablation bridge is trained the same way against the final, frozen planner.
3. Two terms make the slots carry (and the planner use) the intent, also for early prefixes:
   * `intent_loss`: a small training-only head reads the mean slot and predicts the privileged
     coarse heading class (the `head` clause label, 7 classes) and the direction of the expert
     trajectory (cos, sin of its bearing at waypoint 7), on the same random prefixes;
   * `contrastive_loss` (instruction-contrastive): the same observation with the slots of another
     sample whose expert trajectory goes elsewhere must explain the expert trajectory worse than
     its own slots (hinge on the per-sample flow loss, shared noise and flow time).
   The head is not part of the shipped bridge (eq. 9–12 unchanged).
"""

from __future__ import annotations

import json
import logging
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any, cast

import numpy as np
import torch
from torch import nn

from sparkd.models.bridge import BridgeConfig, LatentBridge, LatentBridgeNet
from sparkd.models.planner import LANG, FlowPlanner, FlowPlannerNet
from sparkd.models.reasoning import HEADINGS
from sparkd.models.vlm import VlmReasoner
from sparkd.train.common import fit, metadata, setup, state_file
from sparkd.train.planner import obs_batch, point_loss
from sparkd.train.vlm import VlmBatcher

log = logging.getLogger(__name__)


def _answer_buffers(r: VlmReasoner, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Empty tokens (n, K) (pad), hidden (n, K, L, D) float16 and lengths (n,) for K = the
    longest answer + <eos>."""
    k_max = r.cfg.max_answer + 1
    toks = np.full((n, k_max), r.tokenizer.pad_id, np.int32)
    hid = np.zeros((n, k_max, len(r.stream_layers), r.hidden_dim), np.float16)
    return toks, hid, np.zeros(n, np.int32)


def _batches(n: int, batch: int, progress: str | None) -> Iterator[np.ndarray]:
    """Sample indices 0..n-1 in consecutive batches; a progress bar named `progress` if set."""
    it: Iterable[int] = range(0, n, batch)
    if progress is not None:
        from tqdm import tqdm

        it = tqdm(it, desc=progress, dynamic_ncols=True)
    for s in it:
        yield np.arange(s, min(s + batch, n))


def vlm_hidden(
    r: VlmReasoner, data: dict[str, np.ndarray], batch: int = 64, progress: bool = False
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """tokens (S, K) int32, hidden (S, K, L, D) float16, lengths (S,) of the VLM's own answers."""
    b = VlmBatcher(data, r.tokenizer, r.cfg)
    k_max = r.cfg.max_answer + 1
    toks, hid, lengths = _answer_buffers(r, b.n)
    r.streaming = True
    for idx in _batches(b.n, batch, "vlm hidden" if progress else None):
        frames, prompt, _ = b.batch(idx, np.zeros(len(idx), bool))
        r.streamer.reset()
        t, h = r.model.greedy(
            frames, prompt, k_max, r.tokenizer.eos_id, r.tokenizer.pad_id, r.streamer
        )
        assert h is not None
        k = t.shape[1]
        toks[idx, :k] = t.numpy()
        hid[idx, :k] = h.numpy().astype(np.float16)
        ended = (t == r.tokenizer.eos_id).int()
        first_eos = torch.where(ended.any(1), ended.argmax(1) + 1, torch.full((len(idx),), k))
        lengths[idx] = first_eos.numpy()
    r.streamer.reset()
    return toks, hid, lengths


def forced_hidden(
    r: VlmReasoner,
    data: dict[str, np.ndarray],
    batch: int = 64,
    progress: bool = False,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Like `vlm_hidden`, but for the samples' own `answer` texts (the privileged labels)
    teacher-forced through the frozen VLM in one pass per batch: the stream layers' states at
    the positions that predict each answer token, i.e. what the streamer would record had the
    VLM said that answer. Shapes as `vlm_hidden`'s (lengths count the <eos>)."""
    b = VlmBatcher(data, r.tokenizer, r.cfg)
    k_max, n_l = r.cfg.max_answer + 1, len(r.stream_layers)
    toks, hid, lengths = _answer_buffers(r, b.n)
    outputs: dict[int, torch.Tensor] = {}

    def hook(slot: int) -> Any:
        def grab(_m: nn.Module, _i: Any, out: torch.Tensor) -> None:
            outputs[slot] = out

        return grab

    layers = cast(nn.ModuleList, r.model.layers)
    handles = [layers[i].register_forward_hook(hook(s)) for s, i in enumerate(r.stream_layers)]
    try:
        for idx in _batches(b.n, batch, "forced hidden" if progress else None):
            frames, prompt, answer = b.batch(idx, np.zeros(len(idx), bool))
            with torch.inference_mode():
                r.model(frames, torch.cat([prompt, answer[:, :-1]], dim=1))
            first = r.cfg.n_visual + prompt.shape[1] - 1  # position predicting answer[0]
            h = torch.stack([outputs[j] for j in range(n_l)], dim=2)  # (B, T, L, D)
            hid[idx] = h[:, first : first + k_max].numpy().astype(np.float16)
            toks[idx] = answer.numpy()
            lengths[idx] = (answer != r.tokenizer.pad_id).sum(1).numpy()
    finally:
        for handle in handles:
            handle.remove()
    return toks, hid, lengths


def hf_hidden(
    r: Any, data: dict[str, np.ndarray], max_tokens: int = 24, progress: bool = False
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """`vlm_hidden` for a `sparkd.models.hf.HfReasoner`: its own greedy answer to every VLN
    sample (the sample's 8-frame history, its instruction), one sample at a time, exactly as the
    reasoner process streams it. tokens (S, K), hidden (S, K, L, D) float16, lengths (S,)."""
    from sparkd.train.data import history_index

    hist = history_index(data["episode"], 8)
    n, n_l, d = len(hist), len(r.stream_layers), r.hidden_dim
    toks = np.zeros((n, max_tokens), np.int64)
    hid = np.zeros((n, max_tokens, n_l, d), np.float16)
    lengths = np.zeros(n, np.int32)
    r.streaming = True
    it: Any = range(n)
    if progress:
        from tqdm import tqdm

        it = tqdm(it, desc="hf hidden", dynamic_ncols=True)
    for i in it:
        frames = data["rgb"][hist[i]]
        for step in r.generate(frames, str(data["instruction"][i]), max_tokens):
            toks[i, step.k - 1] = step.token_id
            hid[i, step.k - 1] = step.hidden.astype(np.float16)
            lengths[i] = step.k
    return toks, hid, lengths


def heading_labels(answers: np.ndarray) -> np.ndarray:
    """Index into HEADINGS of each answer's `head <dir>` clause (-1 if it has none)."""
    out = np.full(len(answers), -1, np.int64)
    for i, a in enumerate(answers):
        first = str(a).split(" . ")[0]
        if first.startswith("head "):
            w = first[len("head ") :]
            out[i] = HEADINGS.index(w) if w in HEADINGS else -1
    return out


def traj_direction(traj: torch.Tensor, waypoint: int = 7) -> torch.Tensor:
    """(cos, sin) of the bearing of waypoint `waypoint` of metric trajectories (B,H,3) -> (B,2)."""
    p = traj[:, min(waypoint, traj.shape[1] - 1), :2]
    return p / p.norm(dim=-1, keepdim=True).clamp(min=1e-6)


class IntentHead(nn.Module):
    """Training-only probe on the mean slot: heading-class logits (7) + trajectory direction (2)."""

    def __init__(self, d: int) -> None:
        super().__init__()
        self.net = nn.Sequential(nn.LayerNorm(d), nn.Linear(d, d), nn.GELU())
        self.cls = nn.Linear(d, len(HEADINGS))
        self.dir = nn.Linear(d, 2)

    def forward(self, slots: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        z = self.net(slots.mean(dim=1))
        return self.cls(z), self.dir(z)


def intent_loss(
    head: IntentHead, slots: torch.Tensor, labels: torch.Tensor, traj: torch.Tensor
) -> torch.Tensor:
    logits, direction = head(slots)
    ok = labels >= 0
    ce = (
        nn.functional.cross_entropy(logits[ok], labels[ok])
        if bool(ok.any())
        else logits.sum() * 0.0
    )
    return ce + ((direction - traj_direction(traj)) ** 2).sum(-1).mean()


def per_sample_flow_loss(
    planner: FlowPlannerNet,
    rgbd: torch.Tensor,
    traj: torch.Tensor,
    slot_sets: list[torch.Tensor],
) -> list[torch.Tensor]:
    """Rectified-flow loss (eq. 16) per sample for each slot set, with the observation encoding,
    noise tau_0 and flow time s shared between the sets: [(B,), ...]."""
    b = traj.shape[0]
    modality = torch.full((b,), LANG)
    z_obs = planner.encode(rgbd)
    tau1 = traj / planner.scale
    tau0 = torch.randn_like(tau1)
    s = torch.rand(b)
    tau_s = (1 - s[:, None, None]) * tau0 + s[:, None, None] * tau1
    out = []
    for slots in slot_sets:
        z_g, mask_g = planner.goal_tokens(modality, None, slots)
        mask = torch.cat([torch.zeros(b, z_obs.shape[1], dtype=torch.bool), mask_g], dim=1)
        v = planner.velocity(tau_s, s, planner.context_kv(z_obs, z_g), mask)
        out.append(((v - (tau1 - tau0)) ** 2).mean(dim=(1, 2)))
    return out


def lang_loss(
    planner: FlowPlannerNet,
    bridge: LatentBridgeNet,
    data: dict[str, np.ndarray],
    hidden: np.ndarray,
    lengths: np.ndarray,
    rng: np.random.Generator,
    batch: int,
    head: IntentHead | None = None,
    labels: np.ndarray | None = None,
    intent_w: float = 0.0,
    contrast_w: float = 0.0,
    margin: float = 0.2,
    partner: np.ndarray | None = None,
) -> torch.Tensor:
    """`partner` (S,): index of the sample with the same observation and another instruction
    (instruction-contrastive pairs, -1 = none); where set, the hinge uses the partner's slots
    (same prefix length, clipped to its answer) instead of a random other sample's."""
    idx = rng.integers(len(lengths), size=batch)
    k = np.minimum(rng.integers(1, lengths[idx] + 1), lengths[idx])  # random prefix lengths
    kmax = int(k.max())
    h = torch.as_tensor(hidden[idx, :kmax].astype(np.float32))  # (B, kmax, L, D)
    slots = bridge(h, torch.as_tensor(k))  # (B, N, d)
    rgbd, _, traj = obs_batch(data, idx, np.zeros(batch, bool))
    if contrast_w <= 0.0:
        loss = planner.loss(rgbd, traj, modality=torch.full((batch,), LANG), slots=slots)
    else:
        # another sample's slots; the hinge only where its expert trajectory differs (> 0.5 m)
        perm = torch.as_tensor(np.roll(np.arange(batch), 1 + int(rng.integers(batch - 1 or 1))))
        far = (traj[:, -1, :2] - traj[perm, -1, :2]).norm(dim=-1) > 0.5
        other_slots = slots[perm]
        if partner is not None:
            pidx = partner[idx]
            has = pidx >= 0
            if has.any():
                pi = np.where(has, pidx, idx)
                kp = np.maximum(np.minimum(k, lengths[pi]), 1)
                hp = torch.as_tensor(hidden[pi, : int(kp.max())].astype(np.float32))
                slots_p = bridge(hp, torch.as_tensor(kp))
                h_t = torch.as_tensor(has)
                other_slots = torch.where(h_t[:, None, None], slots_p, other_slots)
                far = far | h_t
        own, other = per_sample_flow_loss(planner, rgbd, traj, [slots, other_slots])
        hinge = torch.relu(margin + own - other) * far.float()
        loss = own.mean() + contrast_w * hinge.sum() / far.float().sum().clamp(min=1.0)
    if head is not None and intent_w > 0.0 and labels is not None:
        loss = loss + intent_w * intent_loss(head, slots, torch.as_tensor(labels[idx]), traj)
    return loss


def train_bridge(
    planner: FlowPlannerNet,
    vln: dict[str, np.ndarray],
    hidden: np.ndarray,
    lengths: np.ndarray,
    point_data: dict[str, np.ndarray],
    out: Path,
    *,
    kind: str = "xattn",
    train_planner: bool = True,
    planner_out: Path | None = None,
    steps: int = 1500,
    batch: int = 64,
    lr: float = 1e-3,
    planner_lr: float = 3e-4,
    seed: int = 0,
    resume: bool = False,
    state_dir: Path | None = None,
    progress: bool = False,
    data_meta: dict[str, Any] | None = None,
    intent_w: float = 0.5,
    contrast_w: float = 0.5,
    init_bridge: str | None = None,
    partner: np.ndarray | None = None,
) -> dict[str, Any]:
    """`intent_w` / `contrast_w`: weights of the intent probe and the instruction-contrastive
    hinge (0 = the plain language loss); `init_bridge`: a bridge checkpoint to start from;
    `partner`: pair partner of each sample for the hinge (see `lang_loss`; None = random)."""
    rng = setup(seed)
    cfg = BridgeConfig(
        hidden_dim=hidden.shape[-1],
        n_layers=hidden.shape[-2],
        d=planner.cfg.d,
        n_slots=planner.cfg.n_slots,
        kind=kind,  # type: ignore[arg-type]
    )
    bridge = LatentBridgeNet(cfg)
    if init_bridge is not None:
        bridge = LatentBridge.load(init_bridge, kind=kind).net
        bridge.requires_grad_(True)
    head = IntentHead(cfg.d)
    labels = heading_labels(vln["answer"]) if "answer" in vln else None
    for p in planner.parameters():
        p.requires_grad_(train_planner)
    groups: list[dict[str, Any]] = [
        {"params": [*bridge.parameters(), *head.parameters()], "lr": lr}
    ]
    modules: dict[str, torch.nn.Module] = {"bridge": bridge, "intent_head": head}
    if train_planner:
        groups.append({"params": list(planner.parameters()), "lr": planner_lr})
        modules["planner"] = planner

    def loss(_s: int) -> torch.Tensor:
        lang = lang_loss(
            planner,
            bridge,
            vln,
            hidden,
            lengths,
            rng,
            batch,
            head=head,
            labels=labels,
            intent_w=intent_w,
            contrast_w=contrast_w,
            partner=partner,
        )
        if not train_planner:
            return lang
        return lang + 0.5 * point_loss(planner, point_data, rng, batch // 2)

    stats = fit(
        modules,
        loss,
        steps=steps,
        lr=lr,
        params=groups,
        state_path=state_file(out, state_dir),
        resume=resume,
        progress=progress,
        desc=f"bridge[{kind}]",
    )
    planner.eval()
    meta = metadata(
        model=f"bridge[{kind}]",
        seed=seed,
        batch=batch,
        lr=lr,
        planner_lr=planner_lr,
        trained_planner=train_planner,
        intent_w=intent_w,
        contrast_w=contrast_w,
        init_bridge=init_bridge,
        paired=partner is not None,
        samples=len(lengths),
        data=data_meta,
        **stats,
    )
    LatentBridge(bridge).save(str(out), train_meta=meta)
    if train_planner and planner_out is not None:
        old = planner_out / "train.json"
        prev = json.loads(old.read_text()) if old.exists() else None
        FlowPlanner(planner).save(
            str(planner_out), train_meta={"stage1": prev, "stage2_language": meta}
        )
        for p in planner.parameters():
            p.requires_grad_(False)
    log.info("bridge[%s] saved to %s: %s", kind, out, stats)
    return meta
