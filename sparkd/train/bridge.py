"""Bridge (+ planner language path) training on hidden states of the FROZEN trained VLM.

1. `vlm_hidden`: the trained VLM answers every VLN train sample greedily (batched, KV cache) and
   the streamer records H^(1:K) (the VLM's own tokens, exactly what it streams at run time).
2. `train_bridge`: each step draws VLN samples with a RANDOM prefix length k ∈ [1, K_i], builds
   slots R = bridge(H^(1:k)) and applies the rectified-flow loss of the planner conditioned on
   the slots only (modality "language", no goal coordinate), jointly updating the bridge and the
   planner; a point-goal batch is mixed into every step so the PointNav path keeps working.
   The `meanpool` ablation bridge is trained the same way against the final, frozen planner.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path
from typing import Any

import numpy as np
import torch

from sparkd.models.bridge import BridgeConfig, LatentBridge, LatentBridgeNet
from sparkd.models.planner import LANG, FlowPlanner, FlowPlannerNet
from sparkd.models.vlm import VlmReasoner
from sparkd.train.common import fit, metadata, setup
from sparkd.train.planner import obs_batch, point_loss
from sparkd.train.vlm import VlmBatcher

log = logging.getLogger(__name__)


def vlm_hidden(
    r: VlmReasoner, data: dict[str, np.ndarray], batch: int = 64, progress: bool = False
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """tokens (S, K) int32, hidden (S, K, L, D) float16, lengths (S,) of the VLM's own answers."""
    b = VlmBatcher(data, r.tokenizer, r.cfg)
    k_max = r.cfg.max_answer + 1
    n_l, d = len(r.stream_layers), r.hidden_dim
    toks = np.full((b.n, k_max), r.tokenizer.pad_id, np.int32)
    hid = np.zeros((b.n, k_max, n_l, d), np.float16)
    lengths = np.zeros(b.n, np.int32)
    r.streaming = True
    it = range(0, b.n, batch)
    if progress:
        from tqdm import tqdm

        it = tqdm(it, desc="vlm hidden", dynamic_ncols=True)
    for s in it:
        idx = np.arange(s, min(s + batch, b.n))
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


def lang_loss(
    planner: FlowPlannerNet,
    bridge: LatentBridgeNet,
    data: dict[str, np.ndarray],
    hidden: np.ndarray,
    lengths: np.ndarray,
    rng: np.random.Generator,
    batch: int,
) -> torch.Tensor:
    idx = rng.integers(len(lengths), size=batch)
    k = np.minimum(rng.integers(1, lengths[idx] + 1), lengths[idx])  # random prefix lengths
    kmax = int(k.max())
    h = torch.as_tensor(hidden[idx, :kmax].astype(np.float32))  # (B, kmax, L, D)
    slots = bridge(h, torch.as_tensor(k))  # (B, N, d)
    rgbd, _, traj = obs_batch(data, idx, np.zeros(batch, bool))
    modality = torch.full((batch,), LANG)
    return planner.loss(rgbd, traj, modality, slots=slots)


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
) -> dict[str, Any]:
    rng = setup(seed)
    cfg = BridgeConfig(
        hidden_dim=hidden.shape[-1],
        n_layers=hidden.shape[-2],
        d=planner.cfg.d,
        n_slots=planner.cfg.n_slots,
        kind=kind,  # type: ignore[arg-type]
    )
    bridge = LatentBridgeNet(cfg)
    for p in planner.parameters():
        p.requires_grad_(train_planner)
    groups: list[dict[str, Any]] = [{"params": list(bridge.parameters()), "lr": lr}]
    modules: dict[str, torch.nn.Module] = {"bridge": bridge}
    if train_planner:
        groups.append({"params": list(planner.parameters()), "lr": planner_lr})
        modules["planner"] = planner

    def loss(_s: int) -> torch.Tensor:
        lang = lang_loss(planner, bridge, vln, hidden, lengths, rng, batch)
        if not train_planner:
            return lang
        return lang + 0.5 * point_loss(planner, point_data, rng, batch // 2)

    stats = fit(
        modules,
        loss,
        steps=steps,
        lr=lr,
        params=groups,
        state_path=(state_dir or out.parent) / f"{out.name}.state.safetensors",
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
