"""The signed ESDF matches a brute-force distance on small grids."""

from __future__ import annotations

import numpy as np

from sparkd.sim.grid import bilinear, rasterize_boxes, signed_esdf
from sparkd.sim.scenes import make_scene


def _brute(occ: np.ndarray, res: float) -> np.ndarray:
    rc = np.argwhere(np.ones_like(occ))
    blocked, free = np.argwhere(occ), np.argwhere(~occ)
    out = np.empty(occ.shape)
    for r, c in rc:
        other = free if occ[r, c] else blocked
        d = np.min(np.hypot(other[:, 0] - r, other[:, 1] - c)) * res
        out[r, c] = -d if occ[r, c] else d
    return out


def test_esdf_matches_brute_force() -> None:
    rng = np.random.default_rng(0)
    for _ in range(5):
        occ = rng.random((17, 23)) < 0.15
        occ[5:9, 4:12] = True
        got = signed_esdf(occ, 0.05)
        assert got.dtype == np.float32
        np.testing.assert_allclose(got, _brute(occ, 0.05), atol=1e-6)


def test_esdf_sign_convention_on_scene() -> None:
    s = make_scene("bedroom", 4)
    assert (s.esdf[s.occupancy] < 0).all()
    assert (s.esdf[~s.occupancy] > 0).all()
    assert (s.esdf[s.traversable] > s.robot_radius).all()


def test_rasterize_box_cells() -> None:
    occ = rasterize_boxes((10, 10), 0.1, [(0.2, 0.3, 0.5, 0.5)])
    rows, cols = np.nonzero(occ)
    assert set(cols) == {2, 3, 4} and set(rows) == {3, 4}


def test_bilinear_interpolates_cell_centres() -> None:
    f = np.arange(12, dtype=np.float32).reshape(3, 4)
    origin = np.zeros(2)
    assert bilinear(f, origin, 1.0, np.array([0.5, 0.5])) == 0.0
    assert np.isclose(bilinear(f, origin, 1.0, np.array([1.0, 0.5])), 0.5)
    assert np.isclose(bilinear(f, origin, 1.0, np.array([0.5, 1.0])), 2.0)
