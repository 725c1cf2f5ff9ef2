"""EgoMap: the robot's own occupancy map and the route waypoint the point-goal planner follows."""

from __future__ import annotations

import numpy as np
import pytest
from depth_frames import frame

from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.sim.controllers import make_controller
from sparkd.sim.episodes import make_episodes
from sparkd.sim.world import World


def test_the_map_of_a_real_episode_lies_on_its_walls() -> None:
    spec = make_episodes("pointnav", "val", 1)[0]
    world = World(spec)
    ctrl = make_controller("pathfollower", world)
    egomap = EgoMap()
    egomap.reset(world.pose[:2], world.goal)
    traj = None
    for tick in range(300):
        if world.done:
            break
        if tick % 2 == 0:
            obs = world.observe()
            egomap.update(obs.depth, world.pose, world.time)
            traj = ctrl.plan(world)
        world.step(traj)
    assert egomap.kept.sum() > 50  # ≥ 5 m of wall
    pts = egomap.cell_centres(egomap.kept)
    scene = world.scene
    dist = np.array([float(scene.esdf_at(p)) for p in pts])  # m to the nearest true obstacle
    # a seen surface plus the body behind it (shadow_m): all of it on or next to a true obstacle
    assert np.mean(dist < egomap.cfg.shadow_m + 0.15) > 0.95


def test_the_route_goes_around_a_seen_wall() -> None:
    egomap = EgoMap(EgoMapConfig(stretch=False))
    pose = np.array([0.0, 0.0, 0.0])
    goal = np.array([6.0, 0.0])
    egomap.reset(pose[:2], goal)
    blind = egomap.waypoint(pose)
    assert abs(blind[1]) < 0.1 and blind[0] > 2.0  # nothing seen: straight at the goal
    # a floor-to-ceiling wall 2 m ahead across columns 8..63 (its left end is at 1.5 m left)
    egomap.update(frame([(8, 63, 2.0, 2.5)]), pose, 0.0)
    wp = egomap.waypoint(pose)
    assert wp[1] > 1.5  # around the wall's open end on the left, not through it
    assert egomap.occupancy.sum() > 20


def test_a_line_is_clear_up_to_a_seen_wall_and_not_through_it() -> None:
    egomap = EgoMap(EgoMapConfig())
    pose = np.array([0.0, 0.0, 0.0])
    egomap.reset(pose[:2], np.array([6.0, 0.0]))
    assert egomap.clear_line(pose[:2], np.array([4.0, 0.0]))  # nothing seen yet
    egomap.update(frame([(8, 63, 2.0, 2.5)]), pose, 0.0)  # a wall 2 m ahead, open on the left
    assert egomap.clear_line(pose[:2], np.array([1.5, 0.0]))
    assert not egomap.clear_line(pose[:2], np.array([3.0, 0.0]))  # through the wall
    assert egomap.clear_line(pose[:2], np.array([0.0, 3.0]))  # beside it
    assert egomap.clear_line(np.array([500.0, 500.0]), np.array([501.0, 500.0]))  # off the map


def test_a_person_who_walked_away_fades_a_wall_does_not() -> None:
    cfg = EgoMapConfig(transient_decay_s=2.0)
    egomap = EgoMap(cfg)
    pose = np.array([0.0, 0.0, 0.0])
    egomap.reset(pose[:2], np.array([8.0, 0.0]))
    person = frame([(28, 35, 1.5, 1.7)])  # 1.7 m tall, 1.5 m ahead
    wall = frame([(0, 63, 3.0, 2.5)])
    egomap.update(person, pose, 0.0)
    egomap.update(person, pose, 0.1)
    assert egomap.fading.any() and not egomap.kept.any()
    egomap.update(wall, np.array([0.0, 0.0, np.pi]), 0.2)  # turn around: a wall behind
    assert egomap.kept.any()
    egomap.update(frame([]), np.array([0.0, 0.0, np.pi / 2]), 20.0)  # look elsewhere, 20 s on
    assert not egomap.fading.any()  # the unseen person is forgotten
    assert egomap.kept.any()  # the unseen wall is not


