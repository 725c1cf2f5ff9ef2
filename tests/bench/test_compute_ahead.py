"""The planner's compute-ahead (`planner.compute_ahead`, on in benchmark workers) is exact.

With it, the planner acks a planning tick at once and finishes the plan while the worker steps its
world; the worker acts on a plan only from the tick after the one it was made in, so every
trajectory must be the same as with the plan finished before the ack. Real component processes,
real zenoh, real ORCA: the same episodes on a worker with it off and one with it on.
"""

from __future__ import annotations

import pytest

pytestmark = pytest.mark.slow

LATENCY = "profile:vila8b_rtx4090"
RUNS = (  # (task, test-split offset, method, latency)
    ("pointnav", 1, "s1", LATENCY),
    ("pointnav", 1, "s1", "zero"),
    ("vln", 0, "stream", LATENCY),
)


def _runs(ahead: bool) -> list[tuple[str, int, int]]:
    from sparkd.bench.learned import BenchWorker, WorkerSettings
    from sparkd.bench.runner import BenchSettings, get_method
    from sparkd.sim.episodes import make_episode
    from sparkd.sim.scenes import make_scene

    out = []
    with BenchWorker(WorkerSettings(compute_ahead=ahead)) as worker:
        for task, offset, method, latency in RUNS:
            settings = BenchSettings(task=task)
            lo, _ = settings.sim.split_range("test")
            spec = make_episode(task, "test", lo + offset, settings.sim)
            scene = make_scene(spec.scene_kind, spec.scene_seed, settings.sim)
            m = get_method(method)
            res = worker.run(
                spec, method, latency, settings.world_settings(m), scene, f"ca/{task}/{latency}"
            )
            out.append((res.trace.hash(), res.ticks, res.plans))
    return out


def test_compute_ahead_changes_no_trajectory() -> None:
    off, on = _runs(False), _runs(True)
    assert all(plans > 10 for _, _, plans in off)  # the planner really steered these runs
    assert on == off
