"""Target evidence over frames: log-odds that the named target stands in each cell of a world grid.

The detector's 16×16 blocks (`sparkd.models.detector`) are placed on a 0.25 m grid around the
start, each at the surface its own depth shows (the block's median depth, 5 m when clipped), from
the robot's own pose. A block adds the log-odds of its probability (the training's positive-block
weight divided out) against a prior of `PRIOR`; a block that shows an obstacle within `NEG_MAX_M`
without the target lowers its cell, so a cell seen again without the target loses what a flicker
gave it. Per cell and frame the strongest positive, else the weakest negative, counts (frames at
10 Hz are correlated: one update is clipped to `STEP_CLIP`). A cell refuted on approach gets no
positive evidence again in the episode.

Constants as fixed before the first run of the 2026-12-21b recipes (`mask_seek.py`,
`evidence_seek.py`), whose measured figures this module reproduces.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

RES_M, MARGIN_M = 0.25, 16.0  # grid cell; the grid spans the start ± MARGIN_M
PRIOR = 0.1  # a block's surface shows the target
STEP_CLIP = (-1.0, 2.0)  # log-odds per cell and frame
CLAMP = (-6.0, 40.0)
NEG_MAX_M = 3.5  # a block without the target refutes its surface only this near
REFUTE_M, REFUTE = 1.0, -8.0  # on a refuted approach: cells this near, set to at most this
CAMERA_H, CEILING_H, DEPTH_MAX = 1.0, 2.5, 5.0  # m: the floor / ceiling planes, the depth clip
SURE_P, NEAR_M = 0.95, 2.0  # "sure": visible > SURE_P with a target block this near
SECTOR_TOL_M = 1.0  # a surface the detector sees lies this far from the object's centre


def logit(p: float) -> float:
    return math.log(p / (1 - p))


def block_geometry(h: int, w: int, fov_deg: float, grid: int) -> tuple[np.ndarray, np.ndarray]:
    """Per block column the bearing tangent of its centre (grid,), per block row the floor or
    ceiling plane's depth at its centre (grid,): a block nearer than that shows an obstacle."""
    block = h // grid
    f = (w / 2) / math.tan(math.radians(fov_deg) / 2)
    centre = (np.arange(grid) + 0.5) * block
    u = (w / 2 - centre) / f
    dv = centre - h / 2
    with np.errstate(divide="ignore"):
        plane = np.where(dv > 0, CAMERA_H * f / dv, (CEILING_H - CAMERA_H) * f / -dv)
    return u, np.minimum(plane, DEPTH_MAX)


