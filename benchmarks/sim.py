"""Simulator speed: render time per frame, crowd step, expert plan, oracle episodes per minute.

Run: `.venv/bin/python benchmarks/sim.py [--json PATH]`. Prints a table; targets (one core):
64×64 frame ≤ 2 ms, sim step with 20 pedestrians ≤ 1 ms.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from sparkd.bench.runner import BenchSettings, get_method, run_episode
from sparkd.sim.episodes import make_episode
from sparkd.sim.expert import Expert
from sparkd.sim.patrols import PatrolSpec
from sparkd.sim.render import render_rgbd
from sparkd.sim.scenes import make_scene
from sparkd.sim.world import World

SEED = 100_004


def _median_ms(fn: Callable[[], object], n: int) -> float:
    fn()
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(ts))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", type=Path, help="write the results here")
    ap.add_argument("--episodes", type=int, default=5, help="oracle episodes to time")
    args = ap.parse_args()
    bench = BenchSettings()
    spec = make_episode("pointnav", "val", SEED, bench.sim)
    scene = make_scene(spec.scene_kind, spec.scene_seed, bench.sim)
    rng = np.random.default_rng(0)
    cells = scene.cell_to_world(np.argwhere(scene.traversable))
    patrols = [
        PatrolSpec(cells[rng.integers(len(cells), size=3)], 1.1, "background") for _ in range(20)
    ]
    world = World(spec, bench.world_settings(get_method("pathfollower")), scene=scene)
    from sparkd.sim.pedestrians import Crowd

    world.crowd = Crowd(scene, patrols, world.crowd.settings, 0, world.pose[:2], world.dt)
    for _ in range(20):
        world.crowd.step(world.dt, world.pose[:2], np.zeros(2))
    peds = world.crowd.positions
    res: dict[str, float] = {}
    for w, h in ((64, 64), (224, 224)):
        res[f"render_{w}x{h}_ms"] = _median_ms(
            lambda w=w, h=h: render_rgbd(scene, world.pose, peds, 0.3, w, h), 200
        )
    res["crowd_step_20_ms"] = _median_ms(
        lambda: world.crowd.step(world.dt, world.pose[:2], np.zeros(2)), 500
    )
    traj = np.stack([np.linspace(0.1, 1.2, 12), np.zeros(12), np.zeros(12)], axis=1)
    world.max_steps = 10**9

    def tick() -> None:
        world.step(traj)

    res["world_step_20_ms"] = _median_ms(tick, 500)
    expert = Expert(world)
    res["expert_plan_20_ms"] = _median_ms(lambda: expert.plan(world), 200)
    res["expert_candidates"] = float(len(expert.plan_full(world).candidates))
    for name in ("pathfollower", "expert"):
        t0 = time.perf_counter()
        for i in range(args.episodes):
            s = make_episode("pointnav", "val", SEED + i, bench.sim)
            run_episode(
                s, get_method(name), bench, make_scene(s.scene_kind, s.scene_seed, bench.sim)
            )
        res[f"{name}_episodes_per_min"] = 60.0 * args.episodes / (time.perf_counter() - t0)
    print(f"{'measure':<28}{'value':>10}")
    for k, v in res.items():
        print(f"{k:<28}{v:>10.3f}")
    if args.json:
        args.json.write_text(json.dumps(res, indent=1) + "\n")


if __name__ == "__main__":
    main()
