"""The clock hook: `GET/PUT /v1/clock` and `POST /v1/clock/advance` for external simulators.

`advance` returns only when every component acked every tick (lockstep); the blocking driver
runs in a worker thread, so the event loop keeps serving other requests meanwhile.
"""

from __future__ import annotations

import math

from fastapi import APIRouter, HTTPException, status

from sparkd.api.schemas import ClockAdvance, ClockAdvanced, ClockUpdate, ClockView
from sparkd.api.state import DaemonDep
from sparkd.clock import ClockTimeout, WallClock
from sparkd.runtime.lockstep import ClockBusy

router = APIRouter(prefix="/v1/clock", tags=["clock"])


def _view(d: DaemonDep) -> ClockView:
    c = d.clock
    return ClockView(
        mode=c.mode, dt=c.dt, now=c.now(), tick=c.tick, components=sorted(c.components)
    )


@router.get("")
async def get_clock(d: DaemonDep) -> ClockView:
    return _view(d)


@router.put("")
async def put_clock(body: ClockUpdate, d: DaemonDep) -> ClockView:
    try:
        await d.clock.set_mode(body.mode, body.dt)
    except ClockBusy as e:
        raise HTTPException(status.HTTP_409_CONFLICT, str(e)) from None
    return _view(d)


@router.post("/advance")
async def advance_clock(body: ClockAdvance, d: DaemonDep) -> ClockAdvanced:
    ticks = body.ticks
    if ticks is None:
        assert body.dt is not None
        ticks = max(1, math.floor(body.dt / d.clock.dt + 1e-9))
    # Wall time of the handshake, for the latency histogram only (never for behaviour).
    wall_clock = WallClock()
    t0 = wall_clock.now()
    try:
        now = await d.clock.advance(ticks)
    except ClockBusy as e:
        raise HTTPException(status.HTTP_409_CONFLICT, str(e)) from None
    except ClockTimeout as e:
        raise HTTPException(status.HTTP_504_GATEWAY_TIMEOUT, str(e)) from None
    wall = wall_clock.now() - t0
    d.metrics.clock_advance.observe(wall)
    return ClockAdvanced(ticks=ticks, now=now, tick=d.clock.tick, wall_s=wall)
