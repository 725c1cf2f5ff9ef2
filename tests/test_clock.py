"""Clocks and latency models (DESIGN §3): lockstep over zenoh across processes, virtual time."""

from __future__ import annotations

import asyncio
import multiprocessing as mp
import os
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
import zenoh

from sparkd.bus import BusSettings, open_session
from sparkd.clock import (
    ClockTimeout,
    LatencyModel,
    LocalSimClock,
    SimClock,
    SimClockDriver,
    WallClock,
    available_profiles,
    load_profile,
)

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "bus"))
import bus_procs


@pytest.fixture
def endpoint() -> str:
    return f"tcp/127.0.0.1:{bus_procs.free_port()}"


@pytest.fixture
def listener(endpoint: str) -> Iterator[zenoh.Session]:
    s = open_session(BusSettings(listen=[endpoint]))
    yield s
    s.close()


# ----------------------------------------------------------------------------- latency models


def test_zero_measured_profile_stamping() -> None:
    start, measured = 10.0, 0.2
    zero = LatencyModel.from_spec("zero")
    assert zero.available(start, "prefill", measured) == start
    assert zero.available(start, "token", measured, tokens=5) == start
    m = LatencyModel.from_spec("measured")
    assert m.available(start, "plan", measured) == start + measured
    assert LatencyModel.from_spec("measured*1.5").cost("token", measured) == pytest.approx(0.3)
    p = LatencyModel.from_spec("profile:vila8b_rtx4090")
    for k in (1, 5, 21):
        avail = p.available(start, "prefill", measured) + p.cost("token", measured, tokens=k)
        assert avail == pytest.approx(start + 0.15 + k * 0.03)  # measured time is ignored
    assert p.cost("bridge", 5.0) == pytest.approx(0.001) and p.cost("plan", 5.0) == 0.02
    # the profile reproduces the paper's 0.788 s W-t-A cycle within 2 %
    assert p.cost("prefill") + p.cost("token", tokens=21) == pytest.approx(0.788, rel=0.02)
    assert (zero.spec, p.spec, LatencyModel.from_spec("measured*1.5").spec) == (
        "zero", "profile:vila8b_rtx4090", "measured*1.5",
    )  # fmt: skip


def test_latency_errors_name_the_choices() -> None:
    with pytest.raises(ValueError, match="did you mean vila8b_rtx4090"):
        LatencyModel.from_spec("profile:vila8b_rtx409")
    with pytest.raises(ValueError, match="qwen2vl7b_jetson_orin"):
        LatencyModel.from_spec("profile:nope")
    with pytest.raises(ValueError, match="unknown latency spec 'fast'"):
        LatencyModel.from_spec("fast")
    with pytest.raises(ValueError, match="kinds"):
        LatencyModel.from_spec("zero").cost("decode", 0.1)
    assert {"vila8b_rtx4090", "qwen2vl7b_jetson_orin"} <= set(available_profiles())
    orin = load_profile("qwen2vl7b_jetson_orin")
    assert orin.token_s > load_profile("vila8b_rtx4090").token_s


def test_bad_profile_file_is_rejected(tmp_path: Path) -> None:
    (tmp_path / "broken.yaml").write_text("prefill_s: -1\ntoken_s: 0.1\nbridge_s: 0\nplan_s: 0\n")
    with pytest.raises(ValueError, match="prefill_s must be a number >= 0"):
        LatencyModel.from_spec("profile:broken", tmp_path)


# ----------------------------------------------------------------------------- local clocks


def test_wall_clock_is_monotonic_and_past_deadlines_return() -> None:
    c = WallClock()
    a = c.now()
    c.sleep_until(a - 1.0)
    asyncio.run(c.wait_until(a - 1.0))
    assert c.now() >= a


