"""`GET /v1/processes`: every supervised process with pid, state, restarts and last heartbeat."""

from __future__ import annotations

from fastapi import APIRouter

from sparkd.api.schemas import ProcessView
from sparkd.api.state import DaemonDep

router = APIRouter(prefix="/v1", tags=["processes"])


@router.get("/processes")
async def list_processes(d: DaemonDep) -> list[ProcessView]:
    now = d.supervisor.now()
    return [
        ProcessView(
            name=p.name,
            pid=p.pid,
            state=p.state,
            restarts=p.restarts,
            last_heartbeat=p.last_heartbeat,
            heartbeat_age_s=None if p.last_heartbeat is None else max(0.0, now - p.last_heartbeat),
            alive=p.alive,
            exit_code=p.exit_code,
            last_error=p.last_error,
        )
        for p in d.supervisor.snapshot()
    ]
