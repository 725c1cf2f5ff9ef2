"""Realistic benchmark speed against real time on one worker (DESIGN §10: target ≥ 2×).

Runs learned VLN episodes (`stream`, `wta` by default) in the Realistic mode (`profile:` latency)
through the daemon's reasoner and planner processes under the lockstep clock, one worker, and
reports sim seconds per wall second (the component start-up is excluded and reported apart).

    python benchmarks/bench_speed.py --episodes 2 --json runs/bench_speed.json
"""

from __future__ import annotations

import argparse
import json
import logging
import time
from pathlib import Path


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--methods", default="stream,wta")
    p.add_argument("--episodes", type=int, default=2)
    p.add_argument("--latency", default="profile:vila8b_rtx4090")
    p.add_argument("--seed-offset", type=int, default=0)
    p.add_argument("--json", type=Path, help="write the results here")
    p.add_argument(
        "--no-compute-ahead",
        action="store_true",
        help="the planner finishes each plan before acking its tick (planner.compute_ahead off)",
    )
    args = p.parse_args()
    logging.basicConfig(level=logging.WARNING)

    from sparkd.bench.learned import BenchWorker, WorkerSettings
    from sparkd.bench.runner import BenchSettings, get_method
    from sparkd.config import resolve_config
    from sparkd.sim.episodes import make_episode
    from sparkd.sim.scenes import make_scene

    settings = BenchSettings(task="vln", latency=args.latency)
    variant = resolve_config().planner.variant  # what the worker's planner process runs
    t0 = time.perf_counter()
    rows = []
    with BenchWorker(WorkerSettings(compute_ahead=not args.no_compute_ahead)) as worker:
        startup = time.perf_counter() - t0
        lo, _ = settings.sim.split_range("test")
        for i in range(args.episodes):
            spec = make_episode("vln", "test", lo + args.seed_offset + i, settings.sim)
            scene = make_scene(spec.scene_kind, spec.scene_seed, settings.sim)
            for name in args.methods.split(","):
                m = get_method(name)
                res = worker.run(
                    spec, name, args.latency, settings.world_settings(m), scene, f"s/{i}/{name}"
                )
                rows.append(
                    {"episode": spec.episode_id, "method": name, "sim_s": res.sim_s,
                     "wall_s": res.wall_s, "x": res.sim_s / res.wall_s, "ticks": res.ticks}
                )  # fmt: skip
    sim = sum(r["sim_s"] for r in rows)
    wall = sum(r["wall_s"] for r in rows)
    out = {
        "latency": args.latency,
        "compute_ahead": not args.no_compute_ahead,
        "planner": variant,
        "startup_s": startup,
        "sim_s": sim,
        "wall_s": wall,
        "speed_x": sim / wall,
        "episodes": rows,
    }
    print(f"{'episode':<22}{'method':<9}{'sim s':>8}{'wall s':>8}{'x real':>8}")
    for r in rows:
        print(
            f"{r['episode']:<22}{r['method']:<9}{r['sim_s']:>8.1f}{r['wall_s']:>8.1f}{r['x']:>8.2f}"
        )
    print(f"planner {variant}, compute-ahead {'off' if args.no_compute_ahead else 'on'}")
    print(f"total: {sim:.1f} sim s / {wall:.1f} wall s = {sim / wall:.2f}x real time "
          f"(start-up {startup:.1f} s, not counted)")  # fmt: skip
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
