"""End to end: `sparkd serve` as a subprocess with real reasoner/planner/simulator processes.

One daemon (sim clock, free loopback ports) serves the whole module, in file order: the clock
hook, an episode watched over websocket and by a separate zenoh process, 50 websocket clients,
a `kill -9` restart, and a clean shutdown that leaves no process behind.
"""

from __future__ import annotations

import asyncio
import json
import os
import signal
import socket
import subprocess
import sys
import time
from collections import Counter
from collections.abc import Iterator
from pathlib import Path

import httpx
import psutil
import pytest
import websockets

pytestmark = pytest.mark.slow
ROOT = Path(__file__).resolve().parents[2]
DT = 0.05


def _port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class Daemon:
    def __init__(self) -> None:
        self.port, self.zport = _port(), _port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.zenoh = f"tcp/127.0.0.1:{self.zport}"
        env = {k: v for k, v in os.environ.items() if not k.startswith("SPARKD_")}
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "sparkd", "serve", "--port", str(self.port),
             "--zenoh-listen", self.zenoh, "--clock", "sim", "--set", f"clock.dt={DT}"],
            cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
        )  # fmt: skip
        self.http = httpx.Client(base_url=self.url, timeout=60)

    def wait_ready(self, timeout: float = 120) -> None:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            assert self.proc.poll() is None, self.proc.stderr.read().decode()[-3000:]  # type: ignore[union-attr]
            try:
                if self.http.get("/readyz").status_code == 200:
                    return
            except httpx.TransportError:
                pass
            time.sleep(0.3)
        raise AssertionError("daemon not ready")

    def descendants(self) -> list[psutil.Process]:
        try:
            return psutil.Process(self.proc.pid).children(recursive=True)
        except psutil.NoSuchProcess:
            return []

    def stop(self) -> None:
        self.http.close()
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        assert self.proc.stderr is not None
        self.proc.stderr.close()


@pytest.fixture(scope="module")
def daemon() -> Iterator[Daemon]:
    d = Daemon()
    try:
        d.wait_ready()
        yield d
    finally:
        children = d.descendants()
        d.stop()
        for c in children:  # never leave anything behind, even when a test failed
            if c.is_running():
                c.kill()


def test_clock_advance_returns_after_all_acks(daemon: Daemon) -> None:
    c0 = daemon.http.get("/v1/clock").json()
    assert c0["mode"] == "sim" and c0["components"] == ["planner", "reasoner"]
    r = daemon.http.post("/v1/clock/advance", json={"ticks": 10})
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["tick"] == c0["tick"] + 10
    assert body["now"] == pytest.approx(c0["now"] + 10 * DT, abs=1e-9)
    c1 = daemon.http.get("/v1/clock").json()
    assert c1["now"] == pytest.approx(c0["now"] + 10 * DT, abs=1e-9)


async def _watch(url: str, n: int = 1) -> list[Counter[str]]:
    async def one() -> Counter[str]:
        c: Counter[str] = Counter()
        async with websockets.connect(url, max_size=2**22) as ws:
            async for raw in ws:
                ev = json.loads(raw)
                c[ev["type"]] += 1
                if ev["type"] == "end":
                    c["end_ticks"] = ev["ticks"]
                    c["ok"] = int(ev["status"] == "finished")
                    c[f"status={ev['status']} error={ev['error']}"] = 1
                    break
        return c

    return list(await asyncio.gather(*(one() for _ in range(n))))


def _episode(daemon: Daemon, n_clients: int, duration: float) -> list[Counter[str]]:
    r = daemon.http.post("/v1/episodes", json={"task": "vln", "scene": {"kind": "office", "seed": 1},
                                               "method": "stream", "max_duration_s": duration})  # fmt: skip
    assert r.status_code == 201, r.text
    eid = r.json()["id"]
    url = f"ws://127.0.0.1:{daemon.port}/v1/episodes/{eid}/stream"
    return asyncio.run(asyncio.wait_for(_watch(url, n_clients), 150))


def test_episode_stream_and_remote_zenoh_subscriber(daemon: Daemon) -> None:
    sub = subprocess.Popen(
        [sys.executable, str(ROOT / "clients/examples/zenoh_subscriber.py"),
         "--connect", daemon.zenoh, "--summary-after", "8"],
        stdout=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        assert sub.stdout is not None
        assert json.loads(sub.stdout.readline()) == {"ready": True}
        time.sleep(1.0)  # subscription established
        (events,) = _episode(daemon, 1, 3.0)
        out, _ = sub.communicate(timeout=60)
    finally:
        if sub.poll() is None:
            sub.kill()
            sub.wait()
    assert events["hello"] == 1 and events["end"] == 1 and events["ok"] == 1, events
    assert events["tick"] >= 50 and events["token"] >= 1
    counts = json.loads(out.strip().splitlines()[-1])
    assert counts["vlm/token"] >= 1 and counts["bridge/slots"] >= 1 and counts["plan/traj"] >= 1
    eps = daemon.http.get("/v1/episodes").json()
    assert eps[-1]["status"] == "finished" and eps[-1]["plans"] >= 1


def test_fifty_clients_do_not_slow_the_episode(daemon: Daemon) -> None:
    (one,) = _episode(daemon, 1, 2.0)
    many = _episode(daemon, 50, 2.0)
    # Delivered ticks per episode tick (sim time), one client vs each of fifty.
    base = one["tick"] / one["end_ticks"]
    ratios = [c["tick"] / c["end_ticks"] for c in many]
    assert base > 0.9
    assert min(ratios) >= 0.9 * base, ratios
    assert all(c["end"] == 1 for c in many)


def test_restart_after_kill9(daemon: Daemon) -> None:
    procs = {p["name"]: p for p in daemon.http.get("/v1/processes").json()}
    old = procs["planner"]["pid"]
    os.kill(old, signal.SIGKILL)
    t0 = time.monotonic()
    new = None
    while time.monotonic() - t0 < 3.0:
        p = {p["name"]: p for p in daemon.http.get("/v1/processes").json()}["planner"]
        if p["pid"] not in (None, old):
            new = p
            break
        time.sleep(0.05)
    assert new is not None, "planner not restarted within 3 s"
    assert new["restarts"] == procs["planner"]["restarts"] + 1
    text = daemon.http.get("/metrics").text
    assert 'sparkd_process_restarts_total{process="planner"} 1.0' in text


def test_shutdown_leaves_no_process(daemon: Daemon) -> None:
    children = daemon.descendants()
    assert len(children) >= 2
    t0 = time.monotonic()
    daemon.proc.send_signal(signal.SIGTERM)
    daemon.proc.wait(10)
    assert time.monotonic() - t0 < 5.0
    _, alive = psutil.wait_procs(children, timeout=1.0)
    # A zombie has exited; it waits only for a reaper (the container's pid 1 may not reap).
    running = []
    for p in alive:
        try:
            if p.status() != psutil.STATUS_ZOMBIE:
                running.append(p)
        except psutil.NoSuchProcess:
            pass
    assert running == []
