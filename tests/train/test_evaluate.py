"""The in-process closed loop `run_pointnav`: its per-plan hook sees every plan and can steer."""

from __future__ import annotations

from typing import Any

import numpy as np

from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner, PlanResult
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import PLAN_EVERY, run_pointnav


def test_on_plan_sees_every_plan_and_its_trajectory_is_executed() -> None:
    spec = make_episodes("pointnav", "val", 1)[0]
    planner = FlowPlanner.load()
    seen: list[tuple[int, float, int]] = []

    def hold(world: Any, obs: Any, res: PlanResult, tick: int) -> np.ndarray:
        seen.append((tick, float(world.time), len(res.candidates)))
        assert obs.depth.shape == obs.rgb.shape[:2]
        if len(seen) == 4:
            world.stop()
        return np.zeros_like(res.traj)  # stand still instead of τ*

    r = run_pointnav(spec, planner, route=EgoMapConfig(), on_plan=hold)
    assert [t for t, _, _ in seen] == [0, PLAN_EVERY, 2 * PLAN_EVERY, 3 * PLAN_EVERY]
    assert all(n == 16 for _, _, n in seen)
    # the robot executed the override: it never left its start
    assert r.end_reason == "stop" and not r.success
    assert abs(r.geodesic_end - spec.geodesic_m) < 0.05
