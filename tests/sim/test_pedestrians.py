"""The ORCA crowd: stays out of walls over long runs, avoids people and the robot, is seeded."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from sparkd.sim.episodes import make_episode
from sparkd.sim.patrols import PatrolSpec
from sparkd.sim.pedestrians import Crowd, CrowdSettings
from sparkd.sim.scenes import make_scene

DT = 0.05
FAR = np.array([-100.0, -100.0])


@pytest.fixture(scope="module")
def episode():  # type: ignore[no-untyped-def]
    spec = make_episode("pointnav", "val", 100_004)
    return spec, make_scene(spec.scene_kind, spec.scene_seed)


def _open_spot(scene) -> np.ndarray:  # type: ignore[no-untyped-def]
    """The free point farthest from any wall (office 2: about 3.3 m of clearance)."""
    rc = np.unravel_index(int(np.argmax(scene.esdf)), scene.esdf.shape)
    return scene.cell_to_world(np.array(rc))


def test_never_inside_walls_over_a_long_run(episode) -> None:  # type: ignore[no-untyped-def]
    spec, scene = episode
    # Ten times the episode's crowd walking 150 s: patrols plus extra walkers between random points.
    rng = np.random.default_rng(1)
    cells = scene.cell_to_world(np.argwhere(scene.traversable))
    extra = [
        PatrolSpec(cells[rng.integers(len(cells), size=3)], 1.2, "background") for _ in range(10)
    ]
    crowd = Crowd(scene, [*spec.pedestrians, *extra], CrowdSettings(), seed=0, robot_xy=FAR)
    worst = np.inf
    moved = np.zeros(crowd.n)
    start = crowd.positions.copy()
    for _ in range(3000):
        crowd.step(DT, FAR, np.zeros(2))
        worst = min(worst, float(scene.esdf_at(crowd.positions).min()))
        moved = np.maximum(moved, np.linalg.norm(crowd.positions - start, axis=1))
    assert worst > 0.2  # centre never closer than 0.2 m to a blocked cell (radius 0.3)
    assert np.median(moved) > 3.0  # and they really walk their patrols


def test_two_walkers_head_on_avoid_each_other() -> None:
    scene = make_scene("office", 2)
    c = _open_spot(scene)
    a, b = c + np.array([-2.0, 0.0]), c + np.array([2.0, 0.0])
    patrols = [
        PatrolSpec(np.stack([a, b]), 1.0, "frontal"),
        PatrolSpec(np.stack([b, a]), 1.0, "frontal"),
    ]
    crowd = Crowd(scene, patrols, CrowdSettings(heading_noise_rad=0.0), seed=0, robot_xy=FAR)
    dmin = np.inf
    for _ in range(100):
        crowd.step(DT, FAR, np.zeros(2))
        dmin = min(dmin, float(np.linalg.norm(crowd.positions[0] - crowd.positions[1])))
    assert dmin > 0.6 - 0.02  # 2 × radius
    assert crowd.positions[0, 0] > c[0] + 1.0  # they passed each other


def test_pedestrians_see_and_avoid_a_standing_robot() -> None:
    scene = make_scene("office", 2)
    c = _open_spot(scene)
    patrol = PatrolSpec(
        np.stack([c + np.array([-2.0, 0.0]), c + np.array([2.0, 0.0])]), 1.0, "frontal"
    )
    crowd = Crowd(scene, [patrol], CrowdSettings(robot_radius_seen=0.3), seed=0, robot_xy=c)
    dmin = np.inf
    for _ in range(100):
        crowd.step(DT, c, np.zeros(2))
        dmin = min(dmin, float(np.linalg.norm(crowd.positions[0] - c)))
    assert dmin > 0.55 and crowd.positions[0, 0] > c[0] + 1.0


def test_same_seed_same_crowd_different_seed_different(episode) -> None:  # type: ignore[no-untyped-def]
    spec, scene = episode

    def run(seed: int) -> np.ndarray:
        crowd = Crowd(scene, spec.pedestrians, CrowdSettings(), seed=seed, robot_xy=FAR)
        for _ in range(200):
            crowd.step(DT, FAR, np.zeros(2))
        return crowd.states()

    assert np.array_equal(run(3), run(3))
    assert not np.allclose(run(3), run(4))


def test_distracted_pedestrian_walks_into_a_standing_robot() -> None:
    scene = make_scene("office", 2)
    c = _open_spot(scene)
    patrol = PatrolSpec(
        np.stack([c + np.array([-2.0, 0.0]), c + np.array([2.0, 0.0])]), 1.0, "frontal"
    )
    st = CrowdSettings(robot_radius_seen=0.3, heading_noise_rad=0.0, distracted_share=1.0)
    crowd = Crowd(scene, [patrol], st, seed=0, robot_xy=c)
    assert crowd.distracted.tolist() == [True]
    dmin = np.inf
    for _ in range(100):
        crowd.step(DT, c, np.zeros(2))
        dmin = min(dmin, float(np.linalg.norm(crowd.positions[0] - c)))
    assert dmin < 0.3  # it did not see the robot
    again = Crowd(scene, [patrol] * 10, dataclasses.replace(st, distracted_share=0.5), 7, c)
    same = Crowd(scene, [patrol] * 10, dataclasses.replace(st, distracted_share=0.5), 7, c)
    assert 0 < again.distracted.sum() < 10 and (again.distracted == same.distracted).all()


def test_a_patrol_leg_outside_the_robots_space_is_routed_on_the_walkers_grid() -> None:
    """Train seed 8133 has a patrol leg that the scene's geodesic field (the robot's
    traversable space) cannot connect; the world used to fail to build."""
    from sparkd.sim.config import SimSettings
    from sparkd.sim.episodes import make_episode
    from sparkd.sim.world import World

    s = SimSettings()
    spec = make_episode("pointnav", "train", s.split_range("train")[0] + 8133, s)
    world = World(spec)
    assert all(np.isfinite(r).all() and len(r) >= 2 for r in world.crowd.routes)
    for _ in range(20):
        world.step(None)
    assert np.isfinite(world.pedestrian_states()).all()
