"""Sequence-to-Slot Latent Bridge (SPARK-VLN eq. 9–12): hidden prefix H^(1:k) -> slots R_t.

m_{l,k} = h_l^(k) + e_layer(l) + e_time(k)                      (eq. 9, learnable, D-dim)
M~ = M W_p ∈ R^{(L·k)×d}                                        (eq. 10)
z_i = q_i + CrossAttn(q_i, M~), then z_i + FFN(z_i)            (eq. 11, N learnable queries)
R_t = [z_1 … z_N] ∈ R^{N×d}                                     (eq. 12)

The `meanpool` ablation replaces the cross-attention with the mean over the L·k projected tokens,
broadcast to N slots through per-slot MLP offsets. Any prefix length 1 ≤ k ≤ max_k is accepted;
training uses random prefixes, batched with a key padding mask.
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
from sparkd.models.layers import MLP, Attention


@dataclass(frozen=True)
class BridgeConfig:
    hidden_dim: int = 128  # D of the VLM
    n_layers: int = 3  # L stream layers
    d: int = 128  # planner dimension
    n_slots: int = 8  # N
    n_heads: int = 4
    max_k: int = 48  # longest prefix with its own e_time; longer prefixes reuse the last
    kind: Literal["xattn", "meanpool"] = "xattn"


class LatentBridgeNet(nn.Module):
    def __init__(self, cfg: BridgeConfig) -> None:
        super().__init__()
        self.cfg = cfg
        self.e_layer = nn.Parameter(torch.zeros(cfg.n_layers, cfg.hidden_dim))
        self.e_time = nn.Parameter(torch.zeros(cfg.max_k, cfg.hidden_dim))
        self.ln_in = nn.LayerNorm(cfg.hidden_dim)
        self.w_p = nn.Linear(cfg.hidden_dim, cfg.d, bias=False)  # W_p
        self.queries = nn.Parameter(torch.randn(cfg.n_slots, cfg.d) * 0.02)  # Q
        self.ln_q = nn.LayerNorm(cfg.d)
        self.ln_m = nn.LayerNorm(cfg.d)
        self.xattn = Attention(cfg.d, cfg.n_heads) if cfg.kind == "xattn" else None
        self.pool_mlp = MLP(cfg.d, 2.0) if cfg.kind == "meanpool" else None
        self.ln_ffn = nn.LayerNorm(cfg.d)
        self.ffn = MLP(cfg.d, 2.0)
        nn.init.normal_(self.e_layer, std=0.02)
        nn.init.normal_(self.e_time, std=0.02)

    def forward(
        self,
        hidden: torch.Tensor,  # (B, K, L, D) prefix, padded to K
        lengths: torch.Tensor | None = None,  # (B,) valid prefix length k per row
    ) -> torch.Tensor:
        b, k, n_l, _ = hidden.shape
        if n_l != self.cfg.n_layers:
            raise ValueError(f"hidden has {n_l} layers, bridge expects {self.cfg.n_layers}")
        t_idx = torch.arange(k).clamp(max=self.cfg.max_k - 1)
        m = self.ln_in(hidden) + self.e_layer[None, None] + self.e_time[t_idx][None, :, None]
        m = self.ln_m(self.w_p(m)).flatten(1, 2)  # (B, K*L, d) memory M~
        pad = None
        if lengths is not None:
            pad = (torch.arange(k)[None, :] >= lengths[:, None]).repeat_interleave(n_l, dim=1)
        q = self.queries.expand(b, -1, -1)  # (B, N, d)
        if self.xattn is not None:
            z = q + self.xattn(self.ln_q(q), ctx=m, key_padding_mask=pad)  # (B, N, d) eq. 11
        else:
            assert self.pool_mlp is not None
            if pad is None:
                pooled = m.mean(dim=1)  # (B, d)
            else:
                keep = (~pad).float()[..., None]  # (B, K*L, 1)
                pooled = (m * keep).sum(1) / keep.sum(1).clamp(min=1.0)
            z = q + self.pool_mlp(pooled)[:, None]  # (B, N, d)
        return z + self.ffn(self.ln_ffn(z))  # (B, N, d) R_t


class LatentBridge:
    """Runtime wrapper: `bridge(hidden_prefix (k, L, D)) -> slots (N, d)` in numpy."""

    def __init__(self, net: LatentBridgeNet) -> None:
        self.net = set_eval(net)
        self.cfg = net.cfg

    @property
    def kind(self) -> str:
        return self.cfg.kind

    @staticmethod
    def asset_name(kind: str) -> str:
        return "bridge" if kind == "xattn" else f"bridge_{kind}"

    @classmethod
    def load(cls, path: str | None = None, kind: str = "xattn") -> LatentBridge:
        ckpt = resolve(path, cls.asset_name(kind))
        if ckpt is None:
            return cls(LatentBridgeNet(BridgeConfig(kind=kind)))  # type: ignore[arg-type]
        net = LatentBridgeNet(config_from_dict(BridgeConfig, read_config(ckpt)))
        load_weights(ckpt, net)
        return cls(net)

    def save(self, path: str, train_meta: dict[str, object] | None = None) -> None:
        save_checkpoint(path, self.net, self.cfg, train_meta=train_meta)

    @torch.inference_mode()
    def __call__(self, hidden_prefix: np.ndarray) -> np.ndarray:
        h = torch.from_numpy(np.array(hidden_prefix, dtype=np.float32))
        if h.ndim != 3 or h.shape[0] < 1:
            raise ValueError(f"hidden_prefix must be (k>=1, L, D), got {tuple(h.shape)}")
        return self.net(h[None])[0].numpy().astype(np.float32)  # (N, d)
