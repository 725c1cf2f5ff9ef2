"""`/v1/episodes`: start an episode on the built-in simulator, list, inspect and stop them."""

from __future__ import annotations

from fastapi import APIRouter, HTTPException, status

from sparkd.api.schemas import EpisodeCreated, EpisodeRequest, EpisodeView, SceneRequest
from sparkd.api.state import DaemonDep
from sparkd.runtime.episodes import Episode, EpisodeConflict, EpisodeNotFound

router = APIRouter(prefix="/v1/episodes", tags=["episodes"])


def _view(ep: Episode) -> EpisodeView:
    r = ep.request
    goal = r.get("goal")
    return EpisodeView(
        id=ep.id,
        status=ep.status,  # type: ignore[arg-type]
        task=r["task"],
        method=r["method"],
        mode=r["mode"],
        latency=ep.latency,
        scene=SceneRequest(**r["scene"]),
        instruction=r.get("instruction"),
        goal=None if goal is None else (float(goal[0]), float(goal[1])),
        created=ep.created,
        started=ep.started,
        ended=ep.ended,
        sim_time=ep.sim_time,
        ticks=ep.ticks,
        tokens=ep.tokens,
        plans=ep.plans,
        metrics=ep.metrics,
        error=ep.error,
    )


def _get(d: DaemonDep, episode_id: str) -> Episode:
    try:
        return d.episodes.get(episode_id)
    except EpisodeNotFound:
        raise HTTPException(status.HTTP_404_NOT_FOUND, f"no episode {episode_id!r}") from None


@router.post("", status_code=status.HTTP_201_CREATED)
async def start_episode(body: EpisodeRequest, d: DaemonDep) -> EpisodeCreated:
    try:
        ep = d.episodes.create(body.model_dump(mode="json"), body.latency_model)
    except EpisodeConflict as e:
        raise HTTPException(status.HTTP_409_CONFLICT, str(e)) from None
    return EpisodeCreated(id=ep.id, status=ep.status)  # type: ignore[arg-type]


@router.get("")
async def list_episodes(d: DaemonDep) -> list[EpisodeView]:
    return [_view(ep) for ep in d.episodes.episodes.values()]


@router.get("/{episode_id}")
async def get_episode(episode_id: str, d: DaemonDep) -> EpisodeView:
    return _view(_get(d, episode_id))


@router.post("/{episode_id}/stop")
async def stop_episode(episode_id: str, d: DaemonDep) -> EpisodeView:
    _get(d, episode_id)
    return _view(d.episodes.stop(episode_id))
