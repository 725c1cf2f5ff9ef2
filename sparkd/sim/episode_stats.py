"""Summary statistics of a set of episodes (the numbers behind the paper's benchmark figure)."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

import numpy as np

from sparkd.sim.episodes import EpisodeSpec
from sparkd.sim.instructions import vocabulary


def _quantiles(values: Sequence[float]) -> dict[str, float]:
    if not values:
        return {}
    v = np.asarray(values, dtype=np.float64)
    q = np.quantile(v, [0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0])
    keys = ("min", "q10", "q25", "median", "q75", "q90", "max")
    return {k: round(float(x), 3) for k, x in zip(keys, q, strict=True)} | {
        "mean": round(float(v.mean()), 3)
    }


def episode_stats(specs: Sequence[EpisodeSpec]) -> dict[str, object]:
    """Geodesic and patrol-length distributions, pattern and scene counts, vocabulary by role."""
    peds = [p for s in specs for p in s.pedestrians]
    texts = [s.instruction for s in specs if s.instruction]
    return {
        "episodes": len(specs),
        "tasks": dict(Counter(s.task for s in specs)),
        "scene_kinds": dict(Counter(s.scene_kind for s in specs)),
        "geodesic_m": _quantiles([s.geodesic_m for s in specs]),
        "patrol_length_m": _quantiles([p.length_m for p in peds]),
        "pedestrians_per_episode": _quantiles([len(s.pedestrians) for s in specs]),
        "patterns": dict(Counter(p.pattern for p in peds)),
        "encounters_per_episode_min": min(
            (sum(p.pattern != "background" for p in s.pedestrians) for s in specs), default=0
        ),
        "templates": dict(Counter(s.template for s in specs if s.template)),
        "vocabulary": vocabulary(texts),
    }
