"""Settings of the built-in simulator (the `sim` section of sparkd's config).

One pydantic model, `SimSettings`, holds every number the static and dynamic world share: grid
resolution, camera model, body radii, physics step, episode limits, success radii, pedestrian
density and the seed ranges that separate the train / val / test splits.
"""

from __future__ import annotations

import itertools
import math

from pydantic import BaseModel, ConfigDict, Field, model_validator

SCENE_KINDS: tuple[str, ...] = ("bedroom", "office", "hall", "corridor", "multiroom")
TASKS: tuple[str, ...] = ("pointnav", "vln")
SPLITS: tuple[str, ...] = ("train", "val", "test")

# Half-open seed ranges [start, stop) per split. Test seeds never reach training code.
DEFAULT_SPLIT_SEEDS: dict[str, tuple[int, int]] = {
    "train": (0, 100_000),
    "val": (100_000, 110_000),
    "test": (200_000, 210_000),
}


class SimSettings(BaseModel):
    """Static and dynamic world parameters (SI units: m, s, rad unless a name says deg)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    # grid
    resolution: float = Field(0.05, gt=0.0, le=0.2, description="occupancy cell size (m)")
    # camera
    image_width: int = Field(64, ge=8, le=1024)
    image_height: int = Field(64, ge=8, le=1024)
    fov_deg: float = Field(90.0, gt=10.0, lt=170.0, description="horizontal field of view")
    depth_min: float = Field(0.1, gt=0.0)
    depth_max: float = Field(5.0, gt=0.0)
    camera_height: float = Field(1.0, gt=0.0)
    ceiling_height: float = Field(2.5, gt=0.0)
    # bodies
    robot_radius: float = Field(0.25, gt=0.0)
    robot_max_speed: float = Field(1.0, gt=0.0)
    robot_nominal_speed: float = Field(
        0.7, gt=0.0, description="speed assumed when timing encounters"
    )
    ped_radius: float = Field(0.3, gt=0.0)
    ped_height: float = Field(1.7, gt=0.0)
    ped_speed: float = Field(1.0, gt=0.0, description="preferred speed (CrowdNav v_pref)")
    ped_time_horizon: float = Field(5.0, gt=0.0)
    ped_density: float = Field(
        1.0 / 40.0, gt=0.0, description="pedestrians per free m² (calibrated on val)"
    )
    ped_min: int = Field(3, ge=0)
    ped_max: int = Field(20, ge=0)
    min_encounters: int = Field(2, ge=0)
    ped_distracted_share: float = Field(
        0.15,
        ge=0.0,
        le=1.0,
        description="share of pedestrians that do not see the robot (seeded per episode)",
    )
    # time
    dt: float = Field(0.05, gt=0.0, description="physics step (s)")
    max_episode_s: float = Field(90.0, gt=0.0, description="cap on every episode's budget")
    # per-episode time budget: max(min_s, factor · geodesic / robot_nominal_speed + extra_s)
    time_budget_factor: float = Field(2.5, gt=0.0)
    time_budget_extra_s: float = Field(10.0, ge=0.0)
    time_budget_min_s: float = Field(20.0, gt=0.0)
    # tasks
    success_radius_pointnav: float = Field(1.0, gt=0.0)
    success_radius_vln: float = Field(3.0, gt=0.0)
    geodesic_min_m: float = Field(4.0, gt=0.0)
    geodesic_max_m: float = Field(14.0, gt=0.0)
    geodesic_target_m: tuple[float, float] = Field(
        (5.0, 11.5), description="start-goal geodesic is drawn uniformly in this range"
    )
    goal_object_max_m: float = Field(1.0, gt=0.0, description="VLN goal distance to target edge")
    path_spacing_m: float = Field(0.25, gt=0.0)
    split_seeds: dict[str, tuple[int, int]] = Field(
        default_factory=lambda: dict(DEFAULT_SPLIT_SEEDS)
    )

    @model_validator(mode="after")
    def _check(self) -> SimSettings:
        if self.depth_min >= self.depth_max:
            raise ValueError(f"depth_min {self.depth_min} must be < depth_max {self.depth_max}")
        if self.ped_min > self.ped_max:
            raise ValueError(f"ped_min {self.ped_min} must be <= ped_max {self.ped_max}")
        if self.geodesic_min_m >= self.geodesic_max_m:
            raise ValueError("geodesic_min_m must be < geodesic_max_m")
        if set(self.split_seeds) != set(SPLITS):
            raise ValueError(
                f"split_seeds must name exactly {SPLITS}, got {sorted(self.split_seeds)}"
            )
        ranges = sorted(self.split_seeds.values())
        for (a0, a1), (b0, _) in itertools.pairwise(ranges):
            if a1 > b0 or a0 >= a1:
                raise ValueError(f"split seed ranges overlap or are empty: {self.split_seeds}")
        return self

    @property
    def max_steps(self) -> int:
        """Physics steps in one episode at most (the cap on every episode's budget)."""
        return round(self.max_episode_s / self.dt)

    def time_budget_s(self, geodesic_m: float) -> float:
        """An episode's time budget from its start-goal geodesic (s), capped by max_episode_s."""
        t = self.time_budget_factor * float(geodesic_m) / self.robot_nominal_speed
        return min(max(self.time_budget_min_s, t + self.time_budget_extra_s), self.max_episode_s)

    def episode_max_steps(self, geodesic_m: float) -> int:
        """`EpisodeSpec.max_steps` of an episode with this geodesic (the single source of truth)."""
        return math.ceil(self.time_budget_s(geodesic_m) / self.dt - 1e-9)

    def success_radius(self, task: str) -> float:
        if task == "pointnav":
            return self.success_radius_pointnav
        if task == "vln":
            return self.success_radius_vln
        raise ValueError(f"unknown task {task!r}; expected one of {TASKS}")

    def split_range(self, split: str) -> tuple[int, int]:
        try:
            return self.split_seeds[split]
        except KeyError:
            raise ValueError(f"unknown split {split!r}; expected one of {SPLITS}") from None