def test_local_sim_clock_wakes_thread_and_async_sleepers() -> None:
    clock = LocalSimClock(dt=0.05)
    woke: list[float] = []
    t = threading.Thread(target=lambda: (clock.sleep_until(0.2), woke.append(clock.now())))
    t.start()

    async def main() -> float:
        task = asyncio.create_task(clock.wait_until(0.1))
        await asyncio.sleep(0)
        assert not task.done()
        threading.Thread(target=lambda: [clock.advance() for _ in range(2)]).start()
        await asyncio.wait_for(task, 5)
        return clock.now()

    assert asyncio.run(main()) >= 0.1
    assert not woke  # 0.1 < 0.2: the thread still sleeps
    clock.advance(2)
    t.join(5)
    assert woke == [pytest.approx(0.2)] and clock.tick == 4


def test_local_sim_clock_autojump() -> None:
    clock = LocalSimClock(dt=0.05, autojump=True)
    clock.sleep_until(3.0)
    asyncio.run(clock.wait_until(4.5))
    assert clock.now() == 4.5


# ----------------------------------------------------------------------------- lockstep


def test_no_component_sees_next_tick_before_all_acked(
    listener: zenoh.Session, endpoint: str
) -> None:
    names = ["sim", "reasoner", "planner"]
    n_ticks = 25
    ctx = mp.get_context("spawn")
    completed = ctx.Value("q", 0)  # last tick the driver saw fully acked
    out = ctx.Queue()
    driver = SimClockDriver(listener, names, dt=0.05, ack_timeout=30.0)
    procs = [
        ctx.Process(target=bus_procs.clock_component, args=(endpoint, n, n_ticks, completed, out))
        for n in names
    ]
    for p in procs:
        p.start()
    try:
        for tick in range(1, n_ticks + 1):
            t = driver.advance()  # first tick is re-sent until the followers are connected
            assert t == pytest.approx(tick * 0.05) and driver.tick == tick
            completed.value = tick
        records = [out.get(timeout=10) for _ in range(n_ticks * len(names))]
        for p in procs:
            p.join(15)
            assert p.exitcode == 0
    finally:
        for p in procs:
            if p.is_alive():
                p.kill()
        driver.close()
    for name in names:
        mine = [r for r in records if r[1] == name]
        assert [r[0] for r in mine] == list(range(1, n_ticks + 1))  # every tick, in order
        # when a component observed tick T the driver had completed exactly T-1
        assert [r[2] for r in mine] == list(range(0, n_ticks))
        assert [r[3] for r in mine] == pytest.approx([0.05 * (i + 1) for i in range(n_ticks)])


def test_missing_ack_times_out_naming_the_component(listener: zenoh.Session) -> None:
    follower = SimClock(listener, "planner")
    driver = SimClockDriver(listener, ["planner", "reasoner"], dt=0.1, ack_timeout=0.6)

    def follow() -> None:
        info = follower.wait_tick(timeout=5)
        follower.ack(info.tick)

    t = threading.Thread(target=follow)
    t.start()
    t0 = time.monotonic()
    with pytest.raises(ClockTimeout, match=r"from \['reasoner'\] \(acked: \['planner'\]\)"):
        driver.advance()
    assert time.monotonic() - t0 >= 0.6
    t.join(5)
    assert follower.now() == pytest.approx(0.1)
    follower.close()
    driver.close()


def test_follower_async_wait_until_resolves_on_tick(listener: zenoh.Session) -> None:
    follower = SimClock(listener, "planner")
    driver = SimClockDriver(listener, ["planner"], dt=0.05, ack_timeout=10)
    stop = threading.Event()

    def follow() -> None:
        while not stop.is_set():
            try:
                info = follower.wait_tick(timeout=0.2)
            except ClockTimeout:
                continue
            follower.ack(info.tick)

    t = threading.Thread(target=follow)
    t.start()

    async def main() -> float:
        waiter = asyncio.create_task(follower.wait_until(0.15))
        await asyncio.to_thread(driver.advance, 2)
        assert not waiter.done()
        await asyncio.to_thread(driver.advance, 1)
        await asyncio.wait_for(waiter, 5)
        return follower.now()

    try:
        assert asyncio.run(main()) == pytest.approx(0.15)
    finally:
        stop.set()
        t.join(5)
        follower.close()
        driver.close()