def block_depth(depth: np.ndarray, grid: int) -> np.ndarray:
    """depth (h, w) -> the median depth of each block (grid, grid)."""
    h, w = depth.shape
    b = h // grid
    blocks = depth.reshape(grid, b, grid, w // grid).transpose(0, 2, 1, 3).reshape(grid, grid, -1)
    return np.median(blocks, -1)  # type: ignore[no-any-return]


class TargetEvidence:
    """The world grid of target log-odds of one episode."""

    def __init__(self, start_xy: np.ndarray, fov_deg: float, pos_weight: float) -> None:
        self.origin = np.asarray(start_xy, np.float64) - MARGIN_M
        n = int(2 * MARGIN_M / RES_M)
        self.L = np.zeros((n, n), np.float32)  # (n, n) log-odds, row = y, column = x
        self.vetoed = np.zeros((n, n), bool)  # refuted on approach: no positive evidence again
        self.fov_deg = fov_deg
        self.pos_weight = pos_weight
        self._centres: np.ndarray | None = None

    def centres(self) -> np.ndarray:
        """(n, n, 2) world xy of every cell's centre (computed once; do not write to it)."""
        if self._centres is None:
            n = self.L.shape[0]
            rr, cc = np.mgrid[0:n, 0:n]
            self._centres = self.origin + (np.stack([cc, rr], -1) + 0.5) * RES_M
        return self._centres

    def restrict_to_direction(self, start_pose: np.ndarray, direction: str) -> int:
        """The instruction states the target's direction class from the start pose
        (`sparkd.sim.instructions.stated_direction`, true to the object's centre): a cell
        farther than SECTOR_TOL_M (a surface's offset from the centre) from that sector's cone
        gets no positive evidence in the episode. Returns the number of cells barred."""
        from sparkd.sim.instructions import outside_sector, wrap_angle

        x, y, yaw = (float(v) for v in start_pose[:3])
        c = self.centres()
        dist = np.hypot(c[..., 0] - x, c[..., 1] - y)
        bear = np.arctan2(c[..., 1] - y, c[..., 0] - x) - yaw
        out = np.frompyfunc(lambda b: outside_sector(wrap_angle(b), direction), 1, 1)(bear)
        off = dist * np.sin(np.minimum(out.astype(np.float64), math.pi / 2))  # m to the cone
        barred = off > SECTOR_TOL_M
        self.L[barred] = np.minimum(self.L[barred], 0.0)
        self.vetoed |= barred
        return int(barred.sum())

    def cell(self, xy: np.ndarray) -> tuple[int, int] | None:
        c = np.floor((np.asarray(xy) - self.origin) / RES_M).astype(int)
        n = self.L.shape[0]
        return (int(c[1]), int(c[0])) if 0 <= c[0] < n and 0 <= c[1] < n else None

    def _add(self, rc: tuple[int, int], v: float) -> None:
        r, c = rc
        n = self.L.shape[0]
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                rr, cc = r + dr, c + dc
                if 0 <= rr < n and 0 <= cc < n and not (v > 0 and self.vetoed[rr, cc]):
                    w = 1.0 if dr == dc == 0 else 0.5
                    self.L[rr, cc] = np.clip(self.L[rr, cc] + w * v, *CLAMP)

    def update(
        self, pose: np.ndarray, depth: np.ndarray, visible: float, blocks: np.ndarray
    ) -> bool:
        """Fold one frame in: depth (h, w) m, `visible` and `blocks` (grid, grid) of a
        `Detection`. True when the frame makes the detector sure the target is near (visible >
        SURE_P and its nearest block within NEAR_M): the evidence a stop needs."""
        grid = blocks.shape[0]
        h, w = depth.shape
        bd = block_depth(depth, grid)
        u, plane = block_geometry(h, w, self.fov_deg, grid)
        obstacle = (bd < 0.92 * plane[:, None]) & (bd < DEPTH_MAX - 0.05)
        odds = np.clip(blocks, 1e-3, 1 - 1e-3)
        delta = np.log(odds / (1 - odds)) - math.log(self.pos_weight) - logit(PRIOR)
        keep = (delta > 0) | (obstacle & (bd <= NEG_MAX_M))
        fwd = np.minimum(bd, DEPTH_MAX)
        cs, sn = math.cos(pose[2]), math.sin(pose[2])
        per_cell: dict[tuple[int, int], float] = {}
        for r, c in zip(*np.nonzero(keep), strict=True):
            x = pose[0] + cs * fwd[r, c] - sn * fwd[r, c] * u[c]
            y = pose[1] + sn * fwd[r, c] + cs * fwd[r, c] * u[c]
            rc = self.cell(np.array([x, y]))
            if rc is None:
                continue
            dl = float(np.clip(delta[r, c], *STEP_CLIP))
            old = per_cell.get(rc)
            if old is None:
                per_cell[rc] = dl
            elif dl > 0:  # the strongest positive wins
                per_cell[rc] = max(old, dl)
            elif old < 0:  # no positive here: the weakest negative
                per_cell[rc] = min(old, dl)
        for rc, dl in per_cell.items():
            self._add(rc, dl)
        target = blocks > 0.5
        return visible > SURE_P and bool(target.any()) and float(bd[target].min()) <= NEAR_M

    def best(self, skip: list[np.ndarray] | None = None) -> tuple[np.ndarray, float]:
        """The cell of most evidence over its 3×3 neighbourhood (a saturated plateau has no single
        maximum): its centre (world xy) and its own log-odds. `skip`: world points whose cells
        within REFUTE_M are passed over (their evidence is kept)."""
        score = ndimage.uniform_filter(self.L, 3, mode="constant")
        if skip:
            centres = self.centres()
            for xy in skip:
                score[np.hypot(*(centres - xy).transpose(2, 0, 1)) <= REFUTE_M] = -np.inf
        i = int(np.argmax(score))
        r, c = np.unravel_index(i, self.L.shape)
        return self.origin + (np.array([c, r]) + 0.5) * RES_M, float(self.L.flat[i])

    def at(self, xy: np.ndarray) -> float:
        rc = self.cell(xy)
        return -math.inf if rc is None else float(self.L[rc])

    def refute(self, xy: np.ndarray) -> None:
        """The target is not at `xy` (the robot came near and was not sure): for the episode."""
        near = np.hypot(*(self.centres() - xy).transpose(2, 0, 1)) <= REFUTE_M
        self.L[near] = np.minimum(self.L[near], REFUTE)
        self.vetoed |= near
