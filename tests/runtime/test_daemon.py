"""End to end: `sparkd serve` as a subprocess with real reasoner/planner/simulator processes.

One daemon (sim clock, free loopback ports) serves the whole module, in file order: the clock
hook, an episode watched over websocket and by a separate zenoh process, 50 websocket clients,
a raw-socket client that stops reading (dropped), a `kill -9` of the reasoner mid-episode (the
episode goes on), a `kill -9` restart, a `kill -9` of the planner mid-episode under the wall
clock (the robot stops within the trajectory TTL; the planner comes back), and a clean shutdown
that leaves no process behind.
"""

from __future__ import annotations

import asyncio
import base64
import itertools
import json
import math
import os
import re
import signal
import socket
import subprocess
import sys
import time
from collections import Counter
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import httpx
import psutil
import pytest
import websockets

from sparkd.config import PlannerSettings
from sparkd.sim.robot import RobotSettings

pytestmark = pytest.mark.slow
ROOT = Path(__file__).resolve().parents[2]
DT = 0.05
TTL = PlannerSettings().traj_ttl_s


def _port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class Daemon:
    def __init__(self, *extra: str) -> None:
        """`extra`: more `sparkd serve` arguments (e.g. `--set key=value`)."""
        self.port, self.zport = _port(), _port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.zenoh = f"tcp/127.0.0.1:{self.zport}"
        env = {k: v for k, v in os.environ.items() if not k.startswith("SPARKD_")}
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "sparkd", "serve", "--port", str(self.port),
             "--zenoh-listen", self.zenoh, "--clock", "sim", "--set", f"clock.dt={DT}", *extra],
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


def _metric(text: str, name: str, labels: str = "") -> float:
    """The value of one sample on /metrics (0 when absent)."""
    pat = re.escape(name) + (re.escape("{" + labels + "}") if labels else "") + r" ([0-9.eE+-]+)"
    m = re.search(r"^" + pat + r"$", text, re.M)
    return float(m.group(1)) if m else 0.0


def _start(daemon: Daemon, duration: float, method: str = "stream", task: str = "vln") -> str:
    r = daemon.http.post("/v1/episodes", json={"task": task, "scene": {"kind": "office", "seed": 1},
                                               "method": method, "max_duration_s": duration})  # fmt: skip
    assert r.status_code == 201, r.text
    return str(r.json()["id"])


class Recorder:
    """A websocket client that keeps every event with its (monotonic) arrival time."""

    def __init__(self, url: str) -> None:
        self.url = url
        self.events: list[tuple[float, dict[str, Any]]] = []
        self.nbytes = 0

    async def run(self) -> None:
        async with websockets.connect(self.url, max_size=2**22) as ws:
            async for raw in ws:
                self.nbytes += len(raw)
                ev = json.loads(raw)
                self.events.append((time.monotonic(), ev))
                if ev["type"] == "end":
                    return

    def of(self, kind: str, after: float = -math.inf) -> list[dict[str, Any]]:
        return [e for t, e in self.events if e["type"] == kind and t > after]

    async def until(self, cond: Callable[[], bool], timeout: float, what: str) -> None:
        deadline = time.monotonic() + timeout
        while not cond():
            assert time.monotonic() < deadline, f"timed out waiting for {what}"
            assert not self.of("end"), f"episode ended while waiting for {what}: {self.of('end')}"
            await asyncio.sleep(0.05)


async def _get(daemon: Daemon, path: str) -> httpx.Response:
    return await asyncio.to_thread(daemon.http.get, path)


async def _processes(daemon: Daemon) -> dict[str, dict[str, Any]]:
    return {p["name"]: p for p in (await _get(daemon, "/v1/processes")).json()}


async def _kill_and_wait_restart(
    daemon: Daemon, name: str, within: float = 3.0
) -> tuple[dict[str, Any], dict[str, Any], float]:
    """`kill -9` the process; returns (before, after, monotonic time the new pid was seen)."""
    before = (await _processes(daemon))[name]
    assert before["pid"] is not None, before
    os.kill(before["pid"], signal.SIGKILL)
    t0 = time.monotonic()
    while time.monotonic() - t0 < within:
        p = (await _processes(daemon))[name]
        if p["pid"] not in (None, before["pid"]):
            return before, p, time.monotonic()
        await asyncio.sleep(0.05)
    raise AssertionError(f"{name} not restarted within {within} s")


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


