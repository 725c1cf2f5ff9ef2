"""Synthetic depth frames of the 2.5D caster (a 64-px, 90° camera) for the EgoMap tests."""

from __future__ import annotations

import numpy as np

H = W = 64
F = 32.0  # focal length (px) of a 64-px, 90° camera


def frame(
    obstacles: list[tuple[int, int, float, float]], cam_h: float = 1.0, ceiling: float = 2.5
) -> np.ndarray:
    """Depth (H, W) of an empty room (floor, ceiling, nothing within 5 m) with obstacles given as
    (first column, last column, perpendicular depth m, top height m)."""
    dv = (np.arange(H) + 0.5) - H / 2
    with np.errstate(divide="ignore"):
        plane = np.where(dv > 0, cam_h * F / dv, (ceiling - cam_h) * F / -dv)
    d = np.repeat(np.minimum(plane, 5.0)[:, None], W, 1).astype(np.float32)
    for c0, c1, depth, top in obstacles:
        z = cam_h - dv * depth / F  # height each row sees at that depth
        rows = (z >= 0) & (z <= top)
        cols = slice(c0, c1 + 1)
        d[rows, cols] = np.minimum(d[rows, cols], depth)
    return d
