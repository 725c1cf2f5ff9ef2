"""Room evidence over frames: which kind of room each cell of a world grid lies in.

The room recogniser's 16×16 blocks (`sparkd.models.room_net`) are placed on the 0.25 m grid of
`sparkd.models.evidence` (the start ± 16 m), each at the surface its own median depth shows,
from the robot's own pose; blocks that see nothing within the depth clip are skipped. Each cell
sums its blocks' probabilities per room kind, so P(kind) of a cell is its share of that kind and
N (the sum over kinds) how many block views it got. For the room an instruction names:

* `named_cells`: the centres of cells that read as it (N >= CELL_N, P >= GOOD_P), for the
  frontier search's cost (`distance_to_named`);
* `refutes(xy)`: the cells within REGION_M of `xy`, summed, read as another kind (N >= REGION_N
  and P(named) < VETO_P): an estimate there is not in the named room. `accept` widens "named"
  for this test to kinds the recogniser confuses with it (P(named or those) < VETO_P).

Constants fixed from the recogniser's calibration on val frames before its first closed-loop
run (docs/recipes/2026-12-22d/room_seek.py, whose results this module reproduces).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

from sparkd.models.evidence import DEPTH_MAX, MARGIN_M, RES_M, block_depth, block_geometry

CELL_N, GOOD_P = 3.0, 0.6  # a cell reads as the named room: this many views, this share
REGION_M, REGION_N, VETO_P = 1.0, 20.0, 0.1  # an estimate's surroundings read as another room


def block_points(
    pose: np.ndarray, depth: np.ndarray, fov_deg: float, grid: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where each of a frame's grid × grid blocks lies: world x, y (grid, grid) m of the surface
    its median depth shows from pose (x, y, yaw), and whether it shows one within the depth
    clip (grid, grid) bool."""
    bd = block_depth(np.asarray(depth, np.float32), grid)  # (g, g) m
    u, _ = block_geometry(depth.shape[0], depth.shape[1], fov_deg, grid)  # (g,) tan
    cs, sn = math.cos(pose[2]), math.sin(pose[2])
    x = pose[0] + cs * bd - sn * bd * u[None]
    y = pose[1] + sn * bd + cs * bd * u[None]
    return x, y, bd < DEPTH_MAX - 0.05


class RoomEvidence:
    """The world grid of summed room-kind probabilities of one episode, for one named room."""

    def __init__(self, start_xy: np.ndarray, fov_deg: float, kinds: int, named: int) -> None:
        if not 0 <= named < kinds:
            raise ValueError(f"named room index {named} is not in 0..{kinds - 1}")
        self.origin = np.asarray(start_xy, np.float64) - MARGIN_M
        self.n = int(2 * MARGIN_M / RES_M)
        self.S = np.zeros((self.n, self.n, kinds), np.float32)  # (rows = y, cols = x, K)
        self.named = named
        self.accept: tuple[int, ...] = (named,)  # kinds whose mass `refutes` counts as named's
        self.fov_deg = fov_deg
        self._tree: cKDTree | None = None
        self._dirty = True

    def update(self, pose: np.ndarray, depth: np.ndarray, probs: np.ndarray) -> None:
        """Fold one frame in: pose (x, y, yaw), depth (h, w) m, probs (g, g, K) per block."""
        x, y, ok = block_points(pose, depth, self.fov_deg, probs.shape[0])
        c = np.floor((x - self.origin[0]) / RES_M).astype(int)
        r = np.floor((y - self.origin[1]) / RES_M).astype(int)
        ok &= (r >= 0) & (r < self.n) & (c >= 0) & (c < self.n)
        np.add.at(self.S, (r[ok], c[ok]), probs[ok])
        self._dirty = True

    def p_named(self) -> tuple[np.ndarray, np.ndarray]:
        """Per cell P(named kind) (0 where unseen) and N, each (n, n)."""
        tot = self.S.sum(-1)
        p = np.where(tot > 0, self.S[..., self.named] / np.maximum(tot, 1e-9), 0.0)
        return p, tot

    def named_cells(self) -> np.ndarray:
        """(M, 2) world xy of the centres of the cells that read as the named room."""
        p, tot = self.p_named()
        rc = np.argwhere((tot >= CELL_N) & (p >= GOOD_P))  # (M, 2) row, col
        return self.origin + (rc[:, ::-1] + 0.5) * RES_M  # type: ignore[no-any-return]

    def distance_to_named(self, xy: np.ndarray) -> float:
        """Metres from `xy` to the nearest cell that reads as the named room (0: none yet, so
        the search goes as without a room)."""
        if self._dirty:
            cells = self.named_cells()
            self._tree = cKDTree(cells) if len(cells) else None
            self._dirty = False
        if self._tree is None:
            return 0.0
        return float(self._tree.query(np.asarray(xy, np.float64))[0])

    def region(self, xy: np.ndarray) -> tuple[float, float]:
        """P(`accept` kinds) and N of the cells within REGION_M (a square) of `xy`, summed."""
        rr = math.ceil(REGION_M / RES_M)
        c0, r0 = np.floor((np.asarray(xy, np.float64) - self.origin) / RES_M).astype(int)
        win = self.S[max(r0 - rr, 0) : max(r0 + rr + 1, 0), max(c0 - rr, 0) : max(c0 + rr + 1, 0)]
        tot = float(win.sum())
        return (float(win[..., list(self.accept)].sum()) / tot if tot > 0 else 0.0), tot

    def refutes(self, xy: np.ndarray) -> bool:
        """Do the surroundings of `xy` read as another room than the named one?"""
        p, tot = self.region(xy)
        return tot >= REGION_N and p < VETO_P


__all__ = ["CELL_N", "GOOD_P", "REGION_M", "REGION_N", "VETO_P", "RoomEvidence", "block_points"]
