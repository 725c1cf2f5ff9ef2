"""The supervisor with real child processes: restart after kill -9, backoff, clean stop."""

from __future__ import annotations

import asyncio
import os
import signal

import psutil

from sparkd.clock import WallClock
from sparkd.runtime.supervisor import ProcessSpec, Supervisor

SLEEPER = ("-c", "import time\nwhile True: time.sleep(1)")


async def _wait(pred, timeout: float) -> bool:
    for _ in range(int(timeout / 0.02)):
        if pred():
            return True
        await asyncio.sleep(0.02)
    return pred()


def test_restart_after_kill9_and_stop_all() -> None:
    restarts: list[str] = []

    async def main() -> None:
        async with Supervisor(WallClock(), on_restart=restarts.append) as sup:
            mp = sup.start(ProcessSpec("sleeper", SLEEPER))
            assert await _wait(lambda: mp.pid is not None, 5)
            first = mp.pid
            assert first is not None
            os.kill(first, signal.SIGKILL)
            assert await _wait(lambda: mp.pid not in (None, first), 3.0)
            assert mp.restarts == 1 and restarts == ["sleeper"]
            one = sup.start(ProcessSpec("oneshot", ("-c", "pass"), restart=False))
            assert await _wait(lambda: one.exited.is_set(), 10)
            assert one.state == "exited" and one.exit_code == 0 and one.restarts == 0
            pids = [mp.pid]
        for pid in pids:
            assert pid is not None and not psutil.pid_exists(pid)
        assert {p.state for p in sup.snapshot()} <= {"stopped", "exited"}

    asyncio.run(main())


def test_sigterm_ignoring_child_is_killed() -> None:
    stubborn = ("-c", "import signal, time\nsignal.signal(signal.SIGTERM, signal.SIG_IGN)\nwhile True: time.sleep(1)")  # fmt: skip

    async def main() -> None:
        async with Supervisor(WallClock(), stop_timeout_s=0.5) as sup:
            mp = sup.start(ProcessSpec("stubborn", stubborn))
            assert await _wait(lambda: mp.pid is not None, 5)
            await asyncio.sleep(0.3)  # let it install the handler
            pid = mp.pid
        assert pid is not None and not psutil.pid_exists(pid)

    asyncio.run(main())


def test_a_failing_child_leaves_its_last_error_line() -> None:
    fail = (
        "-c",
        "import sys\nprint('loading', file=sys.stderr)\nraise SystemExit('boom: bad config')",
    )

    async def main() -> None:
        async with Supervisor(WallClock()) as sup:
            ok = sup.start(ProcessSpec("ok", ("-c", "import sys; print('fine', file=sys.stderr)"),
                                       restart=False))  # fmt: skip
            bad = sup.start(ProcessSpec("bad", fail, restart=False))
            assert await _wait(lambda: ok.exited.is_set() and bad.exited.is_set(), 10)
            assert bad.exit_code == 1 and bad.info().last_error == "boom: bad config"
            assert ok.exit_code == 0 and ok.info().last_error is None

    asyncio.run(main())
