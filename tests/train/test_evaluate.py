"""The in-process closed loops: `run_pointnav`'s per-plan hook sees every plan and can steer;
`run_vln`'s reasoner cycles run back to back as the reasoner process runs them; the recipes'
per-episode files."""

from __future__ import annotations

import dataclasses
import itertools
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch

from sparkd.models.bridge import LatentBridge
from sparkd.models.egomap import EgoMapConfig
from sparkd.models.planner import FlowPlanner, PlanResult
from sparkd.models.vlm import VlmReasoner
from sparkd.runtime.simulator import says_stop
from sparkd.sim.episodes import make_episodes
from sparkd.train.evaluate import (
    PLAN_EVERY,
    EpisodeResult,
    episode_line,
    next_cycle,
    run_pointnav,
    run_vln,
    save_rows,
)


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


def test_next_cycle_waits_for_the_last_token_of_a_long_answer() -> None:
    # 22 tokens at 0.03 s after a 0.15 s prefill end at 0.78 s: past the 0.5 s cycle
    end, nxt = next_cycle(10.0, 22, 0.5, 0.15, 0.03)
    assert abs(end - 10.78) < 1e-9 and abs(nxt - 10.78) < 1e-9
    # a short answer: the cycle period decides
    end, nxt = next_cycle(10.0, 5, 0.5, 0.15, 0.03)
    assert abs(end - 10.27) < 1e-9 and abs(nxt - 10.5) < 1e-9


def test_run_vln_cycles_never_overlap_and_a_stop_answer_ends_the_episode() -> None:
    spec = make_episodes("vln", "val", 1)[0]
    spec = dataclasses.replace(spec, max_steps=120)  # 6 s of sim time
    reasoner, bridge, planner = VlmReasoner.load(), LatentBridge.load(), FlowPlanner.load()
    cycles: list[tuple[float, str, int]] = []
    r, _ = run_vln(spec, reasoner, bridge, planner, on_cycle=lambda *c: cycles.append(c))
    assert len(cycles) >= 2 or r.end_reason == "stop"
    for (t0, _, k0), (t1, _, _) in itertools.pairwise(cycles):
        # the next cycle starts once the answer's last token is out, and ≥ 0.5 s later
        assert t1 >= max(t0 + 0.5, t0 + 0.15 + 0.03 * (k0 - 1)) - 1e-6
    stops = [i for i, (_, text, _) in enumerate(cycles) if says_stop(text)]
    if stops:  # the first "stop" answer is the last cycle: its end ends the episode
        assert stops[0] == len(cycles) - 1 and r.end_reason == "stop"
    else:
        assert r.end_reason in ("timeout", "collision")


def test_run_vln_keeps_slot_plans_clear_of_the_walkers_seen(monkeypatch: Any) -> None:
    """`run_vln(..., walkers=memory_config())`: the planner's walker memory for slot goals. On
    val episode 1960 (seek front-end) a walker comes at the robot in its first seconds: τ* is
    re-picked, so the robot drives elsewhere than without the memory. The critic is given no
    motion frame here (`critic_motion=False`): with it, the critic already keeps τ* away from that
    walker in these 2 s, and the memory has nothing to do."""
    import sparkd.train.evaluate as evaluate
    from sparkd.models.detector import TargetDetector
    from sparkd.models.walkers import WalkerWatch, memory_config

    made: list[WalkerWatch] = []

    class Recorded(WalkerWatch):
        def __init__(self, *a: Any, **k: Any) -> None:
            super().__init__(*a, **k)
            made.append(self)

    monkeypatch.setattr(evaluate, "WalkerWatch", Recorded)
    spec = make_episodes("vln", "val", 1, seed_offset=1960)[0]
    spec = dataclasses.replace(spec, max_steps=40)  # 2 s of sim time
    from sparkd.models.checkpoint import asset_dir

    bridge = LatentBridge.load(str(asset_dir("bridge_label")))  # the seek front-end's bridge
    models = VlmReasoner.load(), bridge, FlowPlanner.load(variant="fast")
    det = TargetDetector.load()
    off, _ = run_vln(spec, *models, detector=det, critic_motion=False)
    assert made == []
    on, _ = run_vln(spec, *models, detector=det, walkers=memory_config(), critic_motion=False)
    (watch,) = made
    assert watch.dangers > 0 and watch.replaced > 0
    assert on.geodesic_end != off.geodesic_end


def test_run_vln_gives_the_critic_its_motion_frame_and_can_pick_at_random(monkeypatch: Any) -> None:
    """As the planner process: every slot plan after the first 0.5 s gets the depth frame 0.5 s
    earlier and the odometry since (`critic_motion`); `select="random"` is the critic's
    ablation, a random candidate in place of the critic's pick (the shipped rule `filter`: the
    medoid of the candidates it does not veto)."""
    from sparkd.models.checkpoint import asset_dir
    from sparkd.models.detector import TargetDetector

    spec = make_episodes("vln", "val", 1, seed_offset=1960)[0]
    spec = dataclasses.replace(spec, max_steps=40)  # 2 s of sim time
    bridge = LatentBridge.load(str(asset_dir("bridge_label")))
    planner = FlowPlanner.load(variant="fast")
    models = VlmReasoner.load(), bridge, planner
    det = TargetDetector.load()
    assert planner.critic_rule == "filter"
    calls: list[tuple[str, bool, int, int]] = []
    plan = planner.plan

    def spy(*a: Any, **k: Any) -> PlanResult:
        res = plan(*a, **k)
        rule = planner._filter_select(
            torch.from_numpy(res.candidates), torch.from_numpy(res.scores)
        )
        calls.append((k["select"], k.get("prev_depth") is not None, res.index, rule))
        return res

    monkeypatch.setattr(planner, "plan", spy)
    run_vln(spec, *models, detector=det)
    assert calls and all(sel == "critic" and i == m for sel, _, i, m in calls)
    # no frame 0.5 s old at the first plans, one at every plan after
    moving = [has for _, has, _, _ in calls]
    first = moving.index(True)  # the first plan 0.5 s after the first plan, at 0.1 s a plan
    assert 4 <= first <= 6 and all(moving[first:])
    calls.clear()
    run_vln(spec, *models, detector=det, critic_motion=False)
    assert calls and not any(has for _, has, _, _ in calls)
    calls.clear()
    run_vln(spec, *models, detector=det, select="random")
    assert all(sel == "random" for sel, _, _, _ in calls)
    assert any(i != m for _, _, i, m in calls)  # 16 candidates: the critic's is not always drawn
    with pytest.raises(ValueError, match="select"):
        run_vln(spec, *models, detector=det, select="best")
