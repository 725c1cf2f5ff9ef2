"""The heading intent the slots carry, and a turn in place when it points behind the robot.

The VLN planner is steered by slots only (DESIGN §5). Given the intent "head back" or "head sharp
left / right" the learned planner, like the PointNav one with a waypoint behind it, proposes short
hesitant arcs: in the seek front-end's timeouts the robot creeps at 0.0–0.1 m/s for 10–35 s while
the answer says "head back" (docs/models-journal.md, 2026-12-22 03:08 UTC).

* `IntentProbe`: a small MLP over the slots that reads the answer's `head` clause (one of
  `HEADINGS`). It is trained per bridge (`sparkd.train.intent`) on the slots of random prefixes of
  answers teacher-forced through the frozen VLM; prefixes too short to name the heading are part
  of its data, so it is unsure on them.
* `SlotTurn`: the planner's rotation shim for slot goals, as `RouteTurn` is for the PointNav
  route. While the probe is sure (`TurnConfig`-like thresholds) that the intent is "back" or
  "sharp left / right", τ* is replaced by a turn in place to that side ("back": the side of the
  last sharp intent, else left), until the intent is "left", "ahead", "right" or "stop".

Nothing crosses to the planner but the slots: the probe reads what the planner is given.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from torch import nn

from sparkd.models.checkpoint import config_from_dict, load_weights, read_config, save_checkpoint
from sparkd.models.reasoning import HEADINGS

TURN_HEADINGS = {"sharp left": 1.0, "sharp right": -1.0, "back": 0.0}  # side: + left


@dataclass(frozen=True)
class IntentConfig:
    n_slots: int = 8
    d: int = 128
    hidden: int = 64
    bridge: str = "bridge_label"  # the asset whose slots it reads


class IntentProbe(nn.Module):
    """slots (B, N, d) -> logits over `HEADINGS` (B, 7)."""

    def __init__(self, cfg: IntentConfig | None = None) -> None:
        super().__init__()
        self.cfg = cfg or IntentConfig()
        c = self.cfg
        self.norm = nn.LayerNorm(c.n_slots * c.d)
        self.mlp = nn.Sequential(
            nn.Linear(c.n_slots * c.d, c.hidden), nn.GELU(), nn.Linear(c.hidden, len(HEADINGS))
        )

    def forward(self, slots: torch.Tensor) -> torch.Tensor:
        return self.mlp(self.norm(slots.flatten(1)))

    @torch.inference_mode()
    def predict(self, slots: np.ndarray) -> tuple[str, float]:
        """The most likely heading of one slot set (N, d) and its probability."""
        x = torch.from_numpy(np.asarray(slots, np.float32))
        if x.shape != (self.cfg.n_slots, self.cfg.d):
            raise ValueError(
                f"slots must be ({self.cfg.n_slots}, {self.cfg.d}), got {tuple(x.shape)}"
            )
        p = torch.softmax(self(x[None])[0], 0)
        i = int(torch.argmax(p))
        return HEADINGS[i], float(p[i])

    @classmethod
    def load(cls, path: str | Path) -> IntentProbe:
        net = cls(config_from_dict(IntentConfig, read_config(path)))
        load_weights(Path(path), net)
        return net.eval()

    def save(self, path: str | Path, train_meta: dict[str, object] | None = None) -> None:
        save_checkpoint(path, self, self.cfg, train_meta=train_meta)


@dataclass(frozen=True)
class SlotTurnConfig:
    sure: float = 0.8  # the probe's probability needed to start (or stop) a turn
    sharp_rad: float = math.radians(90)  # the turn asked for by "sharp left / right"...
    back_rad: float = math.radians(170)  # ...and by "back"
    horizon: int = 12  # points per trajectory (the planner's)
    # the intents that start a turn; once turning, a sharp intent steers it until the intent is
    # "left", "ahead", "right" or "stop"
    on: tuple[str, ...] = ("sharp left", "sharp right", "back")


class SlotTurn:
    """Per episode: `reset`, then `step(slots)` each plan → an (H, 3) turn in place or None."""

    def __init__(self, probe: IntentProbe, cfg: SlotTurnConfig | None = None) -> None:
        self.probe = probe
        self.cfg = cfg or SlotTurnConfig()
        self._side = 0.0  # + left, - right, 0 not turning
        self._last_sharp = 1.0
        self.turns = 0  # turns started (all episodes)

    def reset(self) -> None:
        self._side, self._last_sharp = 0.0, 1.0

    @property
    def turning(self) -> bool:
        return self._side != 0.0

    def step(self, slots: np.ndarray) -> np.ndarray | None:
        c = self.cfg
        heading, p = self.probe.predict(slots)
        angle = c.sharp_rad  # unsure mid-turn, or a sharp intent not in `on`: keep turning
        if p >= c.sure:
            side = TURN_HEADINGS.get(heading, 0.0)
            if side != 0.0:
                self._last_sharp = side
            if heading in c.on or (self.turning and heading in TURN_HEADINGS):
                if not self.turning:
                    self.turns += 1
                # "back" keeps a turn's side, or takes the last sharp one's
                self._side = side or self._side or self._last_sharp
                angle = c.back_rad if heading == "back" else c.sharp_rad
            elif heading not in TURN_HEADINGS:
                self._side = 0.0
        if not self.turning:
            return None
        traj = np.zeros((c.horizon, 3), np.float32)  # stay put, turn
        traj[:, 2] = self._side * angle
        return traj
