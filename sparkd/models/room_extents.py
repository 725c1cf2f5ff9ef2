"""Room extents: the robot's own map split into rooms, each read whole by the room recogniser.

The room recogniser (`sparkd.models.room_net`) names the kind of room a block of one frame shows
right 58 % of the time; summed over a whole room it names it far more often (docs/models.md,
session of 2026-12-24 16:52 UTC: 85 % of rooms from ten frames, with perfect extents). This
module finds the extents on the robot's own map, with nothing privileged:

* a passive `EgoMap` of the robot's depth with the wall-lines source, which maps wall-high cells
  and continues seen straight walls through the unseen (`EgoMap.wall_lines`);
* `segment`: the door gaps closed (a morphological closing along x and along y with a line
  `CLOSE_M` long: the simulator's doors are 1.0-1.4 m wide), the rooms are the 4-connected
  components of the seen-free cells off those walls, `MIN_ROOM_M2` or more (cell-weighted purity
  0.98 against the true rooms over 44 snapshots of used val episodes, 1.02 components per room);
* every frame's blocks are placed at their own depth (`block_points`) and summed per map cell;
  every `SEGMENT_S` the map is split again and each room sums the cells within `GROW_M` of it
  (so the furniture and walls that bound it count): its views and its share of each kind.

Only for a named kind the recogniser reads whole (`READ_KINDS`: with ten frames of a room, its
pooled argmax named rooms of that kind right at least 75 % of the time, over at least 10 rooms of
its calibration scenes; the reading corner, named right in 1 of 9, would be vetoed in its own
room): a room with at least `READ_VIEWS` block views (about ten frames of it) whose share of the named
kind is below `OTHER_P` reads as another kind (`other_kind`): the seek front-end refuses a target
estimate in it, and its frontiers cost `FRONTIER_M` more (`frontier_cost`).

Constants fixed on used val seeds before the first closed-loop run (docs/recipes/2026-12-24g
`room_extents.py` for the extents, `room_pool.py` for the shares: with ten frames of a room, the
named kind's share is >= 0.24 for 90 % of rooms of that kind and <= 0.13 for 90 % of pairs of a
room and another kind). `READ_KINDS` from the same diagnostic, per kind, after a used-val run
(1962) showed the reading corner's own room vetoed.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.room_evidence import block_points

CLOSE_M = 1.6  # door gaps up to this wide are closed
MIN_ROOM_M2 = 1.0  # smaller components are not rooms
GROW_M = 0.3  # a room's blocks: those on it or this near it
SEGMENT_S = 1.0  # the map is split again this often (clock seconds)
READ_VIEWS = 2500.0  # a room is read only with this many block views
OTHER_P = 0.13  # ... and reads as another kind under this share of the named one
LOOK_M = 0.8  # an estimate's room: the one with the most cells this near it
FRONTIER_M = 5.0  # a frontier in a room read as another kind costs this much more
# the named kinds the pooled reading is used for (right >= 75 % of >= 10 calibration rooms)
READ_KINDS = ("bedroom", "hallway", "kitchen", "lobby", "lounge", "office area")


def segment(m: EgoMap, close_m: float = CLOSE_M) -> np.ndarray:
    """(H, W) int: the room component of each seen-free cell of `m` (0: none), with `m`'s
    wall-high cells and wall lines as walls and door gaps up to `close_m` closed."""
    walls = (m._tall > m.cfg.occupied) | m.wall_lines
    k = max(2, round(close_m / m.cfg.resolution))
    closed = walls.copy()
    for shape in ((1, k), (k, 1)):
        closed |= ndimage.binary_closing(walls, structure=np.ones(shape, bool))
    space = m.known & ~m.occupancy & ~closed
    lab, cnt = ndimage.label(space)
    sizes = ndimage.sum(space, lab, np.arange(1, cnt + 1))
    small = np.isin(lab, np.nonzero(sizes < MIN_ROOM_M2 / m.cfg.resolution**2)[0] + 1)
    lab[small] = 0
    return lab  # type: ignore[no-any-return]


class RoomExtents:
    """One episode's rooms of the own map and their pooled kinds, for one named kind."""

    def __init__(self, start_xy: np.ndarray, fov_deg: float, kinds: int, named: int) -> None:
        if not 0 <= named < kinds:
            raise ValueError(f"named room index {named} is not in 0..{kinds - 1}")
        cfg = EgoMapConfig(
            fov_deg=fov_deg,
            margin_m=16.0,
            layout_source="wall_lines",
            layout_block_p=0.5,
            layout_cost=10.0,
        )
        self.map = EgoMap(cfg)
        xy = np.asarray(start_xy, np.float64)
        self.map.reset(xy, xy)
        self.fov_deg = fov_deg
        self.named = named
        h, w = self.map._kept.shape
        self.S = np.zeros((h, w, kinds), np.float32)  # summed block probabilities per cell
        self.lab: np.ndarray = np.zeros((h, w), np.int64)  # rooms (0: none)
        self.grown: np.ndarray = self.lab  # rooms grown by GROW_M, for the blocks and the frontiers
        self.views: np.ndarray = np.zeros(1)  # (rooms + 1,) block views per room
        self.share: np.ndarray = np.zeros(1)  # (rooms + 1,) the named kind's share per room
        self.last_split = -math.inf
        self.splits = 0

    def update(self, pose: np.ndarray, depth: np.ndarray, probs: np.ndarray, t: float) -> None:
        """Fold one frame in: pose (x, y, yaw), depth (h, w) m, probs (g, g, K) per block, at
        clock time `t`; the rooms are split again when `SEGMENT_S` has passed."""
        self.map.update(depth, pose, t)
        x, y, ok = block_points(pose, depth, self.fov_deg, probs.shape[0])
        r, c, on = self.map._cells(np.stack([x[ok], y[ok]], 1))
        np.add.at(self.S, (r[on], c[on]), probs[ok][on])
        if t >= self.last_split + SEGMENT_S - 1e-6:
            self.last_split = t
            self.split()

    def split(self) -> None:
        """Split the map into rooms now and pool each room's blocks."""
        self.splits += 1
        lab = segment(self.map)
        k = max(1, round(GROW_M / self.map.cfg.resolution))
        grown = ndimage.grey_dilation(lab, size=(2 * k + 1, 2 * k + 1))
        self.lab, self.grown = lab, np.where(lab > 0, lab, grown)
        n = int(lab.max()) + 1
        flat = self.grown.ravel()
        tot = np.bincount(flat, weights=self.S.sum(-1).ravel(), minlength=n)
        named = np.bincount(flat, weights=self.S[..., self.named].ravel(), minlength=n)
        self.views = tot
        self.share = np.where(tot > 0, named / np.maximum(tot, 1e-9), 0.0)

    def room_at(self, xy: np.ndarray, radius_m: float = 0.0) -> int:
        """The room at world `xy` (grown by GROW_M); with `radius_m`, the room with the most
        cells within that square of `xy`; 0: none."""
        r, c, ok = self.map._cells(np.asarray(xy, np.float64)[None])
        if not ok[0]:
            return 0
        if radius_m <= 0.0:
            return int(self.grown[r[0], c[0]])
        k = math.ceil(radius_m / self.map.cfg.resolution)
        win = self.grown[max(r[0] - k, 0) : r[0] + k + 1, max(c[0] - k, 0) : c[0] + k + 1]
        counts = np.bincount(win.ravel())
        counts[0] = 0
        return int(counts.argmax()) if counts.any() else 0

    def reads_other(self, room: int) -> bool:
        """Does room `room` read as another kind than the named one?"""
        return bool(room > 0 and self.views[room] >= READ_VIEWS and self.share[room] < OTHER_P)

    def other_kind(self, xy: np.ndarray) -> bool:
        """Does the room a target estimate at `xy` lies in read as another kind?"""
        return self.reads_other(self.room_at(xy, LOOK_M))

    def frontier_cost(self, xy: np.ndarray) -> float:
        """Metres added to a frontier at `xy`: FRONTIER_M in a room read as another kind."""
        return FRONTIER_M if self.reads_other(self.room_at(xy)) else 0.0


__all__ = [
    "CLOSE_M",
    "FRONTIER_M",
    "GROW_M",
    "LOOK_M",
    "MIN_ROOM_M2",
    "OTHER_P",
    "READ_KINDS",
    "READ_VIEWS",
    "SEGMENT_S",
    "RoomExtents",
    "segment",
]
