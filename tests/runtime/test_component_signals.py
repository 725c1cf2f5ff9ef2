"""A component process stops on a burst of SIGTERMs (supervisor + PR_SET_PDEATHSIG together).

Guards the fix for an orphan seen in the wild: the handler called `Event.set()` unguarded, and a
second signal arriving while the first handler held the event's lock deadlocked the process. The
window is a few bytecodes wide, so this burst does not reproduce it reliably; it does check that a
component under a signal storm still exits cleanly and promptly.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time

import zenoh

from sparkd.bus.session import BusSettings, open_session


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def test_component_exits_on_a_burst_of_sigterms() -> None:
    endpoint = f"tcp/127.0.0.1:{_free_port()}"
    session = open_session(BusSettings(mode="peer", listen=(endpoint,), connect=()))
    alive: list[str] = []
    sub = session.liveliness().declare_subscriber(
        "sparkd/**",
        lambda s: alive.append(str(s.key_expr)) if s.kind == zenoh.SampleKind.PUT else None,
    )
    cfg = {"zenoh": {"listen": [endpoint]}}
    env = dict(os.environ, OMP_NUM_THREADS="1", SPARKD_LOG_LEVEL="WARNING")
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "sparkd.runtime.planner",
            "--clock",
            "sim",
            "--dt",
            "0.05",
            "--config-json",
            json.dumps(cfg),
        ],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    try:
        deadline = time.monotonic() + 60
        while not any(k.endswith("/alive/planner") for k in alive):
            assert proc.poll() is None, proc.stderr.read().decode()[-2000:]  # type: ignore[union-attr]
            assert time.monotonic() < deadline, "planner never came up"
            time.sleep(0.1)
        for _ in range(200):
            os.kill(proc.pid, signal.SIGTERM)
        assert proc.wait(timeout=5) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        if proc.stderr is not None:
            proc.stderr.close()
        sub.undeclare()
        session.close()