def test_pointnav_s1_plans_along_its_own_map(daemon: Daemon) -> None:
    """A PointNav `s1` episode over HTTP: the planner builds its map and searches routes, and the
    counts it keeps (route searches, slot-barrier timeouts) are on /metrics."""
    r = daemon.http.post("/v1/episodes", json={"task": "pointnav", "method": "s1",
                                               "scene": {"kind": "office", "seed": 1},
                                               "max_duration_s": 3.0})  # fmt: skip
    assert r.status_code == 201, r.text
    url = f"ws://127.0.0.1:{daemon.port}/v1/episodes/{r.json()['id']}/stream"
    (events,) = asyncio.run(asyncio.wait_for(_watch(url), 150))
    assert events["end"] == 1 and events["ok"] == 1, events
    view = daemon.http.get(f"/v1/episodes/{r.json()['id']}").json()
    assert view["goal"] is not None  # the goal the simulator picked, which the planner got
    value = 'component="planner",name="{}"'
    deadline = time.monotonic() + 10.0  # the values come with the next heartbeat
    while True:
        text = daemon.http.get("/metrics").text
        searches = _metric(text, "sparkd_component_value", value.format("route_searches"))
        if searches >= 1 or time.monotonic() > deadline:
            break
        time.sleep(0.2)
    assert searches >= 1, [x for x in text.splitlines() if "component_value" in x]
    assert f"sparkd_component_value{{{value.format('slot_barrier_timeouts')}}}" in text
    assert f"sparkd_component_value{{{value.format('stall_recoveries')}}}" in text
    assert f"sparkd_component_value{{{value.format('route_turns')}}}" in text
    # the point route runs the wall lines and the walker memory by default, and /metrics says so
    assert f"sparkd_component_value{{{value.format('route_layout_cost')}}} 10.0" in text
    assert f"sparkd_component_value{{{value.format('route_layout_block_p')}}} 0.5" in text
    assert f"sparkd_component_value{{{value.format('route_wall_lines')}}} 1.0" in text
    assert f"sparkd_component_value{{{value.format('walker_dangers')}}}" in text
    assert f"sparkd_component_value{{{value.format('walker_repicks')}}}" in text


def _run_to_end(daemon: Daemon, req: dict[str, Any]) -> dict[str, Any]:
    r = daemon.http.post("/v1/episodes", json=req)
    assert r.status_code == 201, r.text
    rec = Recorder(f"ws://127.0.0.1:{daemon.port}/v1/episodes/{r.json()['id']}/stream")
    asyncio.run(asyncio.wait_for(rec.run(), 300))
    (end,) = rec.of("end")
    assert end["status"] == "finished", end
    poses = [tuple(e["pose"]) for e in rec.of("tick")]
    return {"metrics": end["metrics"], "ticks": end["ticks"], "tokens": end["tokens"],
            "plans": end["plans"], "poses": poses}  # fmt: skip


BUSY = "import time\nt = time.monotonic() + 600\nwhile time.monotonic() < t: pass"


@pytest.mark.parametrize("method", ["stream", "s1"])
def test_sim_episode_is_the_same_under_cpu_load(daemon: Daemon, method: str) -> None:
    """An API episode under the sim clock is a function of its request: run idle, then again
    with two busy processes competing for the cores (the reasoner, planner and simulator
    processes then race each other on every tick), it ends the same, pose for pose."""
    task = "pointnav" if method == "s1" else "vln"
    req = {"task": task, "scene": {"kind": "office", "seed": 3}, "method": method,
           "max_duration_s": 4.0, "seed": 7}  # fmt: skip
    idle = _run_to_end(daemon, req)
    busy = [subprocess.Popen([sys.executable, "-c", BUSY]) for _ in range(2)]
    try:
        loaded = _run_to_end(daemon, req)
    finally:
        for p in busy:
            p.kill()
            p.wait()
    assert idle["ticks"] >= 40 and idle["plans"] >= 10, idle  # precondition: it did something
    assert len(set(idle["poses"])) > 5, "the robot never moved: nothing to compare"
    # guidance updates were recorded (s1: every plan), a tick of observation lag at least
    assert idle["metrics"]["lat_avg"] >= DT - 1e-9, idle["metrics"]
    # (the daemon's own counts of tokens and plans received are not part of the run: one sent
    # in the final tick may come after the end)
    assert loaded["ticks"] == idle["ticks"] and loaded["poses"] == idle["poses"]
    diff = {k: (v, loaded["metrics"].get(k)) for k, v in idle["metrics"].items()
            if loaded["metrics"].get(k) != v}  # fmt: skip
    assert not diff, diff
    # the lockstep barriers never had to give up (a timeout would mean a late input was used)
    text = daemon.http.get("/metrics").text
    for comp in ("planner", "reasoner"):
        labels = f'component="{comp}",name="obs_barrier_timeouts"'
        assert f"sparkd_component_value{{{labels}}}" in text, comp
        assert _metric(text, "sparkd_component_value", labels) == 0.0, comp


