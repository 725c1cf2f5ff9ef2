"""Training data: perturbations, frame histories, split guard, one real rollout."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sparkd.train.data import history_index, perturb, rotate
from sparkd.train.vlm import mirror_text


def straight() -> np.ndarray:
    t = np.linspace(0.25, 3.0, 12)
    return np.stack([t, 0 * t, 0 * t], -1).astype(np.float32)


def test_rotate_and_perturb() -> None:
    r = rotate(straight(), math.pi / 2)
    np.testing.assert_allclose(r[:, 0], 0, atol=1e-6)
    np.testing.assert_allclose(r[:, 1], straight()[:, 0], atol=1e-6)
    rng = np.random.default_rng(0)
    outs = [perturb(straight(), rng, straight()[::-1].copy()) for _ in range(20)]
    assert all(o.shape == (12, 3) and np.isfinite(o).all() for o in outs)
    assert any(not np.allclose(o, straight()) for o in outs)


def test_history_index_stays_in_episode() -> None:
    ep = np.array([0, 0, 0, 1, 1, 2])
    h = history_index(ep, 3)
    assert h.tolist() == [[0, 0, 0], [0, 0, 1], [0, 1, 2], [3, 3, 3], [3, 3, 4], [5, 5, 5]]


def test_mirror_text_swaps_directions() -> None:
    assert mirror_text("head left . person right near") == "head right . person left near"


def test_test_split_refused(tmp_path: object) -> None:
    from sparkd.train.data import generate

    with pytest.raises(ValueError, match="train"):
        generate("pointnav", "test", 1, "/nonexistent.npz")


@pytest.mark.slow
def test_one_rollout_has_labels() -> None:
    from sparkd.sim.episodes import make_episodes
    from sparkd.train.data import DataSettings, rollout

    spec = make_episodes("vln", "train", 1, seed_offset=3)[0]
    d = rollout(spec, DataSettings(), 0)
    n = len(d["t"])
    assert n > 5
    assert d["rgb"].shape == (n, 64, 64, 3) and d["traj"].shape == (n, 12, 3)
    assert d["cand"].shape[:2] == (n, 16) and d["value"].shape == (n, 16)
    assert all(a.startswith("head ") and "the next action is" in a for a in d["answer"])
    # the expert trajectory is the first critic candidate; it is rarely the least safe
    assert (d["value"][:, 0] >= np.median(d["value"], axis=1)).mean() > 0.5


def test_pixel_bearing_of_masks() -> None:
    from sparkd.train.data import pixel_bearing

    m = np.zeros((64, 64), bool)
    m[30:40, 31:33] = True  # the two centre columns
    assert abs(pixel_bearing(m, 90.0)) < 1e-9
    m = np.zeros((64, 64), bool)
    m[30:40, 0:8] = True  # far left: ≈ 45° − half a bin
    b = pixel_bearing(m, 90.0)
    assert math.radians(35) < b < math.radians(45)
    assert abs(pixel_bearing(m[:, ::-1], 90.0) + b) < 1e-9  # mirrored: the other side


def test_visibility_setting_is_checked() -> None:
    from sparkd.train.data import DataSettings

    assert DataSettings().visibility == "geometric"  # the shipped checkpoints' data
    with pytest.raises(ValueError, match="visibility"):
        DataSettings(visibility="lidar")


def test_pixel_visibility_follows_the_camera() -> None:
    """Facing the target from a free cell with a clear view: both tests see it, at the same
    bearing; turned away: neither; and the pixel label sees it beyond 5 m where the geometric
    one cannot."""
    from sparkd.sim.episodes import make_episodes
    from sparkd.sim.world import World
    from sparkd.train.data import (
        _line_of_sight,
        find_target,
        reasoning_labels,
        target_pixels,
    )

    spec = make_episodes("vln", "train", 1, seed_offset=5)[0]
    world = World(spec)
    world.crowd.positions[:] = 1e3  # pedestrians out of the way (they never occlude here)
    target = find_target(spec, world.scene)
    half = math.radians(world.settings.sim.fov_deg) / 2
    cells = world.scene.cell_to_world(np.argwhere(world.scene.traversable))
    d = np.asarray(target.distance_to(cells))
    checked_near = checked_far = 0
    for xy in cells[(d > 1.5) & (d < 7.0)][::97]:
        stop = float(np.linalg.norm(target.center - xy)) - float(target.distance_to(xy)) + 0.1
        if not _line_of_sight(world.scene, xy, np.asarray(target.center), stop):
            continue
        yaw = math.atan2(target.center[1] - xy[1], target.center[0] - xy[0])
        world.robot.pose[:] = (xy[0], xy[1], yaw)
        px = reasoning_labels(world, target, half, visibility="pixels")
        geo = reasoning_labels(world, target, half)
        assert px.target_bearing is not None, (xy, int(target_pixels(world, target).sum()))
        if float(target.distance_to(xy)) < 5.0:
            assert geo.target_bearing is not None
            assert abs(px.target_bearing - geo.target_bearing) < math.radians(15)
            checked_near += 1
        else:
            assert geo.target_bearing is None
            checked_far += 1
        world.robot.pose[2] = yaw + math.pi
        assert reasoning_labels(world, target, half, visibility="pixels").target_bearing is None
        assert not target_pixels(world, target).any()
    assert checked_near >= 3 and checked_far >= 1, (checked_near, checked_far)
