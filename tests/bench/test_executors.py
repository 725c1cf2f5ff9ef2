"""map_jobs on the in-process, process-pool and ray executors: same results, any order."""

from __future__ import annotations

import importlib.util
import zlib
from typing import Any

import pytest

from sparkd.bench.executors import ExecutorError, WorkerDied, map_jobs, pool_scope

HAS_RAY = importlib.util.find_spec("ray") is not None

# Fields that measure wall time or the software build, not the episode's outcome.
TIMING_FIELDS = {"wall_s", "compute_s", "version"}


def square_plus_seed(job: tuple[int, int]) -> dict[str, int]:
    seed, x = job
    return {"seed": seed, "value": x * x + seed}


def _jobs(n: int) -> list[tuple[int, int]]:
    return [(s, 3 * s + 1) for s in range(n)]


def _by_seed(results: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return sorted(results, key=lambda r: (r["seed"], r.get("method", "")))


def test_local_in_process_and_pool_agree() -> None:
    jobs = _jobs(5)
    serial = list(map_jobs(square_plus_seed, jobs, workers=1))
    assert serial == [square_plus_seed(j) for j in jobs]  # in-process keeps job order
    pooled = list(map_jobs(square_plus_seed, jobs, workers=2))
    assert _by_seed(pooled) == serial


def worker_pid(job: int) -> tuple[int, int]:
    import os
    import time

    time.sleep(0.05)  # long enough that both workers take jobs
    return job, os.getpid()


def test_pool_scope_reuses_one_pool_across_calls() -> None:
    import os

    with pool_scope():
        first = dict(map_jobs(worker_pid, range(6), workers=2))
        second = dict(map_jobs(worker_pid, range(6, 8), workers=2))
        single = dict(map_jobs(worker_pid, [8], workers=2))
    assert sorted(first) == list(range(6)) and sorted(second) == [6, 7]
    pids = set(first.values())
    assert os.getpid() not in pids and len(pids) <= 2
    assert set(second.values()) <= pids and set(single.values()) <= pids  # same processes
    for pid in pids:  # and they are gone once the scope ends
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)
    outside = dict(map_jobs(worker_pid, range(4), workers=2))
    assert not set(outside.values()) & pids  # a fresh pool outside any scope


def exit_on_three(job: int) -> int:
    import os
    import time

    if job == 3:
        os._exit(7)  # as a worker killed by the OOM killer or a native crash: no exception
    time.sleep(0.05)
    return job


def test_a_dead_worker_is_an_error_not_a_hang() -> None:
    """A worker that dies mid-job fails the map (multiprocessing.Pool would wait forever for the
    lost job); inside a scope the broken pool is dropped and the next call gets a working one."""
    import threading

    outcome: dict[str, Any] = {}

    def consume() -> None:
        with pool_scope():
            got: list[int] = []
            try:
                for r in map_jobs(exit_on_three, range(8), workers=2):
                    got.append(r)
            except WorkerDied as exc:
                outcome["error"] = exc
            outcome["got"] = got
            outcome["after"] = sorted(map_jobs(exit_on_three, [0, 1, 2], workers=2))

    t = threading.Thread(target=consume, daemon=True)
    t.start()
    t.join(120.0)
    assert not t.is_alive(), "map_jobs hung on a dead worker"
    assert isinstance(outcome.get("error"), WorkerDied)
    assert isinstance(outcome["error"], ExecutorError)  # the CLI reports it as a clear error
    assert 3 not in outcome["got"] and len(outcome["got"]) < 8
    assert outcome["after"] == [0, 1, 2]


def test_bad_arguments_are_explained() -> None:
    with pytest.raises(ExecutorError, match="did you mean 'ray'"):
        map_jobs(square_plus_seed, _jobs(1), workers=1, executor="rya")
    with pytest.raises(ValueError, match="workers must be >= 1"):
        map_jobs(square_plus_seed, _jobs(1), workers=0)


def test_empty_job_list_yields_nothing() -> None:
    assert list(map_jobs(square_plus_seed, [], workers=2)) == []


