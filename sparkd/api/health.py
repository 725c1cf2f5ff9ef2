"""`/healthz` (the process answers) and `/readyz` (models loaded, reasoner and planner alive)."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter
from fastapi.responses import JSONResponse

from sparkd.api.state import DaemonDep

router = APIRouter(tags=["health"])

REQUIRED = ("reasoner", "planner")


@router.get("/healthz")
async def healthz() -> dict[str, str]:
    return {"status": "ok"}


@router.get("/readyz")
async def readyz(d: DaemonDep) -> JSONResponse:
    checks: dict[str, Any] = {}
    for name in REQUIRED:
        mp = d.supervisor.get(name)
        checks[name] = {
            "alive": bool(mp is not None and mp.alive and mp.pid is not None),
            "models_loaded": name in d.models_loaded,
        }
    ready = all(c["alive"] and c["models_loaded"] for c in checks.values())
    return JSONResponse(
        {"status": "ready" if ready else "not_ready", "checks": checks},
        status_code=200 if ready else 503,
    )
