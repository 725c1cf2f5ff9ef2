"""Static scenes: a seeded layout turned into an occupancy grid, ESDF, geodesics and polygons.

`make_scene(kind, seed)` is deterministic: the same (kind, seed) gives bit-identical arrays. A
`Scene` carries the layout's semantics (named coloured objects, labelled rooms, doors), the
occupancy grid (True = blocked) at `resolution`, the signed ESDF, the robot-radius-inflated
traversable space restricted to its largest connected component, and per-goal geodesic fields
(cached on the instance). `obstacles` are the blocking boxes as counter-clockwise polygons for
RVO2's `addObstacle`.
"""

from __future__ import annotations

import zlib
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from sparkd.sim.config import SCENE_KINDS, SimSettings
from sparkd.sim.geodesic import descend_path, geodesic_field
from sparkd.sim.grid import bilinear, largest_component, rasterize_boxes, signed_esdf
from sparkd.sim.layouts import Box, Door, Room, make_layout

if TYPE_CHECKING:
    from sparkd.sim.render import SceneRenderer

_GEODESIC_CACHE = 64


@dataclass(frozen=True)
class SceneObject:
    """A named object: `color` is a word ("green"), `rgb` its rendered colour."""

    name: str
    color: str
    room: str
    center: np.ndarray  # (2,)
    size: np.ndarray  # (2,) extent along x, y
    height: float
    rgb: tuple[int, int, int]

    @property
    def label(self) -> str:
        return f"{self.color} {self.name}"

    def distance_to(self, xy: np.ndarray) -> np.ndarray:
        """Distance (m) from points (..., 2) to this object's footprint (0 inside)."""
        d = np.abs(np.asarray(xy, dtype=np.float64) - self.center) - 0.5 * self.size
        return np.hypot(*np.maximum(d, 0.0).T).T


