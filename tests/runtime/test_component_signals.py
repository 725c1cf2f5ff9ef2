"""A component process stops on a burst of SIGTERMs (supervisor + PR_SET_PDEATHSIG together),
and a stop signal during its start-up aborts the start-up instead of waiting for it.

Guards the fix for an orphan seen in the wild: the handler called `Event.set()` unguarded, and a
second signal arriving while the first handler held the event's lock deadlocked the process. The
window is a few bytecodes wide, so this burst does not reproduce it reliably; it does check that a
component under a signal storm still exits cleanly (a deadlock would hang it: the wait is a hang
guard, not a speed bound). The burst lands while the planner still loads its models, so since
2026-12-18 it also exercises the start-up abort.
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
        assert proc.wait(timeout=30) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        if proc.stderr is not None:
            proc.stderr.close()
        sub.undeclare()
        session.close()


PROBE = """
import os, signal, sys
from sparkd.runtime.component import run_component

def main(comp):
    if sys.argv[2] == "start-up":
        os.kill(os.getpid(), signal.SIGTERM)
        for _ in range(10**8):  # start-up work the signal must cut short
            pass
        print("start-up finished", flush=True)
    for i, _ in enumerate(comp.ticks(0.01)):
        if i == 3 and sys.argv[2] == "loop":
            os.kill(os.getpid(), signal.SIGTERM)
    print("loop ended", flush=True)

print("rc", run_component(main, "probe", ["--config-json", sys.argv[1]]), flush=True)
"""


def _probe(phase: str) -> subprocess.CompletedProcess[str]:
    endpoint = f"tcp/127.0.0.1:{_free_port()}"
    session = open_session(BusSettings(mode="peer", listen=(endpoint,), connect=()))
    try:
        cfg = json.dumps({"zenoh": {"listen": [endpoint]}})
        env = dict(os.environ, OMP_NUM_THREADS="1", SPARKD_LOG_LEVEL="INFO")
        return subprocess.run(
            [sys.executable, "-c", PROBE, cfg, phase],
            env=env,
            capture_output=True,
            text=True,
            timeout=120,
            check=False,
        )
    finally:
        session.close()


def test_a_stop_signal_during_start_up_aborts_it_and_exits_cleanly() -> None:
    p = _probe("start-up")
    assert p.returncode == 0, p.stderr[-2000:]
    assert "start-up finished" not in p.stdout  # unwound from inside the start-up work
    assert "loop ended" not in p.stdout
    assert "rc 0" in p.stdout
    assert "probe stopped while starting" in p.stderr


def test_a_stop_signal_in_the_loop_ends_it_without_an_exception() -> None:
    p = _probe("loop")
    assert p.returncode == 0, p.stderr[-2000:]
    assert "loop ended" in p.stdout  # the loop saw the stop and returned normally
    assert "rc 0" in p.stdout
    assert "stopped while starting" not in p.stderr