def test_a_free_ray_clears_where_a_person_stood() -> None:
    egomap = EgoMap()
    pose = np.array([0.0, 0.0, 0.0])
    egomap.reset(pose[:2], np.array([8.0, 0.0]))
    for t in range(3):
        egomap.update(frame([(28, 35, 1.5, 1.7)]), pose, 0.1 * t)
    assert egomap.occupancy.any()
    for t in range(3, 12):
        egomap.update(frame([]), pose, 0.1 * t)  # the person left: the rays pass
    assert not egomap.occupancy.any()


def test_stretch_keeps_the_route_direction_at_the_remaining_length() -> None:
    pose = np.array([0.0, 0.0, 0.0])
    goal = np.array([6.0, 0.0])
    near, far = EgoMap(EgoMapConfig(stretch=False)), EgoMap(EgoMapConfig(stretch=True))
    for m in (near, far):
        m.reset(pose[:2], goal)
        m.update(frame([(8, 63, 2.0, 2.5)]), pose, 0.0)
    a, b = near.waypoint(pose), far.waypoint(pose)
    assert np.hypot(*a) == pytest.approx(near.cfg.lookahead_m, abs=0.3)
    assert np.hypot(*b) > np.hypot(*goal)  # the route around the wall is longer than 6 m
    cos = float(a @ b / np.hypot(*a) / np.hypot(*b))
    assert cos > 0.999


def test_a_narrow_gap_is_searched_again_at_the_fallback_inflation() -> None:
    # a wall across the map at x = 0 with a 0.6 m gap (free cells |y| <= 0.25): clear of it by
    # > 0.35 m nowhere, by > 0.2 m in the gap's middle, so only the fallback finds the way through
    def mapped(cfg: EgoMapConfig) -> EgoMap:
        egomap = EgoMap(cfg)
        egomap.reset(np.array([-2.0, 0.0]), np.array([2.0, 0.0]))
        wall = egomap.cell_centres(np.ones_like(egomap.occupancy))
        cells = (np.abs(wall[:, 0]) < 0.1) & (np.abs(wall[:, 1]) > 0.28)
        egomap._add(wall[cells], 3.0, egomap._kept)
        return egomap

    strict = mapped(EgoMapConfig(inflate_m=0.35))
    assert strict.route(np.array([-2.0, 0.0])) is None
    loose = mapped(EgoMapConfig(inflate_m=0.35, fallback_inflate_m=0.2))
    path = loose.route(np.array([-2.0, 0.0]))
    assert path is not None
    crossing = path[np.argmin(np.abs(path[:, 0]))]
    assert abs(crossing[0]) < 0.15 and abs(crossing[1]) < 0.3


def test_a_person_in_the_only_door_is_routed_through_with_the_people_fallback() -> None:
    # a wall across the map at x = 0 with a 1.2 m door, and a person-high obstacle (fading layer)
    # standing in the door: both layers together leave no way; the kept layer alone does
    def mapped(cfg: EgoMapConfig) -> EgoMap:
        egomap = EgoMap(cfg)
        egomap.reset(np.array([-2.0, 0.0]), np.array([2.0, 0.0]))
        cells = egomap.cell_centres(np.ones_like(egomap.occupancy))
        on_wall = np.abs(cells[:, 0]) < 0.1
        egomap._add(cells[on_wall & (np.abs(cells[:, 1]) > 0.6)], 3.0, egomap._kept)
        egomap._add(cells[on_wall & (np.abs(cells[:, 1]) <= 0.6)], 3.0, egomap._fading)
        return egomap

    start = np.array([-2.0, 0.0])
    assert mapped(EgoMapConfig(people_fallback=False)).route(start) is None
    path = mapped(EgoMapConfig(people_fallback=True)).route(start)
    assert path is not None
    crossing = path[np.argmin(np.abs(path[:, 0]))]
    assert abs(crossing[0]) < 0.15 and abs(crossing[1]) < 0.6  # through the door, past the person