@dataclass(eq=False)
class Scene:
    kind: str
    seed: int
    resolution: float
    origin: np.ndarray  # (2,) world x, y of cell (0, 0)'s lower-left corner
    width_m: float
    height_m: float
    occupancy: np.ndarray  # bool (H, W), True = blocked
    esdf: np.ndarray  # float32 (H, W), m, signed
    traversable: np.ndarray  # bool (H, W): esdf > robot radius, largest component
    boxes: list[Box]
    objects: list[SceneObject]
    rooms: list[Room]
    doors: list[Door]
    robot_radius: float
    path_spacing: float
    _cache: dict[str, Any] = field(default_factory=dict, repr=False)

    # --- coordinates -------------------------------------------------------------------------
    @property
    def shape(self) -> tuple[int, int]:
        return self.occupancy.shape  # type: ignore[return-value]

    def world_to_cell(self, xy: np.ndarray) -> np.ndarray:
        """int (..., 2) [row, col] of world points (..., 2) (not clipped)."""
        c = np.floor((np.asarray(xy, dtype=np.float64) - self.origin) / self.resolution).astype(
            np.int64
        )
        return c[..., ::-1]

    def cell_to_world(self, rc: np.ndarray) -> np.ndarray:
        """float (..., 2) world x, y of the centres of cells [row, col] (..., 2)."""
        rc = np.asarray(rc, dtype=np.float64)
        return self.origin + (rc[..., ::-1] + 0.5) * self.resolution

    def esdf_at(self, xy: np.ndarray) -> np.ndarray:
        return bilinear(self.esdf, self.origin, self.resolution, xy)

    def is_traversable(self, xy: np.ndarray) -> np.ndarray:
        rc = self.world_to_cell(xy)
        h, w = self.shape
        ok = (rc[..., 0] >= 0) & (rc[..., 0] < h) & (rc[..., 1] >= 0) & (rc[..., 1] < w)
        rc = np.clip(rc, 0, [h - 1, w - 1])
        return ok & self.traversable[rc[..., 0], rc[..., 1]]

    def room_at(self, xy: np.ndarray) -> str | None:
        x, y = float(xy[0]), float(xy[1])
        for r in self.rooms:
            if r.contains(x, y):
                return r.label
        return None

    # --- areas and polygons ------------------------------------------------------------------
    @property
    def free_area_m2(self) -> float:
        """Walkable floor area (m²): free cells of the component the robot can reach."""
        if "free_area" not in self._cache:
            from scipy import ndimage

            free = ~self.occupancy
            labels, _ = ndimage.label(free, structure=np.ones((3, 3), dtype=bool))
            keep = np.unique(labels[self.traversable])
            keep = keep[keep > 0]
            area = np.isin(labels, keep).sum() * self.resolution**2
            self._cache["free_area"] = float(area)
        return float(self._cache["free_area"])

    @property
    def obstacles(self) -> list[np.ndarray]:
        """Counter-clockwise (4, 2) polygons, one per blocking box (RVO2 obstacles)."""
        return [
            np.array([[b.xmin, b.ymin], [b.xmax, b.ymin], [b.xmax, b.ymax], [b.xmin, b.ymax]])
            + self.origin
            for b in self.boxes
            if b.blocking
        ]

    # --- geodesics ---------------------------------------------------------------------------
    def geodesic_to(self, goal_xy: np.ndarray) -> np.ndarray:
        """float32 (H, W) geodesic distance (m) to the goal; inf where unreachable. Cached."""
        goal = np.asarray(goal_xy, dtype=np.float64)
        key = f"{goal[0]:.3f},{goal[1]:.3f}"
        cache: OrderedDict[str, np.ndarray] = self._cache.setdefault("geo", OrderedDict())
        if key in cache:
            cache.move_to_end(key)
            return cache[key]
        f = geodesic_field(self.traversable, self.origin, self.resolution, goal)
        f.setflags(write=False)
        cache[key] = f
        if len(cache) > _GEODESIC_CACHE:
            cache.popitem(last=False)
        return f

    def geodesic_distance(self, start_xy: np.ndarray, goal_xy: np.ndarray) -> float:
        return float(
            bilinear(self.geodesic_to(goal_xy), self.origin, self.resolution, np.asarray(start_xy))
        )

    def shortest_path(self, start_xy: np.ndarray, goal_xy: np.ndarray) -> np.ndarray:
        """(P, 2) geodesic shortest path, resampled every `path_spacing` m (ends included)."""
        f = self.geodesic_to(goal_xy)
        return descend_path(
            f, self.traversable, self.origin, self.resolution, start_xy, goal_xy, self.path_spacing
        )

    def walker_path(
        self, start_xy: np.ndarray, goal_xy: np.ndarray, clearance: float = 0.35
    ) -> np.ndarray:
        """(P, 2) shortest path for a pedestrian, planned on a 2x coarser grid (fast, ~10 cm)."""
        key = f"walker:{clearance:.3f}"
        if key not in self._cache:
            from sparkd.sim.grid import largest_component

            h, w = (self.shape[0] // 2) * 2, (self.shape[1] // 2) * 2
            ok = (self.esdf[:h, :w] > clearance).reshape(h // 2, 2, w // 2, 2).all(axis=(1, 3))
            self._cache[key] = (largest_component(ok), OrderedDict())
        free, fields = self._cache[key]
        goal = np.asarray(goal_xy, dtype=np.float64)
        gkey = f"{goal[0]:.3f},{goal[1]:.3f}"
        if gkey not in fields:
            fields[gkey] = geodesic_field(free, self.origin, 2 * self.resolution, goal)
            if len(fields) > _GEODESIC_CACHE:
                fields.popitem(last=False)
        return descend_path(
            fields[gkey], free, self.origin, 2 * self.resolution, start_xy, goal, self.path_spacing
        )

    # --- rendering ---------------------------------------------------------------------------
    def renderer(self) -> SceneRenderer:
        """The scene's ray caster (segment arrays built once, then cached)."""
        if "renderer" not in self._cache:
            from sparkd.sim.render import SceneRenderer

            self._cache["renderer"] = SceneRenderer(self)
        return self._cache["renderer"]  # type: ignore[no-any-return]

    def digest(self) -> int:
        """CRC of the grids, for determinism checks."""
        return zlib.crc32(np.packbits(self.occupancy).tobytes() + self.esdf.tobytes())


def make_scene(kind: str, seed: int, settings: SimSettings | None = None) -> Scene:
    """Generate scene `kind` (one of SCENE_KINDS) from `seed`; deterministic."""
    if kind not in SCENE_KINDS:
        raise ValueError(f"unknown scene kind {kind!r}; expected one of {SCENE_KINDS}")
    s = settings or SimSettings()
    rng = np.random.default_rng([zlib.crc32(kind.encode()), int(seed)])
    lay = make_layout(kind, rng)
    res = s.resolution
    shape = (round(lay.height / res), round(lay.width / res))
    occ = rasterize_boxes(
        shape, res, [(b.xmin, b.ymin, b.xmax, b.ymax) for b in lay.boxes if b.blocking]
    )
    esdf = signed_esdf(occ, res)
    trav = largest_component(esdf > s.robot_radius)
    objects = [
        SceneObject(
            o.name,
            o.color,
            o.room,
            np.array(o.center, dtype=np.float64),
            np.array(o.size, dtype=np.float64),
            o.height,
            next(b.rgb for b in lay.boxes if b.obj == i) if o.name != "door" else (120, 80, 40),
        )
        for i, o in enumerate(lay.objects)
    ]
    for a in (occ, esdf, trav):
        a.setflags(write=False)
    return Scene(
        kind=kind,
        seed=int(seed),
        resolution=res,
        origin=np.zeros(2),
        width_m=lay.width,
        height_m=lay.height,
        occupancy=occ,
        esdf=esdf,
        traversable=trav,
        boxes=lay.boxes,
        objects=objects,
        rooms=lay.rooms,
        doors=lay.doors,
        robot_radius=s.robot_radius,
        path_spacing=s.path_spacing_m,
    )
