"""Process supervisor: spawns the daemon's component processes, watches them, restarts them.

Each component is a child process (`python -m sparkd.runtime.<name>`) in its own process group, so
a signal for the daemon never reaches it half-way and `killpg` removes anything it started. The
child side (`sparkd.runtime.component`) asks the kernel for SIGTERM when the daemon dies
(PR_SET_PDEATHSIG), so even a `kill -9` of the daemon leaves no orphans. A child that exits is
restarted with exponential backoff (reset after it has stayed up for `stable_s`); one whose
heartbeat stops for `heartbeat_timeout_s` is killed and restarted the same way. Every background
task lives in the supervisor's own `asyncio.TaskGroup`.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import os
import signal
import sys
from collections.abc import Callable, Coroutine, Mapping, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from types import TracebackType
from typing import Any, Self

from sparkd.clock import Clock

log = logging.getLogger(__name__)


class ProcState(StrEnum):
    STARTING = "starting"  # spawned, no heartbeat yet
    RUNNING = "running"  # heartbeat seen
    BACKOFF = "backoff"  # exited, waiting to restart
    EXITED = "exited"  # exited and not to be restarted (one-shot, e.g. an episode simulator)
    STOPPED = "stopped"  # stopped on request


@dataclass(frozen=True)
class ProcessSpec:
    """What to run. `argv` without the interpreter: `("-m", "sparkd.runtime.planner", ...)`."""

    name: str
    argv: Sequence[str]
    env: Mapping[str, str] = field(default_factory=dict)
    restart: bool = True


@dataclass(frozen=True)
class ProcessInfo:
    name: str
    pid: int | None
    state: str
    restarts: int
    last_heartbeat: float | None  # clock time of the last heartbeat
    alive: bool  # liveliness token present
    exit_code: int | None
    started_at: float | None
    # the last line the child wrote to stderr before it last exited with an error (for a
    # Python child: the exception), so a crash loop says why without reading the daemon's log
    last_error: str | None = None


class ManagedProcess:
    """One supervised child and its bookkeeping (touched only from the supervisor's loop)."""

    def __init__(self, spec: ProcessSpec) -> None:
        self.spec = spec
        self.proc: asyncio.subprocess.Process | None = None
        self.state = ProcState.STARTING
        self.restarts = 0
        self.last_heartbeat: float | None = None
        self.alive = False
        self.exit_code: int | None = None
        self.started_at: float | None = None
        self.stopping = False
        self.exited = asyncio.Event()  # set when the process has stopped for good
        self.last_error: str | None = None
        self.last_line: str | None = None  # of the running child's stderr

    @property
    def pid(self) -> int | None:
        return self.proc.pid if self.proc is not None and self.proc.returncode is None else None

    def info(self) -> ProcessInfo:
        return ProcessInfo(
            name=self.spec.name,
            pid=self.pid,
            state=str(self.state),
            restarts=self.restarts,
            last_heartbeat=self.last_heartbeat,
            alive=self.alive,
            exit_code=self.exit_code,
            started_at=self.started_at,
            last_error=self.last_error,
        )


class Supervisor:
    """Async context manager owning the children; leaving it stops them all (≤ stop_timeout_s)."""

    def __init__(
        self,
        clock: Clock,
        *,
        backoff_initial_s: float = 0.2,
        backoff_max_s: float = 5.0,
        stable_s: float = 10.0,
        heartbeat_timeout_s: float = 15.0,
        stop_timeout_s: float = 3.0,
        on_restart: Callable[[str], None] | None = None,
        on_exit: Callable[[str, int | None], None] | None = None,
    ) -> None:
        self._clock = clock
        self._backoff_initial = backoff_initial_s
        self._backoff_max = backoff_max_s
        self._stable_s = stable_s
        self._hb_timeout = heartbeat_timeout_s
        self._stop_timeout = stop_timeout_s
        self._on_restart = on_restart
        self._on_exit = on_exit
        self._procs: dict[str, ManagedProcess] = {}
        self._tg: asyncio.TaskGroup | None = None
        self._tasks: set[asyncio.Task[None]] = set()
        self._closing = False

    async def __aenter__(self) -> Self:
        self._tg = asyncio.TaskGroup()
        await self._tg.__aenter__()
        self._spawn_task(self._watchdog(), "supervisor-watchdog")
        return self

    def _spawn_task(self, coro: Coroutine[Any, Any, None], name: str) -> None:
        assert self._tg is not None
        task = self._tg.create_task(coro, name=name)
        self._tasks.add(task)
        task.add_done_callback(self._tasks.discard)

    async def __aexit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        assert self._tg is not None
        try:
            await self.stop_all()
        finally:
            self._closing = True
            for task in list(self._tasks):
                task.cancel()
            await self._tg.__aexit__(exc_type, exc, tb)
            self._tg = None

    # -- control -------------------------------------------------------------------------

    def start(self, spec: ProcessSpec) -> ManagedProcess:
        """Start supervising `spec` (replacing a stopped/exited process of the same name)."""
        if self._tg is None:
            raise RuntimeError("Supervisor used outside its `async with` block")
        old = self._procs.get(spec.name)
        if old is not None and not old.exited.is_set():
            raise ValueError(f"process {spec.name!r} is already supervised")
        mp = ManagedProcess(spec)
        self._procs[spec.name] = mp
        self._spawn_task(self._run(mp), f"supervise-{spec.name}")
        return mp

    async def stop(self, name: str) -> None:
        mp = self._procs.get(name)
        if mp is None:
            return
        mp.stopping = True
        await self._terminate(mp)
        await mp.exited.wait()

    async def stop_all(self) -> None:
        for mp in self._procs.values():
            mp.stopping = True
        await asyncio.gather(*(self._terminate(mp) for mp in self._procs.values()))
        await asyncio.gather(*(mp.exited.wait() for mp in self._procs.values()))

    def heartbeat(self, name: str) -> None:
        mp = self._procs.get(name)
        if mp is not None and mp.pid is not None:
            mp.last_heartbeat = self._clock.now()
            if mp.state == ProcState.STARTING:
                mp.state = ProcState.RUNNING

    def set_alive(self, name: str, alive: bool) -> None:
        mp = self._procs.get(name)
        if mp is not None:
            mp.alive = alive
            if alive:
                self.heartbeat(name)

    def now(self) -> float:
        return self._clock.now()

    def get(self, name: str) -> ManagedProcess | None:
        return self._procs.get(name)

    def snapshot(self) -> list[ProcessInfo]:
        return [mp.info() for mp in self._procs.values()]

    # -- internals -----------------------------------------------------------------------

    async def _spawn(self, mp: ManagedProcess) -> asyncio.subprocess.Process:
        env = dict(os.environ)
        # One intra-op thread per model process: the reasoner and planner each get a core, and
        # torch's default pool oversubscribes small CPUs badly (≈40× slower plans on 2 cores).
        env.setdefault("OMP_NUM_THREADS", "1")
        env.setdefault("MKL_NUM_THREADS", "1")
        env.update(mp.spec.env)
        env["SPARKD_PARENT_PID"] = str(os.getpid())
        env["SPARKD_COMPONENT"] = mp.spec.name
        return await asyncio.create_subprocess_exec(
            sys.executable,
            *mp.spec.argv,
            env=env,
            stdin=asyncio.subprocess.DEVNULL,
            stderr=asyncio.subprocess.PIPE,  # forwarded line by line (`_pump_stderr`)
            start_new_session=True,  # own process group: killpg reaches its children too
        )

    @staticmethod
    async def _pump_stderr(mp: ManagedProcess, stream: asyncio.StreamReader) -> None:
        """Forward the child's stderr to ours and remember its last non-empty line."""
        out = sys.stderr.buffer
        while line := await stream.readline():
            with contextlib.suppress(OSError, ValueError):
                out.write(line)
                out.flush()
            text = line.decode("utf-8", "replace").strip()
            if text:
                mp.last_line = text[:500]

    async def _run(self, mp: ManagedProcess) -> None:
        backoff = self._backoff_initial
        try:
            while not mp.stopping:
                mp.state = ProcState.STARTING
                mp.last_heartbeat = None
                mp.alive = False
                mp.proc = await self._spawn(mp)
                mp.started_at = self._clock.now()
                mp.last_line = None
                assert mp.proc.stderr is not None
                pump = asyncio.create_task(self._pump_stderr(mp, mp.proc.stderr))
                log.info("started %s (pid %d)", mp.spec.name, mp.proc.pid)
                rc = await mp.proc.wait()
                mp.exit_code = rc
                mp.alive = False
                self._kill_group(mp.proc.pid, signal.SIGKILL)  # leftovers of the group
                with contextlib.suppress(TimeoutError):  # the pipe's last lines
                    await asyncio.wait_for(asyncio.shield(pump), 2.0)
                pump.cancel()
                if rc != 0 and not mp.stopping:
                    mp.last_error = mp.last_line
                if self._on_exit is not None:
                    self._on_exit(mp.spec.name, rc)
                if mp.stopping:
                    break
                if not mp.spec.restart:
                    log.info("%s exited with %s", mp.spec.name, rc)
                    mp.state = ProcState.EXITED
                    return
                uptime = self._clock.now() - (mp.started_at or 0.0)
                if uptime >= self._stable_s:
                    backoff = self._backoff_initial
                log.warning("%s exited with %s; restarting in %.2f s", mp.spec.name, rc, backoff)
                mp.state = ProcState.BACKOFF
                await asyncio.sleep(backoff)
                backoff = min(backoff * 2.0, self._backoff_max)
                if mp.stopping:
                    break
                mp.restarts += 1
                if self._on_restart is not None:
                    self._on_restart(mp.spec.name)
            mp.state = ProcState.STOPPED
        finally:
            if mp.proc is not None and mp.proc.returncode is None:
                # Cancelled while the child runs: never leave it behind.
                self._kill_group(mp.proc.pid, signal.SIGKILL)
                with contextlib.suppress(ProcessLookupError):
                    mp.proc.kill()
                with contextlib.suppress(asyncio.CancelledError, Exception):
                    await asyncio.shield(mp.proc.wait())
            if mp.state not in (ProcState.EXITED, ProcState.STOPPED):
                mp.state = ProcState.STOPPED
            mp.exited.set()

    async def _terminate(self, mp: ManagedProcess) -> None:
        proc = mp.proc
        if proc is None or proc.returncode is not None:
            return
        self._kill_group(proc.pid, signal.SIGTERM)
        try:
            await asyncio.wait_for(proc.wait(), self._stop_timeout)
        except TimeoutError:
            log.warning("%s ignored SIGTERM for %.1f s; killing", mp.spec.name, self._stop_timeout)
            self._kill_group(proc.pid, signal.SIGKILL)
            with contextlib.suppress(ProcessLookupError):
                proc.kill()
            await proc.wait()

    @staticmethod
    def _kill_group(pgid: int, sig: signal.Signals) -> None:
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(pgid, sig)

    async def _watchdog(self) -> None:
        """Kill children whose heartbeat stopped; the run loop then restarts them."""
        while not self._closing:
            await asyncio.sleep(0.5)
            now = self._clock.now()
            for mp in self._procs.values():
                hb = mp.last_heartbeat
                if mp.stopping or mp.proc is None or mp.proc.returncode is not None or hb is None:
                    continue
                if now - hb > self._hb_timeout:
                    log.error("%s: no heartbeat for %.1f s; killing", mp.spec.name, now - hb)
                    mp.last_heartbeat = None
                    self._kill_group(mp.proc.pid, signal.SIGKILL)
