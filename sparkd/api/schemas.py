"""Request and response bodies of the control plane (pydantic; unknown fields are rejected)."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

Method = Literal["stream", "wta", "meanpool", "single", "s1"]
Task = Literal["pointnav", "vln"]
Mode = Literal["idealized", "realistic"]
EpisodeStatus = Literal["pending", "running", "finished", "stopped", "failed"]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class SceneRequest(_Strict):
    kind: str = Field(default="office", min_length=1, max_length=32, pattern=r"^[a-z0-9_]+$")
    seed: int = Field(default=0, ge=0, le=2**31 - 1)


class EpisodeRequest(_Strict):
    """`POST /v1/episodes`. `goal` (world x, y) is for PointNav; VLN gets only the instruction."""

    task: Task = "vln"
    scene: SceneRequest = Field(default_factory=lambda: SceneRequest())
    instruction: str | None = Field(default=None, min_length=1, max_length=1000)
    goal: tuple[float, float] | None = None
    method: Method = "stream"
    mode: Mode = "idealized"
    latency: str | None = Field(
        default=None, max_length=64, pattern=r"^(zero|measured|profile:[A-Za-z0-9_.-]+)$"
    )
    seed: int = Field(default=0, ge=0, le=2**31 - 1)
    max_duration_s: float = Field(default=30.0, gt=0.0, le=3600.0)

    @model_validator(mode="after")
    def _consistent(self) -> EpisodeRequest:
        if self.method == "s1" and self.task != "pointnav":
            raise ValueError(
                "method 's1' (planner with a point goal, no VLM) needs task 'pointnav'"
            )
        if self.task == "vln" and self.goal is not None:
            raise ValueError("goal: VLN episodes get no goal coordinate, only the instruction")
        return self

    @property
    def latency_model(self) -> str:
        """Idealized is always `zero`; realistic defaults to `measured`."""
        if self.mode == "idealized":
            return "zero"
        return self.latency or "measured"


class EpisodeCreated(BaseModel):
    id: str
    status: EpisodeStatus


class EpisodeView(BaseModel):
    id: str
    status: EpisodeStatus
    task: Task
    method: Method
    mode: Mode
    latency: str
    scene: SceneRequest
    instruction: str | None
    goal: tuple[float, float] | None
    created: float
    started: float | None
    ended: float | None
    sim_time: float
    ticks: int
    tokens: int
    plans: int
    metrics: dict[str, float]
    error: str | None


class ProcessView(BaseModel):
    name: str
    pid: int | None
    state: str
    restarts: int
    last_heartbeat: float | None
    heartbeat_age_s: float | None
    alive: bool
    exit_code: int | None
    last_error: str | None = None  # the child's last stderr line before it last failed


class ClockView(BaseModel):
    mode: Literal["wall", "sim"]
    dt: float
    now: float
    tick: int
    components: list[str]


class ClockUpdate(_Strict):
    mode: Literal["wall", "sim"]
    dt: float = Field(default=0.05, gt=0.0, le=10.0)


class ClockAdvance(_Strict):
    """Exactly one of `ticks` or `dt` (then rounded to whole ticks, at least one)."""

    ticks: int | None = Field(default=None, ge=1, le=100_000)
    dt: float | None = Field(default=None, gt=0.0, le=3600.0)

    @model_validator(mode="after")
    def _one(self) -> ClockAdvance:
        if (self.ticks is None) == (self.dt is None):
            raise ValueError("give exactly one of 'ticks' or 'dt'")
        return self


class ClockAdvanced(BaseModel):
    ticks: int
    now: float
    tick: int
    wall_s: float
