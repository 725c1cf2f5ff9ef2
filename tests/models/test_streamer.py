"""HiddenStreamer: forward hooks capture exactly the designated layers, per token."""

from __future__ import annotations

import pytest
import torch
from torch import nn

from sparkd.models.streamer import HiddenStreamer


class TupleLayer(nn.Module):
    """Returns (hidden, extra) like many Hugging Face decoder layers."""

    def __init__(self, d: int) -> None:
        super().__init__()
        self.lin = nn.Linear(d, d)

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, None]:
        return torch.tanh(self.lin(x)), None


def run(layers: nn.ModuleList, x: torch.Tensor) -> list[torch.Tensor]:
    outs = []
    for layer in layers:
        y = layer(x)
        x = y[0] if isinstance(y, tuple) else y
        outs.append(x)
    return outs


@pytest.mark.parametrize("tuple_out", [False, True])
def test_hooks_capture_designated_layers(tuple_out: bool) -> None:
    torch.manual_seed(0)
    layers = nn.ModuleList(
        TupleLayer(8) if tuple_out else nn.Sequential(nn.Linear(8, 8), nn.Tanh()) for _ in range(6)
    )
    s = HiddenStreamer(layers, (2, 3, 4))
    for k in range(1, 4):
        x = torch.randn(2, 5, 8)
        outs = run(layers, x)
        h = s.step()  # (B, L, D)
        assert h.shape == (2, 3, 8)
        for j, i in enumerate((2, 3, 4)):
            torch.testing.assert_close(h[:, j], outs[i][:, -1])
        assert len(s) == k
    assert s.history().shape == (2, 3, 3, 8)  # (B, L, k, D)
    s.reset()
    assert len(s) == 0


def test_switch_off_removes_hooks() -> None:
    layers = nn.ModuleList(nn.Linear(4, 4) for _ in range(3))
    s = HiddenStreamer(layers, (1,), enabled=False)
    run(layers, torch.randn(1, 2, 4))
    assert not s.enabled
    with pytest.raises(RuntimeError):
        s.step()
    s.enabled = True
    run(layers, torch.randn(1, 2, 4))
    assert s.step().shape == (1, 1, 4)
    s.enabled = False
    assert all(len(m._forward_hooks) == 0 for m in layers)


def test_bad_indices_rejected() -> None:
    layers = nn.ModuleList(nn.Linear(4, 4) for _ in range(3))
    with pytest.raises(ValueError):
        HiddenStreamer(layers, (3,))
    with pytest.raises(ValueError):
        HiddenStreamer(layers, ())
