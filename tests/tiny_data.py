"""A tiny synthetic training set (every key the training loops read), shared by the train tests."""

from __future__ import annotations

import numpy as np


def synthetic(n: int = 24, seed: int = 0) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    t = np.linspace(0.25, 3.0, 12)
    side = rng.choice([-1.0, 1.0], n)
    traj = np.stack([np.tile(t, (n, 1)), side[:, None] * 0.3 * t, np.tile(0 * t, (n, 1))], -1)
    rgb = rng.integers(0, 255, (n, 64, 64, 3), dtype=np.uint8)
    rgb[side > 0, :, :32] = 255  # the image tells the side
    cand = np.repeat(traj[:, None], 4, 1) * rng.uniform(0.2, 1.5, (n, 4, 1, 1))
    return {
        "rgb": rgb,
        "depth": rng.uniform(0.5, 5, (n, 64, 64)).astype(np.float16),
        "goal": np.stack([np.full(n, 3.0), 2 * side], -1).astype(np.float32),
        "traj": traj.astype(np.float32),
        "t": np.arange(n, dtype=np.int32),
        "episode": np.repeat(np.arange(n // 4), 4).astype(np.int32),
        "cand": cand.astype(np.float16),
        "value": -np.abs(cand[:, :, -1, 0] - 2.0).astype(np.float32),
        "instruction": np.array(["go to the desk"] * n),
        "answer": np.array(
            ["head left . goal far" if s > 0 else "head right . goal far" for s in side]
        ),
    }
