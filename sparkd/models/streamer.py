"""Token-Wise Hidden Streamer (SPARK-VLN eq. 7–8): per generated token, the hidden states of a
designated subset of decoder layers, h_L^(k) = [h_l1; …; h_lL] ∈ R^{L×D}, accumulated into
H^(k) ∈ R^{L×k×D}.

It works on any list of torch modules whose forward returns the hidden states (a tensor, or a
tuple whose first item is the tensor) of shape (B, T, D): the embedded VLM's blocks and the
decoder layers of Hugging Face models alike. `torch.nn.Module.register_forward_hook` captures
the output at the last position of every forward pass, i.e. the position that produced the next
token. Switching streaming off removes the hooks, so decoding pays nothing for them.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import torch
from torch import nn
from torch.utils.hooks import RemovableHandle


class HiddenStreamer:
    def __init__(
        self, layers: Sequence[nn.Module], indices: Sequence[int], enabled: bool = True
    ) -> None:
        n = len(layers)
        bad = [i for i in indices if not 0 <= i < n]
        if bad or not indices:
            raise ValueError(f"stream layer indices {list(indices)} invalid for {n} layers")
        self.layers = list(layers)
        self.indices = tuple(int(i) for i in indices)
        self._handles: list[RemovableHandle] = []
        self._current: dict[int, torch.Tensor] = {}
        self._history: list[torch.Tensor] = []
        if enabled:
            self.attach()

    # --- hooks ---------------------------------------------------------------------------------
    @property
    def enabled(self) -> bool:
        return bool(self._handles)

    @enabled.setter
    def enabled(self, value: bool) -> None:
        if value and not self._handles:
            self.attach()
        elif not value:
            self.detach()

    def attach(self) -> None:
        if self._handles:
            return
        for slot, idx in enumerate(self.indices):
            self._handles.append(self.layers[idx].register_forward_hook(self._hook(slot)))

    def detach(self) -> None:
        for h in self._handles:
            h.remove()
        self._handles.clear()
        self._current.clear()

    def _hook(self, slot: int) -> Any:
        def hook(_module: nn.Module, _inputs: Any, output: Any) -> None:
            hidden = output[0] if isinstance(output, tuple | list) else output  # (B, T, D)
            if hidden.ndim == 2:  # some layers return (T, D) for batch 1
                hidden = hidden[None]
            last = hidden[:, -1]  # (B, D), a view: no copy on the decode hot path
            if last.requires_grad:
                last = last.detach()
            self._current[slot] = last if last.dtype == torch.float32 else last.float()

        return hook

    # --- per-token collection ------------------------------------------------------------------
    def step(self) -> torch.Tensor:
        """h_L^(k) of the forward pass that just ran: (B, L, D); appended to the history."""
        if len(self._current) != len(self.indices):
            raise RuntimeError(
                f"streamer captured {len(self._current)} of {len(self.indices)} layers; "
                "is it attached and did a forward pass run?"
            )
        h = torch.stack([self._current[s] for s in range(len(self.indices))], dim=1)  # (B, L, D)
        self._current.clear()
        self._history.append(h)
        return h

    def history(self) -> torch.Tensor:
        """H^(k): (B, L, k, D) over the tokens collected since the last reset."""
        if not self._history:
            raise RuntimeError("no token collected yet")
        return torch.stack(self._history, dim=2)

    def __len__(self) -> int:
        return len(self._history)

    def reset(self) -> None:
        self._current.clear()
        self._history.clear()
