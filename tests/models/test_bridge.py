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


def test_intent_labels_and_contrastive_terms() -> None:
    from sparkd.models.planner import FlowPlannerNet, PlannerConfig
    from sparkd.models.reasoning import HEADINGS
    from sparkd.train.bridge import (
        IntentHead,
        heading_labels,
        intent_loss,
        lang_loss,
        per_sample_flow_loss,
        traj_direction,
    )

    ans = np.array(
        ["head sharp left . goal far . the next action is stop", "nonsense", "head back"]
    )
    assert heading_labels(ans).tolist() == [
        HEADINGS.index("sharp left"),
        -1,
        HEADINGS.index("back"),
    ]
    traj = torch.zeros(2, 12, 3)
    traj[0, 7, :2] = torch.tensor([1.0, 1.0])
    traj[1, 7, :2] = torch.tensor([0.0, -2.0])
    d = traj_direction(traj)
    assert torch.allclose(d[1], torch.tensor([0.0, -1.0])) and torch.allclose(
        d.norm(dim=-1), torch.ones(2)
    )
    torch.manual_seed(0)
    head = IntentHead(8)
    slots = torch.randn(2, 4, 8, requires_grad=True)
    loss = intent_loss(head, slots, torch.tensor([0, -1]), traj)
    loss.backward()
    assert torch.isfinite(loss) and slots.grad is not None and slots.grad.abs().sum() > 0

    planner = FlowPlannerNet(
        PlannerConfig(d=8, enc_channels=(4, 4, 8, 8), n_layers=1, n_heads=2, n_slots=4)
    )
    rgbd = torch.rand(2, 4, 64, 64)
    own, other = per_sample_flow_loss(planner, rgbd, traj, [slots, slots.flip(0)])
    assert own.shape == (2,) and other.shape == (2,) and torch.isfinite(own - other).all()

    rng = np.random.default_rng(0)
    n = 6
    data = {
        "rgb": rng.integers(0, 255, (n, 64, 64, 3), dtype=np.uint8),
        "depth": rng.uniform(0.5, 4.0, (n, 64, 64)).astype(np.float16),
        "goal": rng.normal(size=(n, 2)).astype(np.float32),
        "traj": rng.normal(size=(n, 12, 3)).astype(np.float32) * 2,
    }
    bridge = LatentBridgeNet(BridgeConfig(kind="xattn", **CFG))
    hidden = rng.normal(size=(n, 5, 3, 16)).astype(np.float16)
    lengths = np.full(n, 5)
    labels = rng.integers(0, len(HEADINGS), n)
    full = lang_loss(planner, bridge, data, hidden, lengths, rng, 4, head, labels, 0.5, 0.5)
    plain = lang_loss(planner, bridge, data, hidden, lengths, rng, 4)
    assert torch.isfinite(full) and torch.isfinite(plain) and full.requires_grad
