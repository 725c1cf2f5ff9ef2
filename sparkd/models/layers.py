"""Transformer building blocks shared by the sparkd models (pre-LN, SDPA attention).

Kept tiny and explicit, nanoGPT style: every model file composes these and documents its own
shapes. Attention uses `F.scaled_dot_product_attention`, which picks the fastest CPU kernel.
"""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import nn


class MLP(nn.Module):
    def __init__(self, d: int, ratio: float = 4.0, dropout: float = 0.0) -> None:
        super().__init__()
        hidden = int(d * ratio)
        self.fc = nn.Linear(d, hidden)
        self.proj = nn.Linear(hidden, d)
        self.drop = nn.Dropout(dropout)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.drop(self.proj(F.gelu(self.fc(x))))


class Attention(nn.Module):
    """Multi-head attention; keys/values from `ctx` (cross) or from `x` itself (self).

    A context shared by the whole batch (batch-1 keys, no mask: the planner's N_c candidates,
    the critic's) is attended by all B·N queries in one call instead of being expanded to B
    copies; the arithmetic per query row is the same (tests compare it with the expanded path).
    """

    def __init__(self, d: int, n_heads: int, d_ctx: int | None = None) -> None:
        super().__init__()
        assert d % n_heads == 0, f"d={d} not divisible by n_heads={n_heads}"
        self.n_heads = n_heads
        self.q = nn.Linear(d, d)
        self.kv = nn.Linear(d_ctx or d, 2 * d)
        self.proj = nn.Linear(d, d)

    def _heads(self, t: torch.Tensor) -> torch.Tensor:
        b, n, c = t.shape
        return t.view(b, n, self.n_heads, c // self.n_heads).transpose(1, 2)  # (B, nh, N, hd)

    def project_kv(self, ctx: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Keys and values of a context, computable once and reused (e.g. across Euler steps)."""
        k, v = self.kv(ctx).chunk(2, dim=-1)  # (B, Nc, d) each
        return self._heads(k), self._heads(v)  # (B, nh, Nc, hd)

    def forward(
        self,
        x: torch.Tensor,  # (B, N, d)
        ctx: torch.Tensor | None = None,  # (B, Nc, d_ctx)
        kv: tuple[torch.Tensor, torch.Tensor] | None = None,
        key_padding_mask: torch.Tensor | None = None,  # (B, Nc) True = ignore
    ) -> torch.Tensor:
        b, n, c = x.shape
        q = self._heads(self.q(x))  # (B, nh, N, hd)
        k, v = kv if kv is not None else self.project_kv(x if ctx is None else ctx)
        if k.shape[0] == 1 and b > 1 and key_padding_mask is None:
            # a context shared by the batch: all B·N queries attend to the one copy at once
            q = q.transpose(0, 1).reshape(1, self.n_heads, b * n, c // self.n_heads)
            y = F.scaled_dot_product_attention(q, k, v)  # (1, nh, B·N, hd)
            y = y.view(self.n_heads, b, n, c // self.n_heads).permute(1, 2, 0, 3)
            return self.proj(y.reshape(b, n, c))
        if k.shape[0] != b:  # a shared context (batch 1) broadcast over a masked batch
            k, v = k.expand(b, -1, -1, -1), v.expand(b, -1, -1, -1)
        mask = None
        if key_padding_mask is not None:
            mask = ~key_padding_mask[:, None, None, :]  # (B, 1, 1, Nc) True = attend
        y = F.scaled_dot_product_attention(q, k, v, attn_mask=mask)  # (B, nh, N, hd)
        return self.proj(y.transpose(1, 2).reshape(b, n, c))


class Block(nn.Module):
    """Pre-LN block: self-attention, optional cross-attention to a context (width `d_ctx`, default
    `d`), MLP."""

    def __init__(
        self, d: int, n_heads: int, mlp_ratio: float, cross: bool, d_ctx: int | None = None
    ) -> None:
        super().__init__()
        self.ln1 = nn.LayerNorm(d)
        self.attn = Attention(d, n_heads)
        self.ln_x = nn.LayerNorm(d) if cross else None
        self.xattn = Attention(d, n_heads, d_ctx) if cross else None
        self.ln2 = nn.LayerNorm(d)
        self.mlp = MLP(d, mlp_ratio)

    def forward(
        self,
        x: torch.Tensor,  # (B, N, d)
        ctx_kv: tuple[torch.Tensor, torch.Tensor] | None = None,
    ) -> torch.Tensor:
        x = x + self.attn(self.ln1(x))
        if self.xattn is not None and self.ln_x is not None:
            assert ctx_kv is not None, "cross-attention block needs a context"
            x = x + self.xattn(self.ln_x(x), kv=ctx_kv)
        return x + self.mlp(self.ln2(x))


def sinusoidal(t: torch.Tensor, dim: int, max_period: float = 1000.0) -> torch.Tensor:
    """Sinusoidal embedding of a scalar per row: (B,) -> (B, dim)."""
    half = dim // 2
    freqs = torch.exp(-math.log(max_period) * torch.arange(half, dtype=torch.float32) / half)
    args = t.float()[:, None] * freqs[None, :] * max_period  # (B, half)
    return torch.cat([torch.cos(args), torch.sin(args)], dim=-1)