def test_fifty_clients_do_not_slow_the_episode(daemon: Daemon) -> None:
    (one,) = _episode(daemon, 1, 2.0)
    many = _episode(daemon, 50, 2.0)
    # Delivered ticks per episode tick (sim time), one client vs each of fifty.
    base = one["tick"] / one["end_ticks"]
    ratios = [c["tick"] / c["end_ticks"] for c in many]
    assert base > 0.9
    assert min(ratios) >= 0.9 * base, ratios
    assert all(c["end"] == 1 for c in many)


def _raw_ws_handshake(port: int, path: str) -> socket.socket:
    """A websocket client on a real socket that never reads after the handshake.

    Tiny receive buffer and MSS: the daemon's kernel send buffer for this connection stays small
    (≈ tens of kB instead of MBs on loopback), so a stalled reader is noticed within an episode.
    """
    s = socket.socket()
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1024)
    s.setsockopt(socket.IPPROTO_TCP, socket.TCP_MAXSEG, 88)
    s.settimeout(10)
    s.connect(("127.0.0.1", port))
    key = base64.b64encode(os.urandom(16)).decode()
    s.sendall(
        f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
        f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n".encode()
    )  # fmt: skip
    head = b""
    while b"\r\n\r\n" not in head:
        chunk = s.recv(1)  # byte by byte: no websocket frame is read here
        assert chunk, head
        head += chunk
    assert head.startswith(b"HTTP/1.1 101"), head
    return s


def test_client_that_stops_reading_is_dropped(daemon: Daemon) -> None:
    m0 = daemon.http.get("/metrics").text
    dropped0 = _metric(m0, "sparkd_ws_dropped_clients_total")
    # The episode must run long enough to send ≈ 2× the ≈ 120 kB the stalled socket's buffers
    # can hold. Not a VLN one: how long those last is up to the VLM, whose "stop" ends them (the
    # VLM of 2026-12-15 stops `stream` here after 5 s, 82 kB). A PointNav `s1` episode here runs
    # ≈ 40 s (826 ticks, 323 kB on 2026-12-15).
    eid = _start(daemon, 60.0, "s1", task="pointnav")
    raw = _raw_ws_handshake(daemon.port, f"/v1/episodes/{eid}/stream")
    try:
        rec = Recorder(f"ws://127.0.0.1:{daemon.port}/v1/episodes/{eid}/stream")
        asyncio.run(asyncio.wait_for(rec.run(), 150))
        (end,) = rec.of("end")
        assert end["status"] == "finished", end
        # The reading client got every tick of the episode, in order, none missing.
        ticks = [e["tick"] for e in rec.of("tick")]
        assert ticks == list(range(end["ticks"])), (ticks[:5], len(ticks), end["ticks"])
        # Precondition of what follows: enough data for the stalled socket's buffers to fill.
        assert rec.nbytes > 200_000, f"episode too short to stall a socket ({rec.nbytes} B, {end})"
        # The stalled one is dropped: its send blocks past stream_send_timeout_s (or its queue
        # fills), it is counted and its handler is gone.
        deadline = time.monotonic() + 20
        while True:
            text = daemon.http.get("/metrics").text
            if _metric(text, "sparkd_ws_dropped_clients_total") >= dropped0 + 1:
                break
            assert time.monotonic() < deadline, f"stalled client not dropped ({rec.nbytes} B sent)"
            time.sleep(0.2)
        assert _metric(text, "sparkd_ws_dropped_clients_total") == dropped0 + 1
        # Reading now, the client finds the connection closed by the server (EOF or reset)
        # after the frames that were in flight. (No 1013 close frame: it would queue behind the
        # stuck data; the 1013 reaches a client that is slow but still reading.)
        got, closed = 0, False
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline:
            try:
                chunk = raw.recv(65536)
            except ConnectionResetError:
                closed = True
                break
            except TimeoutError:
                continue
            if not chunk:
                closed = True
                break
            got += len(chunk)
        assert closed, f"server kept the dropped connection open ({got} B read)"
        assert got < rec.nbytes, (got, rec.nbytes)
    finally:
        raw.close()
    deadline = time.monotonic() + 10
    while _metric(daemon.http.get("/metrics").text, "sparkd_ws_clients") != 0.0:
        assert time.monotonic() < deadline, "stream handlers left behind"
        time.sleep(0.2)


