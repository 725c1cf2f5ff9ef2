"""The shared attention layer: the shared-context shortcut computes what the expanded path does."""

from __future__ import annotations

import torch

from sparkd.models.layers import Attention


def test_a_shared_context_gives_the_same_rows_as_one_expanded_to_the_batch() -> None:
    torch.manual_seed(0)
    attn = Attention(32, n_heads=4).eval()
    x = torch.randn(6, 5, 32)  # 6 candidates of 5 tokens
    ctx = torch.randn(1, 7, 32)  # one context shared by all 6
    with torch.no_grad():
        k, v = attn.project_kv(ctx)  # (1, nh, 7, hd)
        shared = attn(x, kv=(k, v))  # the shortcut: all 30 queries against one copy
        expanded = attn(x, kv=(k.expand(6, -1, -1, -1), v.expand(6, -1, -1, -1)))
        rowwise = torch.cat([attn(x[i : i + 1], kv=(k, v)) for i in range(6)])
    assert shared.shape == (6, 5, 32)
    torch.testing.assert_close(shared, expanded, rtol=1e-5, atol=1e-6)
    torch.testing.assert_close(shared, rowwise, rtol=1e-5, atol=1e-6)
    # and the rows differ by candidate: the queries were not mixed up across the batch
    assert not torch.allclose(shared[0], shared[1])
