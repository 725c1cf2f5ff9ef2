"""The benchmark runner: methods × episodes of a split → `results.jsonl` and `summary.json`.

One job is one episode seed: the worker builds the episode and its scene once and runs every
requested method on it (so methods are paired on identical episodes), returning one row per
method. Rows are appended to `DIR/results.jsonl` as they finish; a rerun skips the
(episode_id, method, mode) rows already there. `summary.json` follows DESIGN §8. Methods come
from a registry (`METHODS`) so later issues can add learned planners beside the oracles.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

import sparkd
from sparkd.bench.metrics import aggregate, bootstrap_ci, episode_metrics, paired_bootstrap_diff
from sparkd.clock import WallClock
from sparkd.runtime.control import POINT_METHODS
from sparkd.sim.config import SimSettings
from sparkd.sim.world import World, WorldSettings

log = logging.getLogger(__name__)

SCHEMA_VERSION = "1"


@dataclass(frozen=True)
class MethodSpec:
    """How to run one method: a controller factory `make(world)` with `.plan(world) -> (H,3)`."""

    name: str
    make: Callable[[Any], Any]
    auto_stop: bool = True  # stop once within `stop_radius` of the goal (the oracles' rule)
    privileged: bool = True  # uses the map / true pedestrian state (gray rows in the paper)
    tasks: tuple[str, ...] = ("pointnav", "vln")
    learned: bool = False  # runs through the daemon's reasoner/planner processes (learned.py)


def _oracle(name: str) -> Callable[[Any], Any]:
    def make(world: Any) -> Any:
        from sparkd.sim.controllers import make_controller

        return make_controller(name, world)

    return make


def _no_controller(world: Any) -> Any:
    raise RuntimeError("learned methods run through sparkd.bench.learned, not a controller")


METHODS: dict[str, MethodSpec] = {
    **{n: MethodSpec(n, _oracle(n)) for n in ("pathfollower", "orca", "expert")},
    # s1 knows its point goal, so stopping there is its own (unprivileged) decision; the VLN
    # methods get no goal coordinate: they end by the text "stop" (single) or the time budget.
    **{
        n: MethodSpec(
            n, _no_controller, auto_stop=False, privileged=False, tasks=("vln",), learned=True
        )
        for n in ("stream", "wta", "meanpool", "single")
    },
    **{
        n: MethodSpec(
            n, _no_controller, auto_stop=True, privileged=False, tasks=("pointnav",), learned=True
        )
        for n in POINT_METHODS  # s1 and its critic (s1_random) and route (s1_direct) ablations
    },
}


def get_method(name: str) -> MethodSpec:
    if name not in METHODS:
        import difflib

        near = difflib.get_close_matches(name, METHODS, n=1)
        hint = f"; did you mean {near[0]!r}?" if near else ""
        raise ValueError(f"unknown method {name!r}{hint} (known: {sorted(METHODS)})")
    return METHODS[name]


def default_sim_settings() -> SimSettings:
    """The benchmark's world: `SimSettings()` itself (calibrated on val, see docs/benchmark.md).

    Training data, the daemon's simulator and the benchmark share these defaults.
    """
    return SimSettings()


@dataclass(frozen=True)
class BenchSettings:
    task: str = "pointnav"
    methods: tuple[str, ...] = ("pathfollower", "orca")
    modes: tuple[str, ...] = ("idealized",)
    episodes: int = 100
    split: str = "test"
    seed_offset: int = 0
    workers: int = 1
    planner_period_s: float = 0.1
    stop_radius: float = 0.5  # PointNav oracles' auto-stop distance (m)
    latency: str = "profile:vila8b_rtx4090"  # the realistic mode's model; idealized is zero
    executor: str = "local"
    world: WorldSettings = field(default_factory=WorldSettings)

    @property
    def sim(self) -> SimSettings:
        return self.world.sim

    def latency_of(self, mode: str) -> str:
        return "zero" if mode == "idealized" else self.latency

    def world_settings(self, method: MethodSpec) -> WorldSettings:
        return replace(self.world, auto_stop_radius=self.stop_radius if method.auto_stop else None)


def run_episode(
    spec: Any,
    method: MethodSpec,
    settings: BenchSettings,
    scene: Any = None,
    mode: str = "idealized",
) -> dict[str, Any]:
    """Run `method` on one episode in `mode` → one result row.

    Oracles run in-process and plan instantly (no modelled compute cost, so both modes are the
    same run for them); learned methods run through the runtime's component processes.
    """
    if method.learned:
        return _learned_row(spec, method, settings, scene, mode)
    wall = WallClock()
    w0 = wall.now()
    world = World(spec, settings.world_settings(method), scene=scene)
    controller = method.make(world)
    every = max(round(settings.planner_period_s / world.dt), 1)
    traj = None
    while not world.done:
        if world.steps % every == 0:
            traj = controller.plan(world)
        world.step(traj)
    return _row(spec, method, settings, mode, world, world.trace(), wall.now() - w0)


def _learned_row(
    spec: Any, method: MethodSpec, settings: BenchSettings, scene: Any, mode: str
) -> dict[str, Any]:
    from sparkd.bench.learned import shared_worker

    if scene is None:
        from sparkd.sim.scenes import make_scene

        scene = make_scene(spec.scene_kind, spec.scene_seed, settings.sim)
    worker = shared_worker()
    run_id = f"{spec.episode_id}/{method.name}/{mode}"
    res = worker.run(
        spec, method.name, settings.latency_of(mode), settings.world_settings(method), scene, run_id
    )
    row = _row(spec, method, settings, mode, None, res.trace, res.wall_s, steps=res.ticks)
    row["plans"] = res.plans
    return row


def _row(
    spec: Any,
    method: MethodSpec,
    settings: BenchSettings,
    mode: str,
    world: Any,
    trace: Any,
    wall_s: float,
    steps: int | None = None,
) -> dict[str, Any]:
    n_steps = world.steps if world is not None else int(steps or 0)
    row: dict[str, Any] = {
        "episode_id": str(spec.episode_id),
        "seed": int(spec.seed),
        "task": settings.task,
        "split": settings.split,
        "method": method.name,
        "mode": mode,
        "latency": settings.latency_of(mode),
        **episode_metrics(trace),
        "end_reason": trace.end_reason,
        "steps": n_steps,
        "sim_time_s": round(n_steps * trace.dt, 4),
        "wall_s": round(wall_s, 3),
        "updates": [[round(a, 6), round(b, 6)] for a, b in trace.updates],
        "geodesic_m": float(spec.geodesic_m),
        "path_length_m": round(trace.path_length, 4),
        "ped_contacts": trace.ped_contacts,
        "wall_contacts": trace.wall_contacts,
        "pedestrians": int(trace.ped_xy.shape[1]) if trace.ped_xy.ndim == 3 else 0,
        "trace_hash": trace.hash(),
        "version": sparkd.__version__,
    }
    return {k: (None if isinstance(v, float) and np.isnan(v) else v) for k, v in row.items()}


_EPISODE_CACHE: dict[tuple[str, str, int, str], tuple[Any, Any]] = {}
_EPISODE_CACHE_SIZE = 8


def _episode(settings: BenchSettings, seed: int) -> tuple[Any, Any]:
    """(spec, scene) of one episode seed, cached per process: the jobs of one seed (one per
    method and mode) usually land on the same worker in a row. Scenes are read-only."""
    from sparkd.sim.episodes import make_episode
    from sparkd.sim.scenes import make_scene

    key = (settings.task, settings.split, seed, settings.sim.model_dump_json())
    if key not in _EPISODE_CACHE:
        spec = make_episode(settings.task, settings.split, seed, settings.sim)
        scene = make_scene(spec.scene_kind, spec.scene_seed, settings.sim)
        while len(_EPISODE_CACHE) >= _EPISODE_CACHE_SIZE:
            _EPISODE_CACHE.pop(next(iter(_EPISODE_CACHE)))
        _EPISODE_CACHE[key] = (spec, scene)
    return _EPISODE_CACHE[key]


def _job(args: tuple[BenchSettings, int, tuple[Any, ...]]) -> list[dict[str, Any]]:
    """Runs of one episode seed: the (method, mode) pairs to do on it (a bare name = idealized)."""
    settings, seed, todo = args
    spec, scene = _episode(settings, seed)
    pairs = [(t, "idealized") if isinstance(t, str) else (t[0], t[1]) for t in todo]
    return [run_episode(spec, get_method(m), settings, scene, mode) for m, mode in pairs]


def read_results(path: Path) -> list[dict[str, Any]]:
    if not path.exists():
        return []
    rows = []
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.strip():
            try:
                rows.append(json.loads(line))
            except json.JSONDecodeError:
                log.warning("skipping a torn line in %s", path)
    return rows


def _seeds(settings: BenchSettings) -> list[int]:
    lo, hi = settings.sim.split_range(settings.split)
    first = lo + settings.seed_offset
    if settings.seed_offset < 0 or first + settings.episodes > hi:
        raise ValueError(
            f"{settings.split} split holds seeds [{lo}, {hi}); offset {settings.seed_offset} "
            f"+ {settings.episodes} episodes overflows"
        )
    return list(range(first, first + settings.episodes))


MODES = ("idealized", "realistic")


def validate(settings: BenchSettings) -> None:
    """Unknown methods, modes, task/method mismatches and bad latency specs fail early."""
    from sparkd.clock import LatencyModel

    for m in settings.methods:
        spec = get_method(m)
        if settings.task not in spec.tasks:
            raise ValueError(f"method {m!r} cannot run task {settings.task!r} (only {spec.tasks})")
    for mode in settings.modes:
        if mode not in MODES:
            import difflib

            near = difflib.get_close_matches(mode, MODES, n=1)
            hint = f"; did you mean {near[0]!r}?" if near else ""
            raise ValueError(f"unknown mode {mode!r}{hint} (known: {list(MODES)})")
    if "realistic" in settings.modes:
        model = LatencyModel.from_spec(settings.latency)
        if model.mode == "zero":
            raise ValueError("the realistic mode needs 'measured' or 'profile:NAME', not 'zero'")


def run_bench(
    settings: BenchSettings,
    out: Path,
    progress: bool = True,
    *,
    suite: str | None = None,
    date: str | None = None,
    on_row: Callable[[dict[str, Any]], None] | None = None,
) -> dict[str, Any]:
    """Run (or resume) one task of the benchmark into `out`; returns its summary (also written).

    Finished (episode, method, mode) rows in `out/results.jsonl` are not recomputed.
    """
    from sparkd.bench.executors import map_jobs

    validate(settings)
    out.mkdir(parents=True, exist_ok=True)
    results = out / "results.jsonl"
    seeds = _seeds(settings)
    models = models_in_use(settings.task)
    earlier = [r for r in read_results(results) if r.get("task") == settings.task]
    for key, now in models.items():
        other = {_canonical(key, str(r.get(key, MODEL_DEFAULTS[key]))) for r in earlier} - {now}
        if other:
            raise ValueError(
                f"{results} holds {settings.task} runs made with {key} {sorted(other)}, and this "
                f"run's {key} is {now!r}: resuming would mix them; use another --out"
            )
    done = {(r["seed"], r["method"], r["mode"]) for r in earlier}
    # One job per (seed, method, mode), seed-major: workers balance on single runs (a learned VLN
    # run takes 100× an oracle's), and an interrupted run has finished whole seeds first.
    jobs = [
        (settings, seed, ((m, mode),))
        for seed in seeds
        for m in settings.methods
        for mode in settings.modes
        if (seed, m, mode) not in done
    ]
    total = len(jobs)
    try:
        with results.open("a", encoding="utf-8") as f, _progress(total, progress) as bar:
            for rows in map_jobs(_job, jobs, workers=settings.workers, executor=settings.executor):
                for row in rows:
                    row.update(models)
                    f.write(json.dumps(row) + "\n")
                    bar.update(1)
                    if on_row is not None:
                        on_row(row)
                f.flush()
    finally:
        from sparkd.bench.learned import close_shared_workers

        close_shared_workers()  # the in-process worker's components (workers=1)
    summary = summarize(read_results(results), settings, seeds)
    summary.update(suite=suite, date=date)
    (out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n", encoding="utf-8")
    return summary


MODEL_DEFAULTS = {"planner": "default", "reasoner": "shipped"}  # rows written before the keys


def _canonical(key: str, value: str) -> str:
    """A row's model label as written today: rows before 2026-12-23 name the wide planner
    `default` (its old name), e.g. "default,slot_turn" is "wide,slot_turn"."""
    head, sep, rest = value.partition(",")
    return f"wide{sep}{rest}" if key == "planner" and head == "default" else value


def models_in_use(task: str = "pointnav") -> dict[str, str]:
    """The models the learned methods' processes load for `task`, from the resolved config
    (file and `SPARKD_PLANNER__*` / `SPARKD_REASONER__*` variables). planner: "default", "fast"
    or "checkpoint:PATH", then the shims that are on ("turn", "slot_turn" or "slot_turn:PATH" for
    another intent probe, "slot_recovery"; for pointnav, whose point route alone they change, the layout prior when it
    is on ("wall_lines", or "layout_prior" / "layout_prior:PATH" for the learned one) and
    "walker_memory"; for the other tasks "slot_walker_memory"), comma-separated; reasoner: "shipped", or the checkpoints that replace the shipped ones
    ("vlm:PATH", "hf:PATH", "bridge:PATH", "meanpool:PATH", "front_end:seek", "detector:PATH",
    "seek_size_check", "seek_turn_clamp_deg:DEG", "seek_room_net" or "seek_room_net:PATH",
    "seek_room_extents" or "seek_room_extents:PATH", "seek_extents_hold",
    "seek_route_memory", "seek_wall_lines", "seek_frontier_gain:G", "seek_frontier_hold_m:M",
    comma-separated)."""
    from sparkd.config import resolve_config

    cfg = resolve_config()
    p, r = cfg.planner, cfg.reasoner
    parts = []
    if r.model_path is not None:
        parts.append(f"{'hf' if r.backend == 'hf' else 'vlm'}:{r.model_path}")
    if r.bridge_checkpoint is not None:
        parts.append(f"bridge:{r.bridge_checkpoint}")
    if r.meanpool_checkpoint is not None:
        parts.append(f"meanpool:{r.meanpool_checkpoint}")
    if r.front_end != "vlm":
        parts.append(f"front_end:{r.front_end}")
        if r.detector_checkpoint is not None:
            parts.append(f"detector:{r.detector_checkpoint}")
        if r.seek_size_check:
            parts.append("seek_size_check")
        if r.seek_turn_clamp_deg is not None:
            parts.append(f"seek_turn_clamp_deg:{r.seek_turn_clamp_deg:g}")
        if r.seek_room_net:
            path = r.room_net_checkpoint
            parts.append("seek_room_net" if path is None else f"seek_room_net:{path}")
        if r.seek_room_extents:
            path = r.room_net_checkpoint
            parts.append("seek_room_extents" if path is None else f"seek_room_extents:{path}")
            if r.seek_extents_hold:
                parts.append("seek_extents_hold")
        parts += [k for k in ("seek_route_memory", "seek_wall_lines") if getattr(r, k)]
        if r.seek_frontier_gain > 0:
            parts.append(f"seek_frontier_gain:{r.seek_frontier_gain:g}")
        if r.seek_frontier_hold_m > 0:
            parts.append(f"seek_frontier_hold_m:{r.seek_frontier_hold_m:g}")
    planner = [f"checkpoint:{p.checkpoint}" if p.checkpoint is not None else p.variant]
    if p.turn:
        planner.append("turn")
    if p.slot_turn:
        probe = p.intent_checkpoint
        planner.append("slot_turn" if probe is None else f"slot_turn:{probe}")
    if p.slot_recovery:
        planner.append("slot_recovery")
    if task == "pointnav" and p.route:  # what the point route runs beside the planner
        if p.layout_cost > 0 or p.layout_block_p is not None:  # the layout prior is on
            if p.layout_source == "wall_lines":
                planner.append("wall_lines")
            else:
                path = p.layout_checkpoint
                planner.append("layout_prior" if path is None else f"layout_prior:{path}")
        if p.walker_memory:
            planner.append("walker_memory")
    if task != "pointnav" and p.slot_walker_memory:  # slot goals: what it changes
        planner.append("slot_walker_memory")
    return {"planner": ",".join(planner), "reasoner": ",".join(parts) or "shipped"}


class _NoBar:
    def update(self, n: int) -> None:
        pass

    def __enter__(self) -> _NoBar:
        return self

    def __exit__(self, *exc: object) -> None:
        pass


def _progress(total: int, enabled: bool) -> Any:
    if not enabled:
        return _NoBar()
    from tqdm import tqdm

    return tqdm(total=total, desc="bench", unit="ep", leave=False)


def summarize(
    rows: Sequence[dict[str, Any]], settings: BenchSettings, seeds: Sequence[int]
) -> dict[str, Any]:
    """DESIGN §8 summary of the rows of this run's seeds, with paired CIs against the first method."""
    wanted = set(seeds)
    rows = [r for r in rows if r.get("task") == settings.task and r["seed"] in wanted]
    cells = []
    by_method: dict[tuple[str, str], dict[int, dict[str, Any]]] = {}
    for m in settings.methods:
        for mode in settings.modes:
            mine = {r["seed"]: r for r in rows if r["method"] == m and r["mode"] == mode}
            by_method[(m, mode)] = mine
            vals = [{k: (np.nan if v is None else v) for k, v in r.items()} for r in mine.values()]
            agg = aggregate(vals)
            cells.append(
                {
                    "task": settings.task,
                    "method": m,
                    "mode": mode,
                    "latency": settings.latency_of(mode),
                    "episodes": len(mine),
                    "split": settings.split,
                    "seeds": [min(seeds), max(seeds)] if seeds else [],
                    "privileged": METHODS[m].privileged if m in METHODS else False,
                    **{k: _num(agg[k]) for k in ("SR", "NE", "SPL", "PSC", "Col", "AvgD")},
                    **{k: _num(agg[k]) for k in ("lat_avg", "lat_max", "disp_avg", "disp_max")},
                    "ci95": {
                        k: [_num(x) for x in bootstrap_ci([r[k] for r in mine.values()])]
                        for k in ("SR", "SPL", "Col")
                    },
                }
            )
    paired = []
    base = settings.methods[0]
    for mode in settings.modes:
        for m in settings.methods[1:]:
            a, b = by_method[(m, mode)], by_method[(base, mode)]
            common = sorted(set(a) & set(b))
            for k in ("SR", "SPL", "Col"):
                d = paired_bootstrap_diff([a[s][k] for s in common], [b[s][k] for s in common])
                paired.append(
                    {
                        "a": m,
                        "b": base,
                        "mode": mode,
                        "metric": k,
                        "episodes": len(common),
                        **{x: _num(v) for x, v in d.items()},
                    }
                )
    return {
        "version": sparkd.__version__,
        "schema": SCHEMA_VERSION,
        "cells": cells,
        "paired": paired,
    }


def _num(x: float) -> float | None:
    return None if x is None or not np.isfinite(x) else round(float(x), 4)


def settings_with(base: BenchSettings, **overrides: Any) -> BenchSettings:
    return replace(base, **{k: v for k, v in overrides.items() if v is not None})