def test_reasoner_kill9_mid_episode_continues(daemon: Daemon) -> None:
    restarts0 = _metric(
        daemon.http.get("/metrics").text, "sparkd_process_restarts_total", 'process="reasoner"'
    )

    async def scenario() -> tuple[Recorder, dict[str, Any], dict[str, Any], float]:
        eid = _start(daemon, 8.0)
        rec = Recorder(f"ws://127.0.0.1:{daemon.port}/v1/episodes/{eid}/stream")
        watch = asyncio.create_task(rec.run())
        await rec.until(lambda: len(rec.of("token")) >= 1, 120, "the first token")
        before, after, t_new = await _kill_and_wait_restart(daemon, "reasoner")
        await asyncio.wait_for(watch, 150)
        return rec, before, after, t_new

    rec, before, after, t_new = asyncio.run(scenario())
    assert after["restarts"] == before["restarts"] + 1, (before, after)
    text = daemon.http.get("/metrics").text
    restarts = _metric(text, "sparkd_process_restarts_total", 'process="reasoner"')
    assert restarts == restarts0 + 1, text
    # The episode went on: it finished normally, with ticks and tokens after the restart.
    (end,) = rec.of("end")
    assert end["status"] == "finished" and end["error"] is None, end
    assert rec.of("tick", after=t_new), "no tick after the reasoner restart"
    assert rec.of("token", after=t_new), "no token after the reasoner restart"
    ticks = [e["tick"] for e in rec.of("tick")]
    assert ticks == sorted(ticks), ticks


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


def _plan_id(ev: dict[str, Any]) -> tuple[Any, ...]:
    """What tells one plan from the next in `tick` events (the measured compute time is unique)."""
    return (ev["plan_latency"], ev["slot"]["cycle"], ev["slot"]["k"], ev["slot"]["age"])


def test_planner_kill9_robot_stops_within_ttl_and_planner_returns(daemon: Daemon) -> None:
    # Under the sim clock a dead planner stalls lockstep time (nothing moves, the TTL never runs
    # out); the TTL is a wall-time safety behaviour, so this test runs the daemon's wall clock.
    r = daemon.http.put("/v1/clock", json={"mode": "wall", "dt": DT})
    assert r.status_code == 200, r.text
    daemon.wait_ready()

    def moving(events: list[dict[str, Any]]) -> bool:
        return len(events) >= 2 and any(
            max(abs(a - b) for a, b in zip(e0["pose"], e1["pose"], strict=True)) > 1e-3
            for e0, e1 in itertools.pairwise(events)
        )

    async def scenario() -> Recorder:
        # PointNav `s1`: a VLN episode may end by the VLM's "stop" within seconds, before the
        # planner is back; this one runs on until the test stops it.
        eid = _start(daemon, 120.0, "s1", task="pointnav")
        rec = Recorder(f"ws://127.0.0.1:{daemon.port}/v1/episodes/{eid}/stream")
        watch = asyncio.create_task(rec.run())
        await rec.until(
            lambda: (
                len({_plan_id(e) for e in rec.of("tick")}) >= 4 and moving(rec.of("tick")[-20:])
            ),
            90,
            "plans and a moving robot",
        )
        _, _, t_new = await _kill_and_wait_restart(daemon, "planner")
        last = _plan_id(rec.of("tick")[-1])
        await rec.until(
            lambda: (
                len({_plan_id(e) for e in rec.of("tick", after=t_new)} - {last}) >= 3
                and moving(rec.of("tick", after=t_new))
            ),
            90,
            "plans from the restarted planner and the robot moving again",
        )
        await asyncio.to_thread(daemon.http.post, f"/v1/episodes/{eid}/stop")
        await asyncio.wait_for(watch, 60)
        return rec

    rec = asyncio.run(scenario())
    (end,) = rec.of("end")
    assert end["status"] == "stopped", end
    ticks = rec.of("tick")
    changes = [i for i in range(1, len(ticks)) if _plan_id(ticks[i]) != _plan_id(ticks[i - 1])]
    # The outage: the longest stretch (clock time) without a new plan.
    a, b = max(
        itertools.pairwise(changes),
        key=lambda ab: ticks[ab[1]]["time"] - ticks[ab[0]]["time"],
    )
    t_last, t_back = ticks[a]["time"], ticks[b]["time"]
    rs = RobotSettings()
    brake = max(rs.v_max / rs.a_max, rs.w_max / rs.alpha_max)  # from full speed to standstill
    assert t_back - t_last > TTL + brake + 2 * DT, (t_last, t_back)
    # The TTL runs out one tick past t_last at the latest; from there the robot brakes, one
    # world step of DT per tick, to a standstill and the pose stays put until the next plan.
    expired = next(i for i in range(a, b) if ticks[i]["time"] >= t_last + TTL + DT)
    still = ticks[expired + math.ceil(brake / DT) + 1 : b]
    assert len(still) >= 2, (expired, b)
    ref = still[0]["pose"]
    for e in still:
        assert max(abs(p - q) for p, q in zip(e["pose"], ref, strict=True)) < 1e-6, (e, ref)
    # The planner came back and the robot moves again on its plans.
    assert moving(ticks[b:]), "robot did not move after the planner restart"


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
