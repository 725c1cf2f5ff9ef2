"""Grid maths shared by the static world: rasterising boxes, the signed ESDF, components.

The grid is row-major `[row, col] = [iy, ix]`; cell (0, 0) has its lower-left corner at the
scene origin. The ESDF is measured between cell centres: a free cell holds the distance to the
nearest blocked cell centre (positive), a blocked cell minus the distance to the nearest free one.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from scipy import ndimage


def rasterize_boxes(
    shape: tuple[int, int], resolution: float, boxes: Iterable[tuple[float, float, float, float]]
) -> np.ndarray:
    """bool (H, W), True where a cell centre lies inside (or on) any box (xmin, ymin, xmax, ymax)."""
    occ = np.zeros(shape, dtype=bool)
    h, w = shape
    for x0, y0, x1, y1 in boxes:
        c0 = max(int(np.ceil(x0 / resolution - 0.5 - 1e-6)), 0)
        c1 = min(int(np.floor(x1 / resolution - 0.5 + 1e-6)), w - 1)
        r0 = max(int(np.ceil(y0 / resolution - 0.5 - 1e-6)), 0)
        r1 = min(int(np.floor(y1 / resolution - 0.5 + 1e-6)), h - 1)
        if c1 >= c0 and r1 >= r0:
            occ[r0 : r1 + 1, c0 : c1 + 1] = True
    return occ


def signed_esdf(occupancy: np.ndarray, resolution: float) -> np.ndarray:
    """float32 (H, W) signed Euclidean distance (m): > 0 in free space, < 0 inside obstacles."""
    if occupancy.all():
        return np.full(occupancy.shape, -np.inf, dtype=np.float32)
    if not occupancy.any():
        return np.full(occupancy.shape, np.inf, dtype=np.float32)
    outside = ndimage.distance_transform_edt(~occupancy)  # free cells: distance to blocked
    inside = ndimage.distance_transform_edt(occupancy)  # blocked cells: distance to free
    return ((outside - inside) * resolution).astype(np.float32)


def largest_component(mask: np.ndarray) -> np.ndarray:
    """bool mask of the largest 8-connected component of `mask` (all False if empty)."""
    labels, n = ndimage.label(mask, structure=np.ones((3, 3), dtype=bool))
    if n == 0:
        return np.zeros_like(mask, dtype=bool)
    sizes = np.bincount(labels.ravel())
    sizes[0] = 0
    return labels == int(np.argmax(sizes))


def bilinear(
    field: np.ndarray, origin: np.ndarray, resolution: float, xy: np.ndarray
) -> np.ndarray:
    """Sample `field` (H, W) at world points xy (..., 2) by bilinear interpolation of cell centres.

    Infinite neighbours propagate (a point next to unreachable cells reads inf)."""
    p = (np.asarray(xy, dtype=np.float64) - origin) / resolution - 0.5
    h, w = field.shape
    cx = np.clip(p[..., 0], 0.0, w - 1.0)
    cy = np.clip(p[..., 1], 0.0, h - 1.0)
    x0 = (
        np.minimum(np.floor(cx).astype(np.int64), w - 2)
        if w > 1
        else np.zeros_like(cx, dtype=np.int64)
    )
    y0 = (
        np.minimum(np.floor(cy).astype(np.int64), h - 2)
        if h > 1
        else np.zeros_like(cy, dtype=np.int64)
    )
    fx, fy = cx - x0, cy - y0
    x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
    f = field.astype(np.float64)
    with np.errstate(invalid="ignore"):
        top = f[y0, x0] * (1 - fx) + f[y0, x1] * fx
        bot = f[y1, x0] * (1 - fx) + f[y1, x1] * fx
        out = top * (1 - fy) + bot * fy
    # inf * 0 gives nan: such a point touches an unreachable cell
    return np.where(np.isnan(out), np.inf, out)
