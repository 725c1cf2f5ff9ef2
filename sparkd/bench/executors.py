"""Executors for benchmark jobs: map a picklable function over jobs on local processes or on ray.

`map_jobs(fn, jobs, workers=..., executor="local" | "ray")` yields results as they finish (in no
particular order), so the caller can append each finished episode to `results.jsonl` at once. A job
is a plain value (for the runner: settings, seed, methods); a deterministic `fn` gives identical
results on either executor, so a run can move between a laptop and a cluster without changing its
numbers. Python objects travel to workers by the executor's own serialization (multiprocessing's,
ray's) — that is process plumbing, not sparkd's wire, which stays msgpack.

`ray` is an optional dependency (`pip install sparkd[cluster]`) imported only when asked for.
"""

from __future__ import annotations

import contextlib
import ctypes
import logging
import multiprocessing as mp
import os
import signal
import sys
from collections.abc import Callable, Iterable, Iterator
from typing import Any, Literal, TypeVar

log = logging.getLogger(__name__)

J = TypeVar("J")
R = TypeVar("R")

Executor = Literal["local", "ray"]
EXECUTORS: tuple[str, ...] = ("local", "ray")


class ExecutorError(RuntimeError):
    """The executor could not be started (unknown name, ray missing, bad cluster address)."""


class WorkerDied(ExecutorError):
    """A local worker process died while it ran a job; the jobs not yet finished are lost."""


def map_jobs(
    fn: Callable[[J], R],
    jobs: Iterable[J],
    *,
    workers: int,
    executor: str = "local",
    address: str | None = None,
) -> Iterator[R]:
    """Run `fn(job)` for every job and yield each result as soon as it is ready (order-free).

    `local`: `workers <= 1` (or a single job) runs in-process, else a spawn-context process pool.
    `ray`: connects to `address` (e.g. "auto" or "ray://head:10001") or starts a private local
    cluster with `num_cpus=workers`; at most `workers` tasks are in flight at a time.
    `fn` must be importable by name (a module-level function) for either pool.
    """
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    if executor not in EXECUTORS:
        import difflib

        near = difflib.get_close_matches(executor, EXECUTORS, n=1)
        hint = f"; did you mean {near[0]!r}?" if near else ""
        raise ExecutorError(f"unknown executor {executor!r}{hint} (known: {list(EXECUTORS)})")
    job_list = list(jobs)
    if executor == "ray":
        return _map_ray(fn, job_list, workers, address)
    return _map_local(fn, job_list, workers)


def _die_with_parent(parent: int) -> None:
    """Pool worker initializer: SIGTERM this worker when the benchmark process dies, however it
    dies (Linux PR_SET_PDEATHSIG; the worker's own components follow it the same way), and exit
    now if it is already gone. Without it a killed `sparkd bench` left its workers running."""
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM, 0, 0, 0)  # PDEATHSIG
    if os.getppid() != parent:
        os._exit(0)


_SCOPED_POOLS: dict[int, Any] | None = None  # worker count -> pool, inside `pool_scope()`


@contextlib.contextmanager
def pool_scope() -> Iterator[None]:
    """Inside it, `map_jobs(executor="local")` keeps its process pool and reuses it across calls
    (one per worker count): the tasks of a suite share workers, so each worker starts its model
    processes once. On leaving, the pools are terminated (their workers' components follow them,
    see `_die_with_parent`). Nested scopes share the outermost one."""
    global _SCOPED_POOLS
    if _SCOPED_POOLS is not None:
        yield
        return
    _SCOPED_POOLS = {}
    try:
        yield
    finally:
        pools, _SCOPED_POOLS = _SCOPED_POOLS, None
        for pool in pools.values():
            _close_pool(pool)