def test_ray_missing_gives_install_hint(monkeypatch: pytest.MonkeyPatch) -> None:
    import builtins

    real_import = builtins.__import__

    def no_ray(name: str, *args: Any, **kwargs: Any) -> Any:
        if name == "ray" or name.startswith("ray."):
            raise ImportError("No module named 'ray'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_ray)
    with pytest.raises(ExecutorError, match=r"pip install sparkd\[cluster\]"):
        list(map_jobs(square_plus_seed, _jobs(2), workers=1, executor="ray"))


def _oracle_jobs() -> list[Any] | None:
    try:
        from sparkd.bench.runner import BenchSettings, _job
    except ImportError:
        return None
    lo = 200_000  # first seed of the test split
    settings = BenchSettings(task="pointnav", methods=("pathfollower",), episodes=2)
    return [_job, [(settings, lo + i, ("pathfollower",)) for i in range(2)]]


def _strip_timing(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{k: v for k, v in r.items() if k not in TIMING_FIELDS} for r in rows]


@pytest.mark.skipif(not HAS_RAY, reason="ray not installed (pip install sparkd[cluster])")
def test_ray_local_cluster_matches_local() -> None:
    """One private 2-CPU ray cluster for both checks, so the test pays ray's start-up once."""
    import ray

    assert not ray.is_initialized()
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        # Ray workers cannot import this test module, so the deterministic function is a
        # stdlib one; the oracle episodes below exercise a real sparkd job.
        jobs = [f"episode-{i}".encode() for i in range(6)]
        local = list(map_jobs(zlib.crc32, jobs, workers=1))
        remote = list(map_jobs(zlib.crc32, jobs, workers=2, executor="ray"))
        assert sorted(remote) == sorted(local) and len(set(local)) == 6
        assert ray.is_initialized()  # map_jobs leaves a cluster it did not start running

        oracle = _oracle_jobs()
        if oracle is not None:
            fn, ojobs = oracle
            local_rows = [r for rows in map_jobs(fn, ojobs, workers=1) for r in rows]
            ray_rows = [r for rows in map_jobs(fn, ojobs, workers=2, executor="ray") for r in rows]
            assert len(local_rows) == 2
            assert _by_seed(_strip_timing(ray_rows)) == _by_seed(_strip_timing(local_rows))

        # A learned method: its reasoner/planner processes start inside the ray worker.
        from sparkd.bench.learned import close_shared_workers
        from sparkd.bench.runner import BenchSettings, _job

        vln = BenchSettings(task="vln", methods=("stream",), modes=("realistic",), episodes=1)
        ljobs = [(vln, 200_000, (("stream", "realistic"),))]
        try:
            local_l = [r for rows in map_jobs(_job, ljobs, workers=1) for r in rows]
        finally:
            close_shared_workers()
        ray_l = [r for rows in map_jobs(_job, ljobs, workers=2, executor="ray") for r in rows]
        assert len(local_l) == 1 and local_l[0]["plans"] > 0
        assert _strip_timing(ray_l) == _strip_timing(local_l)
    finally:
        ray.shutdown()
    assert not ray.is_initialized()


def test_pool_workers_die_with_a_killed_benchmark() -> None:
    """A `sparkd bench` killed mid-run (here SIGKILL, no cleanup at all) takes its workers along."""
    import signal
    import subprocess
    import sys
    import time

    import psutil

    code = (
        "import time\n"
        "from sparkd.bench.executors import map_jobs\n"
        "for _ in map_jobs(time.sleep, [60.0] * 4, workers=2):\n"
        "    pass\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", code])
    try:
        parent = psutil.Process(proc.pid)
        deadline = time.monotonic() + 60.0
        workers: list[psutil.Process] = []
        while time.monotonic() < deadline and len(workers) < 2:
            time.sleep(0.2)
            workers = [
                c for c in parent.children() if "spawn_main" in " ".join(c.cmdline()) and
                "resource_tracker" not in " ".join(c.cmdline())
            ]  # fmt: skip
        assert len(workers) == 2, "the pool never started"
        proc.send_signal(signal.SIGKILL)
        proc.wait(10)
        _, alive = psutil.wait_procs(workers, timeout=10.0)
        assert not alive, f"workers outlived the benchmark: {[p.pid for p in alive]}"
    finally:
        if proc.poll() is None:
            proc.kill()
