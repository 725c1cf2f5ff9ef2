"""The in-process closed loop `run_pointnav`: its per-plan hook sees every plan and can steer;
the recipes' per-episode files."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner, PlanResult
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import PLAN_EVERY, EpisodeResult, episode_line, run_pointnav, save_rows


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


def test_save_rows_writes_the_summary_and_one_row_per_episode(tmp_path: Path) -> None:
    rows = [
        EpisodeResult(True, False, 0.61, 0, "stop", 0.0),
        EpisodeResult(False, True, 3.3249, 1, "collision", 0.25),
    ]
    out = tmp_path / "ep.json"
    head = save_rows(str(out), rows, split="val", offset=7)
    saved = json.loads(out.read_text())
    assert head == {k: v for k, v in saved.items() if k != "per_ep"}
    assert saved["SR"] == 50.0 and saved["Col"] == 50.0 and saved["offset"] == 7
    assert saved["per_ep"] == [[1, 0, 0.61, "stop", 0.0], [0, 1, 3.325, "collision", 0.25]]
    assert episode_line(7, rows[1]) == "7 0 1 3.32 collision 0.2"
