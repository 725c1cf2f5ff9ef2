"""`sparkd bench`: run the benchmark (a suite, or one task's methods) and write every artifact.

Heavy imports (the simulator, numpy work) happen inside `run`, so `sparkd --help` stays fast.
A rerun into the same `--out` resumes: finished (episode, method, mode) rows are skipped. Writes
`results.jsonl`, `summary.json` (DESIGN §8, plus suite and date), `report.md`, `radar.png`,
`staleness.png` and a few top-down trajectory pictures (`topdown/`). Prints the realistic
runs' speed against real time (sim seconds / wall seconds of the learned episodes).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import os
import sys
from pathlib import Path
from typing import Any

TOPDOWN_PICTURES = 4


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = subparsers.add_parser("bench", help="run the dynamic social-navigation benchmark")
    p.add_argument("--suite", help="quick | standard | full, or a suite YAML path")
    p.add_argument("--task", choices=("pointnav", "vln"), help="one task (default pointnav)")
    p.add_argument("--methods", help="comma-separated method names (default pathfollower,orca)")
    p.add_argument("--modes", help="comma-separated: idealized,realistic (default idealized)")
    p.add_argument(
        "--latency", help="realistic mode's model: measured[*S] | profile:NAME (idealized = zero)"
    )
    p.add_argument("--episodes", type=int, help="episodes per cell (default: suite's, else 100)")
    p.add_argument("--split", choices=("train", "val", "test"), help="default test")
    p.add_argument("--seed-offset", type=int, help="first episode seed inside the split")
    p.add_argument("--workers", type=int, help="worker processes")
    p.add_argument("--executor", choices=("local", "ray"), help="default local")
    p.add_argument("--out", type=Path, default=Path("bench_out"), help="output directory")
    p.add_argument("--json", action="store_true", help="print summary.json to stdout")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    p.add_argument(
        "--front-end",
        choices=("vlm", "seek"),
        help="who says the reasoner's answer (sets SPARKD_REASONER__FRONT_END for the worker "
        "processes): vlm, its own decoding (default); seek, the detector + search front-end, "
        "teacher-forced through the VLM (docs/models.md)",
    )
    p.set_defaults(func=run)


def _csv(text: str | None) -> tuple[str, ...] | None:
    return None if text is None else tuple(x.strip() for x in text.split(",") if x.strip())


def plan_runs(args: argparse.Namespace) -> tuple[str | None, list[Any]]:
    """(suite name, one `BenchSettings` per task) from the suite and the flags overriding it."""
    from sparkd.bench.runner import BenchSettings, settings_with
    from sparkd.bench.suites import load_suite

    over = {
        "modes": _csv(args.modes),
        "latency": args.latency,
        "episodes": args.episodes,
        "split": args.split,
        "seed_offset": args.seed_offset,
        "workers": None if args.workers is None else max(args.workers, 1),
        "executor": args.executor,
    }
    methods = _csv(args.methods)
    if args.suite:
        suite = load_suite(args.suite)
        tasks = [t for t, _ in suite.tasks if args.task in (None, t)]
        if not tasks:
            raise ValueError(f"suite {suite.name!r} has no task {args.task!r}")
        runs = []
        for t in tasks:
            base = suite.bench_settings(t)
            runs.append(settings_with(base, methods=methods, **over))
        return suite.name, runs
    base = BenchSettings(task=args.task or "pointnav")
    return None, [settings_with(base, methods=methods, **over)]


def run(args: argparse.Namespace) -> int:
    from sparkd.bench.executors import ExecutorError, pool_scope
    from sparkd.clock import WallClock

    wall = WallClock()
    t0 = wall.now()
    if args.front_end is not None:  # read by the config of every worker and of `models_in_use`
        os.environ["SPARKD_REASONER__FRONT_END"] = args.front_end
    try:
        suite, runs = plan_runs(args)
        date = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
        new_rows: list[dict[str, Any]] = []
        summaries = []
        with pool_scope():  # the tasks of a suite share one pool: models load once per worker
            for settings in runs:
                summaries.append(
                    _run_task(settings, args, suite=suite, date=date, on_row=new_rows.append)
                )
    except (ValueError, ExecutorError) as exc:
        print(f"sparkd bench: error: {exc}", file=sys.stderr)
        return 2
    summary = _merge(summaries, suite, date)
    out: Path = args.out
    (out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n", encoding="utf-8")
    written = _artifacts(out, summary, figures=not args.no_figures)
    speed = realistic_speed(new_rows)
    if args.json:
        print(json.dumps(summary))
    else:
        _table(summary)
        if speed is not None:
            print(
                f"realistic speed: {speed['x']:.2f}x real time per worker "
                f"({speed['sim_s']:.1f} sim s in {speed['wall_s']:.1f} wall s, "
                f"{speed['episodes']} learned episodes)"
            )
        print(f"wall time {wall.now() - t0:.1f} s; wrote " + ", ".join(str(p) for p in written))
    return 0


def _run_task(settings: Any, args: argparse.Namespace, **kw: Any) -> dict[str, Any]:
    from sparkd.bench.runner import run_bench

    return run_bench(settings, args.out, progress=not args.no_progress, **kw)


def _merge(summaries: list[dict[str, Any]], suite: str | None, date: str) -> dict[str, Any]:
    import sparkd
    from sparkd.bench.runner import SCHEMA_VERSION

    return {
        "version": sparkd.__version__,
        "schema": SCHEMA_VERSION,
        "suite": suite,
        "date": date,
        "cells": [c for s in summaries for c in s["cells"]],
        "paired": [dict(p, task=c) for s in summaries for p, c in _tagged(s)],
    }


def _tagged(summary: dict[str, Any]) -> list[tuple[dict[str, Any], str]]:
    task = summary["cells"][0]["task"] if summary["cells"] else ""
    return [(p, task) for p in summary.get("paired", [])]


def _artifacts(out: Path, summary: dict[str, Any], figures: bool) -> list[Path]:
    from sparkd.bench.report import write_report
    from sparkd.bench.runner import read_results

    tasks = {c["task"] for c in summary["cells"]}
    rows = [r for r in read_results(out / "results.jsonl") if r.get("task") in tasks]
    written = [out / "results.jsonl", out / "summary.json", write_report(out, summary, rows)]
    if figures:
        from sparkd.bench.figures import write_figures

        written += write_figures(out, summary, rows)
        written += topdown_pictures(out, rows)
    return written


def topdown_pictures(out: Path, rows: list[dict[str, Any]]) -> list[Path]:
    """Top-down pictures of the first episode seed per task, for up to 4 methods (realistic
    first), replayed deterministically: oracles in-process, learned ones from their rows' trace
    is not stored, so learned episodes are re-planned only when the oracles cannot show them."""
    from sparkd.bench.plots import plot_topdown
    from sparkd.bench.runner import BenchSettings, get_method
    from sparkd.sim.episodes import make_episode
    from sparkd.sim.scenes import make_scene
    from sparkd.sim.world import World

    written: list[Path] = []
    by_task: dict[str, list[dict[str, Any]]] = {}
    for r in rows:
        if not get_method(str(r["method"])).learned:
            by_task.setdefault(str(r["task"]), []).append(r)
    for task, task_rows in sorted(by_task.items()):
        first = min(task_rows, key=lambda r: int(r["seed"]))
        settings = BenchSettings(task=task, split=str(first.get("split", "test")))
        spec = make_episode(task, settings.split, int(first["seed"]), settings.sim)
        scene = make_scene(spec.scene_kind, spec.scene_seed, settings.sim)
        for name in sorted({str(r["method"]) for r in task_rows})[:TOPDOWN_PICTURES]:
            m = get_method(name)
            world = World(spec, settings.world_settings(m), scene=scene)
            ctl = m.make(world)
            traj = None
            while not world.done:
                if world.steps % 2 == 0:
                    traj = ctl.plan(world)
                world.step(traj)
            path = out / "topdown" / f"{task}_{spec.episode_id}_{name}.png"
            title = f"{spec.episode_id} ({spec.scene_kind}) — {name}"
            written.append(plot_topdown(scene, world.trace(), spec.reference_path, path, title))
    return written


def realistic_speed(rows: list[dict[str, Any]]) -> dict[str, Any] | None:
    """Sim seconds per wall second over the learned realistic episodes run now (None if none)."""
    mine = [r for r in rows if r.get("mode") == "realistic" and r.get("plans") is not None]
    wall = sum(float(r.get("wall_s") or 0.0) for r in mine)
    if not mine or wall <= 0:
        return None
    sim = sum(float(r["sim_time_s"]) for r in mine)
    return {"x": sim / wall, "sim_s": sim, "wall_s": wall, "episodes": len(mine)}


def _table(summary: dict[str, Any]) -> None:
    cols = ("SR", "SPL", "NE", "PSC", "Col", "AvgD", "lat_avg", "disp_avg")
    head = f"{'task':<9}{'method':<13}{'mode':<11}{'eps':>4}" + "".join(f"{c:>9}" for c in cols)
    print(head + "   SR 95% CI")
    for c in summary["cells"]:
        vals = "".join(f"{'-' if c[k] is None else format(c[k], '.2f'):>9}" for k in cols)
        lo, hi = c["ci95"]["SR"]
        ci = "-" if lo is None else f"[{lo:.1f}, {hi:.1f}]"
        print(f"{c['task']:<9}{c['method']:<13}{c['mode']:<11}{c['episodes']:>4}{vals}   {ci}")
