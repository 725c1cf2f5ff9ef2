"""Egocentric RGB-D by vectorised 2.5D ray casting.

One ray per image column is intersected analytically with every front-facing box edge (walls,
furniture) and every pedestrian cylinder, all columns x all segments at once in numpy. Each hit is
a vertical band [zmin, zmax] at a perpendicular (z-buffer) depth; a column is painted far to near:
floor and ceiling, then the nearest wall (walls reach the ceiling, so nothing behind one shows),
then the `LAYERS` nearest lower surfaces in front of it (furniture, pedestrians), so a wall or a
person shows above a desk. Depth is the perpendicular distance of the visible surface, the floor
plane or the ceiling plane, clipped to [depth_min, depth_max].
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from sparkd.sim.config import SimSettings

if TYPE_CHECKING:
    from sparkd.sim.scenes import Scene

LAYERS = 3  # furniture / pedestrian surfaces drawn in front of the wall, per column
FLOOR_RGB = np.array([150, 138, 120], dtype=np.float32)
CEILING_RGB = np.array([228, 228, 232], dtype=np.float32)
SKIN_RGB = np.array([224, 172, 140], dtype=np.float32)
PED_CLOTHES = np.array(
    [[60, 60, 120], [150, 40, 60], [40, 110, 90], [90, 70, 50], [70, 70, 70], [180, 120, 40]],
    dtype=np.float32,
)
HEAD_FRACTION = 0.15  # top of a pedestrian drawn in skin colour
# surface ids of `render_with_ids` besides scene object indices (>= 0)
WALL_ID, PEDESTRIAN_ID, BACKGROUND_ID = -1, -2, -3


class SceneRenderer:
    """Ray caster for one scene; edge arrays are built once. Not thread-safe (caches rays)."""

    def __init__(self, scene: Scene, settings: SimSettings | None = None) -> None:
        s = settings or SimSettings()
        self.cam_h = np.float32(s.camera_height)
        self.ceiling = np.float32(s.ceiling_height)
        self.depth_min, self.depth_max = s.depth_min, s.depth_max
        ox, oy = scene.origin
        rows = []  # (axis 0: x=const / 1: y=const, at, lo, hi, normal sign, zmin, zmax, r, g, b, wall)
        objs = []  # per edge: the scene object index of its box, or WALL_ID
        for b in scene.boxes:
            wall = float(b.obj < 0 and b.zmax >= s.ceiling_height - 1e-6)
            x0, x1, y0, y1 = b.xmin + ox, b.xmax + ox, b.ymin + oy, b.ymax + oy
            for axis, at, lo, hi, n in (
                (0, x0, y0, y1, -1),
                (0, x1, y0, y1, 1),
                (1, y0, x0, x1, -1),
                (1, y1, x0, x1, 1),
            ):
                rows.append((axis, at, lo, hi, n, b.zmin, b.zmax, *b.rgb, wall))
                objs.append(b.obj if b.obj >= 0 else WALL_ID)
        e = np.array(rows, dtype=np.float32).reshape(-1, 11)
        self._axis = e[:, 0].astype(bool)  # True: y = const edge
        self._at, self._lo, self._hi, self._n = e[:, 1], e[:, 2], e[:, 3], e[:, 4]
        self._zmin, self._zmax = e[:, 5], e[:, 6]
        self._rgb = e[:, 7:10]
        self._wall = e[:, 10].astype(bool)
        self._obj = np.array(objs, dtype=np.int16)
        self._face_shade = np.where(self._axis, 0.86, 1.0).astype(np.float32)
        self._rays: dict[tuple[int, int, float], tuple[np.ndarray, np.ndarray, float]] = {}

    def _ray_table(
        self, width: int, height: int, fov_deg: float
    ) -> tuple[np.ndarray, np.ndarray, float]:
        key = (width, height, float(fov_deg))
        if key not in self._rays:
            f = (width / 2) / np.tan(np.radians(fov_deg) / 2)
            u = ((width / 2 - (np.arange(width) + 0.5)) / f).astype(np.float32)  # > 0: left
            dv = ((np.arange(height) + 0.5) - height / 2).astype(np.float32)  # > 0: below horizon
            self._rays[key] = (u, dv, float(f))
        return self._rays[key]

    def render(
        self,
        pose: np.ndarray,
        peds_xy: np.ndarray | None,
        ped_radius: float,
        width: int,
        height: int,
        fov_deg: float = 90.0,
    ) -> tuple[np.ndarray, np.ndarray]:
        """rgb uint8 (h, w, 3), depth float32 (h, w) seen from pose (x, y, yaw)."""
        rgb, depth, _ = self._cast(pose, peds_xy, ped_radius, width, height, fov_deg, False)
        return rgb, depth

    def render_with_ids(
        self,
        pose: np.ndarray,
        peds_xy: np.ndarray | None,
        ped_radius: float,
        width: int,
        height: int,
        fov_deg: float = 90.0,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """`render` plus int16 (h, w) ids of the visible surface per pixel: the scene object index
        (>= 0, `scene.objects`), `WALL_ID`, `PEDESTRIAN_ID` or `BACKGROUND_ID` (floor, ceiling).
        The privileged ground truth of what the camera shows; the rgb and depth are identical."""
        rgb, depth, ids = self._cast(pose, peds_xy, ped_radius, width, height, fov_deg, True)
        assert ids is not None
        return rgb, depth, ids

    def _cast(
        self,
        pose: np.ndarray,
        peds_xy: np.ndarray | None,
        ped_radius: float,
        width: int,
        height: int,
        fov_deg: float,
        want_ids: bool,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        u, dv, f = self._ray_table(width, height, fov_deg)
        x, y, yaw = (float(v) for v in pose)
        c, s = np.float32(np.cos(yaw)), np.float32(np.sin(yaw))
        dx = (c - u * s)[:, None]  # (W, 1) ray direction, forward component 1
        dy = (s + u * c)[:, None]
        # --- box edges: (W, S)
        with np.errstate(divide="ignore", invalid="ignore"):
            dn = np.where(self._axis, dy, dx)  # component along the edge normal
            da = np.where(self._axis, dx, dy)  # component along the edge
            o_n = np.where(self._axis, np.float32(y), np.float32(x))
            o_a = np.where(self._axis, np.float32(x), np.float32(y))
            t = (self._at - o_n) / dn
            along = o_a + t * da
            ok = (t > 1e-4) & (along >= self._lo) & (along <= self._hi) & (self._n * dn < 0)
        t = np.where(ok, t, np.inf).astype(np.float32)
        norm = np.sqrt(dx * dx + dy * dy)
        shade = self._face_shade * (0.7 + 0.3 * np.abs(dn) / norm)  # (W, S)
        rgb = np.broadcast_to(self._rgb, (width, *self._rgb.shape))
        zmin = np.broadcast_to(self._zmin, t.shape)
        zmax = np.broadcast_to(self._zmax, t.shape)
        split = np.full(t.shape, np.inf, dtype=np.float32)
        # --- pedestrians: (W, P)
        peds = (
            np.zeros((0, 2), np.float32)
            if peds_xy is None
            else np.asarray(peds_xy, np.float32).reshape(-1, 2)
        )
        if len(peds):
            ocx, ocy = np.float32(x) - peds[:, 0], np.float32(y) - peds[:, 1]  # (P,)
            a = dx * dx + dy * dy
            bh = dx * ocx + dy * ocy  # half of b
            cc = ocx * ocx + ocy * ocy - np.float32(ped_radius) ** 2
            disc = bh * bh - a * cc
            with np.errstate(invalid="ignore"):
                tp = (-bh - np.sqrt(disc)) / a
            tp = np.where((disc >= 0) & (tp > 1e-4), tp, np.inf).astype(np.float32)
            # hit points only where a ray hits (inf · 0 for an axis-aligned ray would be NaN)
            th = np.where(np.isfinite(tp), tp, np.float32(0.0))
            hx, hy = x + th * dx - peds[:, 0], y + th * dy - peds[:, 1]
            cosn = np.abs(hx * dx + hy * dy) / (np.float32(ped_radius) * norm)
            ps = np.where(np.isfinite(tp), 0.6 + 0.4 * cosn, 1.0).astype(np.float32)
            ph = np.float32(1.7)
            t = np.concatenate([t, tp], axis=1)
            shade = np.concatenate([shade, ps], axis=1)
            clothes = PED_CLOTHES[np.arange(len(peds)) % len(PED_CLOTHES)]
            rgb = np.concatenate([rgb, np.broadcast_to(clothes, (width, *clothes.shape))], axis=1)
            zmin = np.concatenate([zmin, np.zeros_like(tp)], axis=1)
            zmax = np.concatenate([zmax, np.full_like(tp, ph)], axis=1)
            split = np.concatenate([split, np.full_like(tp, ph * (1 - HEAD_FRACTION))], axis=1)
            wall = np.concatenate([self._wall, np.zeros(len(peds), bool)])
            obj = np.concatenate([self._obj, np.full(len(peds), PEDESTRIAN_ID, np.int16)])
        else:
            wall, obj = self._wall, self._obj
        cols = np.arange(width)
        # --- background: floor / ceiling planes
        with np.errstate(divide="ignore"):
            plane = np.where(dv > 0, self.cam_h * f / dv, (self.ceiling - self.cam_h) * f / -dv)
        img = np.where((dv > 0)[:, None, None], FLOOR_RGB, CEILING_RGB)
        img = np.broadcast_to(
            img * (0.8 + 0.2 * np.exp(-plane / 4.0))[:, None, None], (height, width, 3)
        ).copy()
        depth = np.broadcast_to(plane[:, None], (height, width)).astype(np.float32)
        ids = np.full((height, width), BACKGROUND_ID, np.int16) if want_ids else None
        # --- nearest wall, then up to LAYERS nearer low surfaces, painted far to near
        tw_all = np.where(wall, t, np.inf)
        iw = np.argmin(tw_all, axis=1)
        tw = tw_all[cols, iw]
        t_obj = np.where(~wall & (t < tw[:, None]), t, np.inf)
        k = min(LAYERS, t_obj.shape[1])
        near = (
            np.argpartition(t_obj, k - 1, axis=1)[:, :k]
            if t_obj.shape[1] > k
            else np.tile(np.arange(k), (width, 1))
        )
        order = np.argsort(-np.take_along_axis(t_obj, near, axis=1), axis=1)
        layers = [iw[:, None], np.take_along_axis(near, order, axis=1)]
        for idx in np.concatenate(layers, axis=1).T:  # (W,) surface index per column, far to near
            tk = t[cols, idx]
            vis = np.isfinite(tk)
            tz = np.where(vis, tk, 1.0)
            top = (self.cam_h - zmax[cols, idx]) * f / tz  # dv of the band's upper edge
            bot = (self.cam_h - zmin[cols, idx]) * f / tz
            mask = vis[None, :] & (dv[:, None] >= top[None, :]) & (dv[:, None] <= bot[None, :])
            col = rgb[cols, idx] * shade[cols, idx][:, None]  # (W, 3)
            sp = (self.cam_h - split[cols, idx]) * f / tz
            head = mask & (dv[:, None] < sp[None, :])
            img = np.where(mask[..., None], col[None], img)
            img = np.where(head[..., None], SKIN_RGB * shade[cols, idx][None, :, None], img)
            depth = np.where(mask, tk[None, :], depth)
            if ids is not None:
                ids = np.where(mask, obj[idx][None, :], ids)
        depth = np.clip(depth, self.depth_min, self.depth_max).astype(np.float32)
        return np.clip(img, 0, 255).astype(np.uint8), depth, ids


def render_rgbd(
    scene: Scene,
    pose: np.ndarray,
    peds_xy: np.ndarray | None,
    ped_radius: float,
    width: int,
    height: int,
    fov_deg: float = 90.0,
) -> tuple[np.ndarray, np.ndarray]:
    """rgb uint8 (h, w, 3) and depth float32 (h, w, metres) from pose (x, y, yaw) in `scene`."""
    return scene.renderer().render(pose, peds_xy, ped_radius, width, height, fov_deg)