def _wall_across(cfg: EgoMapConfig, seen: np.ndarray) -> EgoMap:
    """A map from (-2, 0) to (2, 0) with the wall x = 0 seen (kept) where `seen(y)` is True and
    never observed elsewhere; cells off the wall observed free where x ≠ 0 near the start."""
    egomap = EgoMap(cfg)
    egomap.reset(np.array([-2.0, 0.0]), np.array([2.0, 0.0]))
    cells = egomap.cell_centres(np.ones_like(egomap.occupancy))
    on_wall = np.abs(cells[:, 0]) < 0.1
    egomap._add(cells[on_wall & seen(cells[:, 1])], 3.0, egomap._kept)
    return egomap


def test_the_wall_prior_keeps_the_route_off_the_unseen_rest_of_a_seen_wall() -> None:
    def seen(y: np.ndarray) -> np.ndarray:
        return (y > 0.5) & (y < 5.0)  # 4.5 m of wall seen above y = 0.5, nothing below

    start = np.array([-2.0, 0.0])
    plain = _wall_across(EgoMapConfig(), seen).route(start)
    assert plain is not None
    y0 = plain[np.argmin(np.abs(plain[:, 0]))][1]
    assert -0.2 < y0 < 0.5  # optimistic: straight through the unseen stretch below the wall
    prior = _wall_across(EgoMapConfig(wall_prior_m=2.0), seen)
    ext = prior.wall_extension
    ys = prior.cell_centres(ext)[:, 1]
    below, above = ys[ys < 2.5], ys[ys > 2.5]  # 2 m on from each seen end, unseen cells only
    assert below.min() > -1.6 and below.max() < 0.6
    assert above.min() > 4.9 and above.max() < 7.1
    path = prior.route(start)
    assert path is not None
    y1 = path[np.argmin(np.abs(path[:, 0]))][1]
    assert y1 < -1.4  # round the wall's continuation, past the prior's 2 m


def test_the_wall_prior_gives_way_when_it_closes_the_only_gap() -> None:
    def seen(y: np.ndarray) -> np.ndarray:
        return np.abs(y) > 0.5  # the whole wall seen but a 1 m gap never observed

    start = np.array([-2.0, 0.0])
    prior = _wall_across(EgoMapConfig(wall_prior_m=2.0), seen)
    assert prior.wall_extension.any()  # the prior closes the gap
    path = prior.route(start)  # so the route is searched again without it
    assert path is not None
    assert abs(path[np.argmin(np.abs(path[:, 0]))][1]) < 0.5
    off = _wall_across(EgoMapConfig(), seen)
    assert not off.wall_extension.any()


def test_wall_lines_map_wall_high_obstacles_only() -> None:
    # a wall (2.5 m) in the left half of the view, a cabinet (1.1 m) in the right half, both 2 m
    # ahead: both are kept; only the wall is wall-high, so only it makes a wall line
    egomap = EgoMap(EgoMapConfig(layout_source="wall_lines", layout_block_p=0.5))
    egomap.reset(np.array([0.0, 0.0]), np.array([6.0, 0.0]))
    depth = frame([(0, 31, 2.0, 2.5), (32, 63, 2.0, 1.1)])
    egomap.update(depth, np.array([0.0, 0.0, 0.0]), 0.0)
    kept = egomap.cell_centres(egomap.kept)
    tall = egomap.cell_centres(egomap._tall > egomap.cfg.occupied)
    assert (kept[:, 1] > 0.1).any() and (kept[:, 1] < -0.1).any()  # both seen (left: y > 0)
    assert len(tall) and (tall[:, 1] > -0.1).all()  # only the wall is wall-high
    lines = egomap.cell_centres(egomap.wall_lines)
    assert len(lines) and (np.abs(lines[:, 0] - 2.2) < 0.35).all()  # the wall's line, x ≈ 2
    assert lines[:, 1].max() > 4.0  # on beyond the view's edge (y ≈ 2 at 2 m) into the unseen
    # without the source nothing wall-high is mapped and there are no lines
    off = EgoMap()
    off.reset(np.array([0.0, 0.0]), np.array([6.0, 0.0]))
    off.update(depth, np.array([0.0, 0.0, 0.0]), 0.0)
    assert not off.wall_lines.any() and not off.layout_blocked().any()