def _new_pool(workers: int) -> Any:
    from concurrent.futures import ProcessPoolExecutor

    # spawn, not fork: workers start clean (no inherited zenoh sessions, threads or torch state).
    # An executor, not `multiprocessing.Pool`: when a worker dies (killed, out of memory, a crash
    # in native code), a Pool silently replaces it and waits forever for the lost job; the
    # executor fails every pending job with BrokenProcessPool, which `_run_on` turns into an error.
    return ProcessPoolExecutor(
        workers,
        mp_context=mp.get_context("spawn"),
        initializer=_die_with_parent,
        initargs=(os.getpid(),),
    )


def _close_pool(pool: Any) -> None:
    """Stop a pool now: cancel what has not started, terminate its workers (a running episode
    is abandoned, as `Pool.terminate` did) and reap them."""
    procs = list((getattr(pool, "_processes", None) or {}).values())  # no public API before 3.14
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in procs:
        proc.terminate()
    for proc in procs:
        proc.join(10.0)


def _run_on(pool: Any, fn: Callable[[J], R], jobs: list[J]) -> Iterator[R]:
    from concurrent.futures import as_completed
    from concurrent.futures.process import BrokenProcessPool

    futures = [pool.submit(fn, job) for job in jobs]
    try:
        for fut in as_completed(futures):
            yield fut.result()
    except BrokenProcessPool as exc:
        raise WorkerDied(
            f"a worker process died while running a job ({len(jobs)} submitted): killed, out of "
            "memory or crashed. Results yielded before this are kept (`sparkd bench` has written "
            "them to results.jsonl, and a rerun with the same --out resumes after them)."
        ) from exc
    finally:
        for fut in futures:
            fut.cancel()


def _map_local(fn: Callable[[J], R], jobs: list[J], workers: int) -> Iterator[R]:
    if workers <= 1 or (len(jobs) <= 1 and _SCOPED_POOLS is None):
        for job in jobs:
            yield fn(job)
        return
    if _SCOPED_POOLS is not None:
        if workers not in _SCOPED_POOLS:
            _SCOPED_POOLS[workers] = _new_pool(workers)
        try:
            yield from _run_on(_SCOPED_POOLS[workers], fn, jobs)
        except WorkerDied:
            _close_pool(_SCOPED_POOLS.pop(workers))  # broken: a later call starts a fresh one
            raise
        return
    pool = _new_pool(min(workers, len(jobs)))
    try:
        yield from _run_on(pool, fn, jobs)
    finally:
        _close_pool(pool)


def _import_ray() -> Any:
    try:
        import ray
    except ImportError as exc:
        raise ExecutorError(
            "executor 'ray' needs the ray package: pip install sparkd[cluster]"
        ) from exc
    return ray


def _call(fn: Callable[[J], R], job: J) -> R:
    """Ray task body: `ray.remote` wraps only Python functions, this also runs builtins/partials."""
    return fn(job)


def _map_ray(fn: Callable[[J], R], jobs: list[J], workers: int, address: str | None) -> Iterator[R]:
    ray = _import_ray()
    if not jobs:
        return
    started_here = not ray.is_initialized()
    if started_here:
        init: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False}
        if address is None:
            init["num_cpus"] = workers
        else:
            init["address"] = address
        try:
            ray.init(**init)
        except ConnectionError as exc:
            raise ExecutorError(f"cannot reach the ray cluster at {address!r}: {exc}") from exc
    try:
        remote = ray.remote(num_cpus=1)(_call)
        pending = iter(jobs)
        in_flight: list[Any] = []
        # Bounded submission: a 10 000-episode suite does not put 10 000 tasks in ray's queue.
        for job in pending:
            in_flight.append(remote.remote(fn, job))
            if len(in_flight) >= workers:
                break
        while in_flight:
            done, in_flight = ray.wait(in_flight, num_returns=1)
            for ref in done:
                yield ray.get(ref)
            for job in pending:
                in_flight.append(remote.remote(fn, job))
                break
    finally:
        if started_here:
            ray.shutdown()
