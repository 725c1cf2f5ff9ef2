"""The 2.5D ray caster: metric depth, occlusion by pedestrians, object colours, image sizes."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from sparkd.sim.furniture import PALETTE
from sparkd.sim.layouts import WALL_RGB, Box
from sparkd.sim.render import render_rgbd
from sparkd.sim.scenes import Scene, make_scene

W = H = 64


def _scene(boxes: list[Box]) -> Scene:
    base = make_scene("hall", 0)
    return dataclasses.replace(base, boxes=boxes, _cache={})


WALL = Box(3.0, -6.0, 3.2, 6.0, 0.0, 2.5, WALL_RGB)


def _f(width: int = W, fov_deg: float = 90.0) -> float:
    return (width / 2) / math.tan(math.radians(fov_deg) / 2)


def test_depth_to_wall_centre_and_off_centre_columns() -> None:
    s = _scene([WALL])
    horizon = H // 2 - 1  # just above the horizon: the wall, not the floor
    _, d = render_rgbd(s, np.array([0.0, 0.0, 0.0]), None, 0.3, W, H)
    # facing the wall squarely: every column has perpendicular depth 3.0
    assert abs(d[horizon, W // 2] - 3.0) < 0.02
    assert np.all(np.abs(d[horizon] - 3.0) < 0.02)
    # turned by 0.3 rad: the z-depth of column j is 3 / (cos(yaw) - u_j sin(yaw))
    yaw = 0.3
    _, d = render_rgbd(s, np.array([0.0, 0.0, yaw]), None, 0.3, W, H)
    for j in (5, W // 2, 50):
        u = (W / 2 - (j + 0.5)) / _f()
        expect = 3.0 / (math.cos(yaw) - u * math.sin(yaw))
        assert abs(d[horizon, j] - expect) < 0.02, (j, d[horizon, j], expect)


def test_floor_depth_and_clipping() -> None:
    s = _scene([Box(7.0, -20.0, 7.2, 20.0, 0.0, 2.5, WALL_RGB)])
    _, d = render_rgbd(s, np.array([0.0, 0.0, 0.0]), None, 0.3, W, H)
    dv = (H - 1 + 0.5) - H / 2
    assert abs(d[H - 1, W // 2] - min(1.0 * _f() / dv, 5.0)) < 0.02  # camera height 1.0 m
    assert d.max() == np.float32(5.0) and d.min() >= np.float32(0.1)
    assert abs(d[H // 2 - 1, W // 2] - 5.0) < 1e-6  # wall at 7 m reads "far"


def test_pedestrian_occludes_wall() -> None:
    s = _scene([WALL])
    rgb0, d0 = render_rgbd(s, np.array([0.0, 0.0, 0.0]), None, 0.3, W, H)
    rgb, d = render_rgbd(s, np.array([0.0, 0.0, 0.0]), np.array([[1.5, 0.0]]), 0.3, W, H)
    r = H // 2 - 1
    assert abs(d[r, W // 2] - 1.2) < 0.02  # front of the cylinder
    assert not np.array_equal(rgb[r, W // 2], rgb0[r, W // 2])
    # the person is 1.7 m tall: the wall shows above the head, at its own depth
    top = 2  # row 2 looks up well above 1.7 m at 1.2 m but hits the 2.5 m wall at 3 m
    assert abs(d[top, W // 2] - d0[top, W // 2]) < 1e-5
    # columns far to the side still see the wall
    assert abs(d[r, 2] - d0[r, 2]) < 1e-5


def test_object_colour_and_wall_behind_low_object() -> None:
    red = PALETTE["red"]
    desk = Box(1.5, -0.5, 2.1, 0.5, 0.0, 0.75, red, obj=0)
    s = _scene([WALL, desk])
    rgb, d = render_rgbd(s, np.array([0.0, 0.0, 0.0]), None, 0.3, W, H)
    c = W // 2
    # below camera height, between the desk top and the floor: the desk's front face
    f = _f()
    row = int(H / 2 + (1.0 - 0.4) * f / 1.5)  # height 0.4 m at 1.5 m
    px = rgb[row, c].astype(int)
    assert px[0] > 120 and px[1] < 60 and px[2] < 60, px
    assert abs(d[row, c] - 1.5) < 0.02
    # at the horizon (1.0 m, above the 0.75 m desk) the wall behind is visible
    assert abs(d[H // 2 - 1, c] - 3.0) < 0.02
    grey = rgb[H // 2 - 1, c].astype(int)
    assert abs(grey[0] - grey[1]) < 15 and grey[0] > 120


def test_real_scene_sizes_and_named_object_colours() -> None:
    s = make_scene("office", 3)
    cells = np.argwhere(s.traversable & (s.esdf > 0.6))
    seen = set()
    for k in range(0, len(cells), max(len(cells) // 12, 1)):
        xy = s.cell_to_world(cells[k])
        for yaw in np.linspace(-math.pi, math.pi, 6, endpoint=False):
            rgb, d = render_rgbd(s, np.array([*xy, yaw]), None, 0.3, W, H)
            assert rgb.shape == (H, W, 3) and rgb.dtype == np.uint8
            assert d.shape == (H, W) and d.dtype == np.float32
            assert np.all((d >= 0.1) & (d <= 5.0))
            seen |= {o.name for o in s.objects if _visible(rgb, o.rgb)}
    assert len(seen) >= 4, seen
    big_rgb, big_d = render_rgbd(
        s, np.array([*s.cell_to_world(cells[0]), 0.0]), np.zeros((0, 2)), 0.3, 224, 224
    )
    assert big_rgb.shape == (224, 224, 3) and big_d.shape == (224, 224)


def _visible(rgb: np.ndarray, color: tuple[int, int, int]) -> bool:
    """Some pixel is the colour under facing shading (a positive multiple of it)."""
    px = rgb.reshape(-1, 3).astype(np.float64)
    base = np.array(color, dtype=np.float64)
    scale = (px @ base) / (base @ base)
    ok = (scale > 0.55) & (scale < 1.05)
    return bool(np.any(ok & (np.abs(px - scale[:, None] * base).max(axis=1) < 4.0)))


def test_axis_aligned_centre_ray_missing_a_pedestrian_is_finite() -> None:
    # odd width: the centre ray is exactly along x at yaw 0, so dy == 0 on it; a ray that misses a
    # pedestrian used to compute inf · 0 = NaN (a RuntimeWarning, an error under -W error)
    scene = _scene([WALL])
    for yaw in (0.0, math.pi / 2, math.pi, -math.pi / 2):
        rgb, depth = render_rgbd(
            scene, np.array([0.0, 0.0, yaw]), np.array([[1.0, 2.0]]), 0.3, 65, 33
        )
        assert np.isfinite(depth).all() and rgb.shape == (33, 65, 3)


def test_surface_ids_match_the_painted_pixels() -> None:
    from sparkd.sim.render import BACKGROUND_ID, PEDESTRIAN_ID, WALL_ID

    red = PALETTE["red"]
    desk = Box(1.5, -0.5, 2.1, 0.5, 0.0, 0.75, red, obj=0)
    s = _scene([WALL, desk])
    pose, peds = np.array([0.0, 0.0, 0.0]), np.array([[1.0, 0.9]])
    rgb0, d0 = render_rgbd(s, pose, peds, 0.3, W, H)
    rgb, d, ids = s.renderer().render_with_ids(pose, peds, 0.3, W, H)
    assert np.array_equal(rgb, rgb0) and np.array_equal(d, d0)  # the same image
    assert ids.shape == (H, W) and ids.dtype == np.int16
    c, f = W // 2, _f()
    assert ids[int(H / 2 + 0.6 * f / 1.5), c] == 0  # the desk's front face
    assert ids[H // 2 - 1, c] == WALL_ID  # above the desk: the wall
    assert ids[H - 1, c] == BACKGROUND_ID and ids[0, c] == BACKGROUND_ID  # floor, ceiling
    assert (ids == PEDESTRIAN_ID).sum() > 50  # the person on the left
    assert set(np.unique(ids[:, : W // 4]).tolist()) >= {PEDESTRIAN_ID}
    # every desk pixel is red under shading
    desk_rgb = rgb[ids == 0].astype(np.float64)
    assert len(desk_rgb) > 20 and np.all(desk_rgb[:, 0] > 2 * desk_rgb[:, 1:].max(axis=1))
