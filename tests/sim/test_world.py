"""The world loop: determinism, termination, discrete actions, anchored plans, observations."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from sparkd.sim.controllers import make_controller
from sparkd.sim.episodes import make_episode
from sparkd.sim.expert import Expert
from sparkd.sim.scenes import make_scene
from sparkd.sim.world import ActionParseError, DiscreteAction, World, WorldSettings, parse_action


@pytest.fixture(scope="module")
def episode():  # type: ignore[no-untyped-def]
    spec = make_episode("pointnav", "val", 100_003)
    return spec, make_scene(spec.scene_kind, spec.scene_seed)


def _run(spec, scene, method: str = "pathfollower", ticks: int = 10_000) -> World:  # type: ignore[no-untyped-def]
    world = World(spec, WorldSettings(auto_stop_radius=0.5), scene=scene)
    ctl = make_controller(method, world)
    traj = None
    while not world.done and world.steps < ticks:
        traj = ctl.plan(world) if world.steps % 2 == 0 else traj
        world.step(traj)
    return world


def test_same_seed_same_trace_different_seed_different(episode) -> None:  # type: ignore[no-untyped-def]
    spec, scene = episode
    a, b = _run(spec, scene, ticks=150), _run(spec, scene, ticks=150)
    assert a.trace_hash() == b.trace_hash()
    other = _run(dataclasses.replace(spec, seed=spec.seed + 1), scene, ticks=150)
    assert other.trace_hash() != a.trace_hash()


def test_pathfollower_reaches_goal_and_trace_is_consistent(episode) -> None:  # type: ignore[no-untyped-def]
    spec, scene = episode
    world = _run(spec, scene)
    tr = world.trace()
    assert tr.end_reason == "auto_stop" and tr.success
    assert tr.robot_xy.shape == (world.steps + 1, 2) and tr.ped_xy.shape[0] == world.steps + 1
    assert tr.geodesic_end <= 0.6
    assert tr.path_length >= 0.9 * spec.geodesic_m


def test_expert_plans_fast_and_safely(episode) -> None:  # type: ignore[no-untyped-def]
    spec, scene = episode
    world = World(spec, WorldSettings(auto_stop_radius=0.5), scene=scene)
    expert = Expert(world)
    plan = expert.plan_full(world)
    assert plan.traj.shape == (12, 3) and plan.traj.dtype == np.float32
    assert plan.candidates.shape[1:] == (12, 3) and len(plan.costs) == len(plan.candidates)
    assert plan.costs[plan.best] == plan.costs.min()
    world = _run(spec, scene, "expert")
    assert world.trace().success


def test_timeout_and_stop(episode) -> None:  # type: ignore[no-untyped-def]
    spec, scene = episode
    world = World(dataclasses.replace(spec, max_steps=5), WorldSettings(), scene=scene)
    for _ in range(5):
        world.step(None)
    assert world.done and world.trace().end_reason == "timeout" and not world.trace().success
    with pytest.raises(RuntimeError, match="is over"):
        world.step(None)
    world = World(spec, scene=scene)
    world.step_action("the next action is stop")
    assert world.done and world.trace().end_reason == "stop"


def test_discrete_actions_move_and_turn(episode) -> None:  # type: ignore[no-untyped-def]
    spec, scene = episode
    world = World(spec, scene=scene)
    yaw0 = world.pose[2]
    world.step_action(parse_action("turn left 30 degrees"))
    assert math.isclose(
        (world.pose[2] - yaw0 + math.pi) % (2 * math.pi) - math.pi, math.radians(30), abs_tol=1e-6
    )
    xy0 = world.pose[:2]
    ticks = world.step_action(DiscreteAction("forward", distance_m=0.25))
    moved = float(np.linalg.norm(world.pose[:2] - xy0))
    assert ticks == 5 and moved <= 0.25 + 1e-9  # 0.25 m at 1 m/s in 0.05 s ticks (less if blocked)
    assert world.time == pytest.approx(
        ticks * 0.05 + world.steps * 0 + (world.steps - ticks) * 0.05
    )


def test_parse_action() -> None:
    assert parse_action("Move forward 75 cm") == DiscreteAction("forward", distance_m=0.75)
    a = parse_action("I see the desk ... so the next action is turn right 45 degrees.")
    assert a.kind == "turn_right" and a.angle_rad == pytest.approx(math.radians(45))
    assert parse_action("STOP").kind == "stop"
    with pytest.raises(ActionParseError, match="no action"):
        parse_action("walk to the kitchen")
    with pytest.raises(ActionParseError, match="not in"):
        parse_action("move forward 30 cm")


def test_same_plan_object_stays_anchored(episode) -> None:  # type: ignore[no-untyped-def]
    spec, scene = episode
    world = World(spec, scene=scene)
    traj = np.stack([np.linspace(0.1, 1.2, 12), np.zeros(12), np.zeros(12)], axis=1)
    start = world.pose
    for _ in range(40):
        world.step(traj)  # one plan, followed in world coordinates: ends ≈ 1.2 m ahead of start
    ahead = np.array([math.cos(start[2]), math.sin(start[2])])
    assert float(np.dot(world.pose[:2] - start[:2], ahead)) < 1.3


def test_observation_shapes(episode) -> None:  # type: ignore[no-untyped-def]
    spec, scene = episode
    obs = World(spec, scene=scene).observe()
    assert obs.rgb.shape == (64, 64, 3) and obs.rgb.dtype == np.uint8
    assert obs.depth.shape == (64, 64) and obs.time == 0.0


def _ambush(spec, scene):  # type: ignore[no-untyped-def]
    """The episode moved to an open spot, with one walker heading straight for the start."""
    from sparkd.sim.patrols import PatrolSpec

    cells = scene.cell_to_world(np.argwhere(scene.esdf > 2.2))
    c = cells[len(cells) // 2]
    walker = PatrolSpec(
        np.stack([c - np.array([2.0, 0.0]), c + np.array([2.0, 0.0])]), 1.0, "frontal"
    )
    return dataclasses.replace(
        spec,
        start=(float(c[0]), float(c[1]), 0.0),
        goal=(float(c[0]), float(c[1]) + 1.5),
        pedestrians=(walker,),
    )


def test_contact_ends_the_episode_as_a_collision_and_counts_in_col(episode) -> None:  # type: ignore[no-untyped-def]
    from sparkd.bench.metrics import episode_metrics
    from sparkd.sim.config import SimSettings

    spec, scene = episode
    ambush = _ambush(spec, scene)
    blind = WorldSettings(sim=SimSettings(ped_distracted_share=1.0))
    assert blind.collision_ends_episode  # Falcon's rule is the default
    world = World(ambush, blind, scene=scene)
    while not world.done:
        world.step(None)  # the robot stands; the distracted walker runs into it
    tr = world.trace()
    assert tr.end_reason == "collision" and not tr.success
    assert world.time < 4.0 and world.steps < ambush.max_steps
    m = episode_metrics(tr)
    assert m["Col"] == 100.0 and m["SR"] == 0.0
    # the old convention, kept as an option: contacts are counted and the episode goes on
    goes_on = World(ambush, dataclasses.replace(blind, collision_ends_episode=False), scene=scene)
    for _ in range(100):
        goes_on.step(None)
    assert not goes_on.done and episode_metrics(goes_on.trace())["Col"] == 100.0
    # a walker that sees the robot steps around it: no contact within the same time
    seen = World(ambush, WorldSettings(sim=SimSettings(ped_distracted_share=0.0)), scene=scene)
    for _ in range(100):
        seen.step(None)
    assert not seen.done and episode_metrics(seen.trace())["Col"] == 0.0


def test_time_budget_comes_from_the_geodesic(episode) -> None:  # type: ignore[no-untyped-def]
    from sparkd.sim.config import SimSettings

    spec, scene = episode
    s = SimSettings()
    budget = max(20.0, 2.5 * spec.geodesic_m / s.robot_nominal_speed + 10.0)
    assert spec.max_steps == math.ceil(round(budget / s.dt, 6))
    assert s.episode_max_steps(0.5) == round(20.0 / s.dt)  # short episodes get the floor
    assert s.episode_max_steps(1e3) == s.max_steps  # and none exceeds the cap
    assert World(spec, WorldSettings(), scene=scene).max_steps == spec.max_steps
