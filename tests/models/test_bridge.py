"""Sequence-to-Slot bridge: any prefix length, padding-mask equivalence, both variants."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from sparkd.models.bridge import BridgeConfig, LatentBridge, LatentBridgeNet

CFG = dict(hidden_dim=16, n_layers=3, d=8, n_slots=4, n_heads=2, max_k=6)


@pytest.mark.parametrize("kind", ["xattn", "meanpool"])
def test_every_prefix_length(kind: str) -> None:
    torch.manual_seed(0)
    b = LatentBridge(LatentBridgeNet(BridgeConfig(kind=kind, **CFG)))  # type: ignore[arg-type]
    rng = np.random.default_rng(0)
    h = rng.normal(size=(10, 3, 16)).astype(np.float32)
    outs = []
    for k in range(1, 11):  # beyond max_k too
        s = b(h[:k])
        assert s.shape == (4, 8) and s.dtype == np.float32 and np.isfinite(s).all()
        outs.append(s)
    assert not np.allclose(outs[0], outs[4])  # the prefix matters
    with pytest.raises(ValueError):
        b(h[:0])
    assert b.kind == kind


@pytest.mark.parametrize("kind", ["xattn", "meanpool"])
def test_padded_batch_equals_single(kind: str) -> None:
    torch.manual_seed(0)
    net = LatentBridgeNet(BridgeConfig(kind=kind, **CFG)).eval()  # type: ignore[arg-type]
    h = torch.randn(3, 5, 3, 16)
    lengths = torch.tensor([1, 3, 5])
    with torch.no_grad():
        batched = net(h, lengths)
        for i, k in enumerate(lengths.tolist()):
            torch.testing.assert_close(batched[i], net(h[i : i + 1, :k])[0], rtol=1e-5, atol=1e-6)


def test_layer_count_checked() -> None:
    net = LatentBridgeNet(BridgeConfig(**CFG))  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="layers"):
        net(torch.randn(1, 2, 2, 16))
