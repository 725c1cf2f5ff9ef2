"""Tiny planner and critic configs and a random observation, shared by the model tests."""

from __future__ import annotations

import numpy as np

from sparkd.models.critic import CriticConfig
from sparkd.models.planner import PlannerConfig

TINY = PlannerConfig(d=32, enc_channels=(8, 8, 16, 16), n_layers=1, n_heads=2)
TINY_CRITIC = CriticConfig(d=16, enc_channels=(8, 8, 8, 16), n_layers=1, n_heads=2)


def obs(seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """A random 64×64 RGB (uint8) and depth (m) frame."""
    rng = np.random.default_rng(seed)
    return rng.integers(0, 255, (64, 64, 3), dtype=np.uint8), rng.uniform(0.1, 5, (64, 64))
