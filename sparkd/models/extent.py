"""An object's size from the robot's own depth: does what the detector found have the named object's size?

The seek front-end's wrong stops are mostly at look-alikes: an object of the target's colour and
another name that the detector takes for the target (a green plant for the green couch, a white
counter for the white desk; docs/models-journal.md, 2026-12-21). Their sizes differ where their looks do
not: a plant stands 1.3 m, a couch 0.85 m, a counter 0.9 m, a desk 0.75 m, a cabinet 1.1 m.

`measure` reads one frame: the pixels of the detector's target blocks and, in the same image
columns, every pixel at about their depth, back-projected with the camera's height and field of
view (the 64×64 frame's 90° gives ~6 cm per pixel at 2 m). The object's top is a high percentile
of the columns' tops: in each column of the target's blocks, from the target's nearest pixel
(on its face) up while the depth stays the same — a vertical surface has one perpendicular depth
down a column — so neither a top surface seen from above, nor the wall behind, nor the ceiling
counts, and a face that reaches the ceiling is a wall's. A top cut by the image's upper edge is
flagged: it is then only a lower bound.

`SizePrior` holds, per object name, the range of tops (and the smallest footprint side) of the
train split's scenes (`SizePrior.count`, shipped as `sparkd/assets/size_prior.json`), and
`check` says whether a few frames' measurements fit a name: their median top within `TOP_TOL_M`
of the name's range. Thin wall-mounted things (a tv, a whiteboard, a door) cannot be told from
the wall behind them and are never judged. The visible width is not judged: occlusion, a view
from the side and the detector's 4-pixel blocks make it wrong too often (val views,
docs/models-journal.md 2026-12-22).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sparkd.models.checkpoint import ASSETS

ASSET = "size_prior.json"
DEPTH_MAX_M = 5.0
NEAR_M, FAR_M = 0.3, 0.3  # a column's face this much nearer / farther than the target's median
FACE_M = 0.05  # a vertical face: the same depth up a column (perpendicular depth)
WALL_GAP_M = 0.2  # a face that reaches this near the ceiling is a wall's
FLOOR_M = 0.08  # pixels lower than this are floor
TOP_PCT = 50.0  # the object's top: this percentile of its columns' tops
TOP_TOL_M = 0.1
THIN_M = 0.2  # a name whose smallest footprint side is below this is not judged (wall-mounted)
MIN_FRAMES = 3  # measurements a judgement needs


@dataclass(frozen=True)
class Extent:
    top_m: float  # height of the object's top above the floor
    depth_m: float  # the measured faces' median depth (robot frame: forward)
    lateral_m: float  # their median lateral offset (robot frame: left +)
    cut_top: bool  # the object reaches the image's upper edge: top_m is a lower bound


def measure(
    depth: np.ndarray,
    blocks: np.ndarray,
    fov_deg: float = 90.0,
    camera_h_m: float = 1.0,
    threshold: float = 0.5,
    ceiling_m: float = 2.5,
) -> Extent | None:
    """depth (h, w) m and the detector's (g, g) block probabilities -> the target's `Extent`, or
    None when no block is the target's or its depth is clipped (too far to measure)."""
    h, w = depth.shape
    g = blocks.shape[0]
    target = blocks > threshold
    if not target.any():
        return None
    mask = np.kron(target, np.ones((h // g, w // g), bool))
    d_obj = float(np.median(depth[mask]))
    if d_obj >= DEPTH_MAX_M - 0.1:
        return None
    f = (w / 2) / math.tan(math.radians(fov_deg) / 2)
    rows = (np.arange(h) + 0.5 - h / 2)[:, None]
    height = camera_h_m - rows * depth / f  # (h, w) each pixel's height above the floor
    lateral = (w / 2 - (np.arange(w) + 0.5))[None, :] * depth / f  # (h, w) metres, left +
    tops: list[float] = []
    faces: list[tuple[float, float]] = []  # (depth, lateral) per measured column
    cut_top = False
    for c in np.nonzero(mask.any(axis=0))[0]:
        col = depth[:, c]
        solid = (height[:, c] > FLOOR_M) & (height[:, c] < ceiling_m - WALL_GAP_M)
        r_in = np.nonzero(mask[:, c] & solid & (col < DEPTH_MAX_M - 0.05))[0]
        if not len(r_in):
            continue
        r = int(r_in[np.argmin(col[r_in])])  # the target's nearest pixel off the floor: its face
        d0 = float(col[r])
        if abs(d0 - d_obj) > NEAR_M + FAR_M:
            continue  # something in front of the target, not the target
        while r > 0 and abs(float(col[r - 1]) - d0) <= FACE_M:
            r -= 1  # up the vertical face (a vertical surface has one depth per column)
        if height[r, c] <= FLOOR_M or height[r, c] >= ceiling_m - WALL_GAP_M:
            continue  # the floor, or a wall beside the target: a face up to the ceiling
        tops.append(float(height[r, c]) + 0.5 * d0 / f)  # the face's upper edge
        faces.append((d0, float(lateral[r, c])))
        cut_top |= r == 0
    if len(tops) < 2:
        return None
    d_face, x_face = np.median(np.asarray(faces), axis=0)
    return Extent(
        top_m=float(np.percentile(tops, TOP_PCT)),
        depth_m=float(d_face),
        lateral_m=float(x_face),
        cut_top=cut_top,
    )


@dataclass(frozen=True)
class SizePrior:
    tops: dict[str, tuple[float, float]]  # name -> (lowest, highest) top, m
    sides: dict[str, float]  # name -> smallest footprint side, m (thin: wall-mounted)
    scenes: int

    @classmethod
    def count(
        cls,
        split: str = "train",
        episodes: int = 600,
        progress: Callable[[int], None] | None = None,
    ) -> SizePrior:
        """Count the distinct scenes of the first `episodes` VLN episodes of `split` (train only)."""
        from sparkd.models.rooms import train_scenes

        if split != "train":
            raise ValueError(f"the size prior is counted on the train split only, not {split!r}")
        objects: list[tuple[str, float, float, float]] = []
        n = 0
        for scene in train_scenes(episodes, progress):  # one at a time: scenes are large
            n += 1
            objects += [(o.name, o.height, *map(float, o.size)) for o in scene.objects]
        return cls.from_objects(objects, n)

    @classmethod
    def from_objects(
        cls, objects: Iterable[tuple[str, float, float, float]], scenes: int
    ) -> SizePrior:
        """(name, height, size x, size y) per object -> the prior."""
        tops: dict[str, list[float]] = {}
        small: dict[str, list[float]] = {}
        for name, top, sx, sy in objects:
            tops.setdefault(name, []).append(top)
            small.setdefault(name, []).append(min(sx, sy))
        return cls(
            tops={k: (min(v), max(v)) for k, v in sorted(tops.items())},
            sides={k: min(small[k]) for k in sorted(tops)},
            scenes=scenes,
        )

    def judged(self, name: str) -> bool:
        return name in self.tops and self.sides[name] >= THIN_M

    def check(self, name: str, extents: Sequence[Extent]) -> bool | None:
        """Do `extents` (frames of one object) fit `name`? None: too few frames to say, or a
        name that is not judged."""
        if not self.judged(name) or len(extents) < MIN_FRAMES:
            return None
        lo, hi = self.tops[name]
        tops = [e.top_m for e in extents if not e.cut_top]
        if len(tops) >= MIN_FRAMES:
            top = float(np.median(tops))
            return lo - TOP_TOL_M <= top <= hi + TOP_TOL_M
        # the top is cut in most frames: it is at least as high as the highest measured
        return max(e.top_m for e in extents) <= hi + TOP_TOL_M

    def to_json(self) -> dict[str, object]:
        return {
            "scenes": self.scenes,
            "tops": {k: list(v) for k, v in self.tops.items()},
            "sides": dict(self.sides),
        }

    def save(self, path: str | Path | None = None) -> Path:
        out = Path(path) if path is not None else ASSETS / ASSET
        out.write_text(json.dumps(self.to_json(), indent=1) + "\n")
        return out

    @classmethod
    def load(cls, path: str | Path | None = None) -> SizePrior:
        src = Path(path) if path is not None else ASSETS / ASSET
        raw = json.loads(src.read_text())
        return cls(
            tops={k: (float(v[0]), float(v[1])) for k, v in raw["tops"].items()},
            sides={k: float(v) for k, v in raw["sides"].items()},
            scenes=int(raw["scenes"]),
        )