def _seen_wall_line(seen_gap: bool, reach_m: float = 8.0) -> EgoMap:
    """A map from (-2, 0) to (2, 0): the wall x = 0 seen wall-high on 0.5 < y < 5, the rest of the
    line never observed, except (seen_gap) a door 1 m wide at y -3.5..-2.5 observed free; the map
    spans y -8..8. Lines reach `reach_m`."""
    cfg = EgoMapConfig(
        layout_source="wall_lines", layout_block_p=0.5, wall_lines_m=reach_m, stretch=False
    )
    egomap = EgoMap(cfg)
    egomap.reset(np.array([-2.0, 0.0]), np.array([2.0, 0.0]))
    cells = egomap.cell_centres(np.ones_like(egomap.occupancy))
    on_wall = np.abs(cells[:, 0]) < 0.1
    wall = on_wall & (cells[:, 1] > 0.5) & (cells[:, 1] < 5.0)
    egomap._add(cells[wall], 3.0, egomap._kept)
    egomap._add(cells[wall], 3.0, egomap._tall)
    if seen_gap:
        door = np.abs(cells[:, 0]) < 0.6
        door &= (cells[:, 1] > -3.5) & (cells[:, 1] < -2.5)
        egomap._add(cells[door], -0.5, egomap._kept)
    return egomap


def test_wall_lines_run_on_through_the_unseen_and_stop_at_an_observed_cell() -> None:
    egomap = _seen_wall_line(seen_gap=True)
    ys = egomap.cell_centres(egomap.wall_lines)[:, 1]
    below, above = ys[ys < 2.5], ys[ys > 2.5]
    assert below.max() < 0.6 and below.min() > -2.6  # down to the observed door, not past it
    assert above.min() > 4.9 and above.max() > 7.8  # up through the unseen to the map's edge
    short = _seen_wall_line(seen_gap=True, reach_m=1.0)
    ys = short.cell_centres(short.wall_lines)[:, 1]
    assert ys.max() < 6.1 and ys.min() > -0.6  # 1 m on from each seen end
    path = egomap.route(np.array([-2.0, 0.0]))
    assert path is not None
    crossing = path[np.argmin(np.abs(path[:, 0]))][1]
    assert -3.5 < crossing < -2.5  # through the seen door, not the unseen stretch at y ≈ 0
    plain = EgoMap(EgoMapConfig(stretch=False))
    plain.reset(np.array([-2.0, 0.0]), np.array([2.0, 0.0]))
    plain._kept[:] = egomap._kept
    direct = plain.route(np.array([-2.0, 0.0]))
    assert direct is not None and abs(direct[np.argmin(np.abs(direct[:, 0]))][1]) < 0.5


def test_wall_lines_closing_every_way_are_dropped() -> None:
    egomap = _seen_wall_line(seen_gap=False, reach_m=20.0)  # across the whole map: no way round
    assert egomap.layout_blocked().any()
    path = egomap.route(np.array([-2.0, 0.0]))
    assert path is not None  # searched again without the lines: through the unseen stretch
    assert abs(path[np.argmin(np.abs(path[:, 0]))][1]) < 0.5


def test_an_unknown_layout_source_is_refused() -> None:
    with pytest.raises(ValueError, match="layout_source 'walls'"):
        EgoMap(EgoMapConfig(layout_source="walls", layout_block_p=0.5))


def test_wall_lines_follow_the_map_as_it_changes() -> None:
    """The lines are grown once per map state and asked for many times: a door observed after a
    first ask stops them there on the next ask, and the grid handed out is not writable."""
    egomap = _seen_wall_line(seen_gap=False)
    first = egomap.wall_lines
    assert egomap.wall_lines is first  # the same state: the same grid
    assert not first.flags.writeable
    ys = egomap.cell_centres(first)[:, 1]
    assert ys.min() < -7.0  # nothing observed below the wall: on to 8 m
    cells = egomap.cell_centres(np.ones_like(egomap.occupancy))
    door = (np.abs(cells[:, 0]) < 0.6) & (cells[:, 1] > -3.5) & (cells[:, 1] < -2.5)
    egomap._add(cells[door], -0.5, egomap._kept)
    ys = egomap.cell_centres(egomap.wall_lines)[:, 1]
    assert ys.min() > -2.6  # stopped at the door now observed
