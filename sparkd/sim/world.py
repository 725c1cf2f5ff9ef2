"""The dynamic world loop: one episode of robot + ORCA crowd in a static scene, with its trace.

`World(spec, settings)` owns the scene, the robot and the crowd of one `EpisodeSpec`. Time is the
world's own sim time (`world.time`, ticks of `settings.dt`), never the wall clock. Controllers
hand it robot-frame trajectories (`step`) or discrete VLN actions (`step_action`); the world
records every tick into an `EpisodeTrace` from which `sparkd.bench.metrics` computes the metrics.

Termination: the controller calls `stop()` (or a "stop" action); or, with `auto_stop_radius` set
(the oracles' stop rule), the robot comes within that distance of the goal; or a robot–pedestrian
contact (centre distance < r_robot + r_ped) ends the episode as a failure (end_reason "collision",
Falcon's rule; `collision_ends_episode=False` lets it go on); or the episode reaches its time
budget, `spec.max_steps` ticks (set from the geodesic by `SimSettings.episode_max_steps`).
Success = at the end, the geodesic distance to the goal is within `spec.success_radius` and the
episode did not end in a collision. Col (DESIGN §6) counts episodes with at least one contact.
"""

from __future__ import annotations

import hashlib
import math
import re
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from sparkd.sim.config import SimSettings
from sparkd.sim.pedestrians import Crowd, CrowdSettings
from sparkd.sim.robot import EsdfLookup, Robot, RobotSettings

__all__ = [
    "ActionParseError",
    "DiscreteAction",
    "EpisodeTrace",
    "Observation",
    "World",
    "WorldSettings",
    "parse_action",
]


ActionKind = Literal["forward", "turn_left", "turn_right", "stop"]
FORWARD_CM = (25, 50, 75)
TURN_DEG = (15, 30, 45)
_ACTION_RE = re.compile(
    r"(move\s+forward|go\s+forward|forward)\s+(\d+)\s*(?:cm|centimet(?:er|re)s?)"
    r"|turn\s+(left|right)\s+(\d+)\s*(?:deg(?:ree)?s?|°)"
    r"|\b(stop)\b"
)


class ActionParseError(ValueError):
    """The text names no valid discrete VLN action."""


@dataclass(frozen=True)
class DiscreteAction:
    """A VLN-CE style action: forward 25/50/75 cm, turn left/right 15/30/45°, or stop."""

    kind: ActionKind
    distance_m: float = 0.0
    angle_rad: float = 0.0


def parse_action(text: str) -> DiscreteAction:
    """The last action named in `text` ("… the next action is turn left 30 degrees").

    Raises `ActionParseError` (with the text) when no action is named or an amount is not one of
    the discrete values.
    """
    matches = list(_ACTION_RE.finditer(text.lower()))
    if not matches:
        raise ActionParseError(
            f"no action in {text!r}; expected 'move forward 25|50|75 cm', "
            "'turn left|right 15|30|45 degrees' or 'stop'"
        )
    m = matches[-1]
    if m.group(5):
        return DiscreteAction("stop")
    if m.group(1):
        cm = int(m.group(2))
        if cm not in FORWARD_CM:
            raise ActionParseError(f"forward distance {cm} cm in {text!r} not in {FORWARD_CM}")
        return DiscreteAction("forward", distance_m=cm / 100.0)
    deg = int(m.group(4))
    if deg not in TURN_DEG:
        raise ActionParseError(f"turn angle {deg} degrees in {text!r} not in {TURN_DEG}")
    kind: ActionKind = "turn_left" if m.group(3) == "left" else "turn_right"
    return DiscreteAction(kind, angle_rad=math.radians(deg))


@dataclass(frozen=True)
class WorldSettings:
    """Dynamic-world parameters; the shared numbers (radii, dt, camera) come from `SimSettings`."""

    sim: SimSettings = field(default_factory=SimSettings)
    robot: RobotSettings | None = None  # None: derived from `sim`
    crowd: CrowdSettings | None = None  # None: derived from `sim`
    auto_stop_radius: float | None = None  # oracles stop once this close to the goal (m)
    ped_speed_scale: float = 1.0  # multiplies every patrol's speed (calibration knob)
    # Optional extra limit, tighter than spec.max_steps: factor · geodesic / v_max + extra (s).
    # None (default): the episode's own budget `spec.max_steps` is the single source of truth.
    time_limit_factor: float | None = None
    time_limit_extra_s: float = 5.0
    # Falcon convention: a robot–pedestrian contact ends the episode as a failure.
    collision_ends_episode: bool = True
    robot_margin_seen: float = 0.05  # pedestrians keep this much extra room from the robot (m)

    def max_steps(self, spec: Any) -> int:
        steps = int(spec.max_steps)
        if self.time_limit_factor is not None:
            budget = self.time_limit_factor * float(spec.geodesic_m) / self.robot_settings().v_max
            steps = min(steps, math.ceil((budget + self.time_limit_extra_s) / self.sim.dt))
        return steps

    def robot_settings(self) -> RobotSettings:
        return self.robot or RobotSettings(
            radius=self.sim.robot_radius, v_max=self.sim.robot_max_speed
        )

    def crowd_settings(self) -> CrowdSettings:
        return self.crowd or CrowdSettings(
            radius=self.sim.ped_radius,
            time_horizon=self.sim.ped_time_horizon,
            robot_radius_seen=self.sim.robot_radius + self.robot_margin_seen,
            distracted_share=self.sim.ped_distracted_share,
        )


@dataclass(frozen=True)
class Observation:
    rgb: np.ndarray  # (h,w,3) uint8
    depth: np.ndarray  # (h,w) float32, m
    pose: np.ndarray  # (3,) x, y, yaw
    time: float  # world sim time (s)


@dataclass
class EpisodeTrace:
    """Everything the metrics need, one row per recorded tick (the initial state included)."""

    dt: float
    robot_xy: np.ndarray  # (T,2)
    robot_yaw: np.ndarray  # (T,)
    ped_xy: np.ndarray  # (T,P,2)
    ped_radius: float
    robot_radius: float
    goal: np.ndarray  # (2,)
    geodesic_start: float
    geodesic_end: float
    path_length: float
    success: bool
    updates: list[tuple[float, float]] = field(default_factory=list)  # (lat_s, disp_m)
    episode_id: str = ""
    end_reason: str = ""  # "stop" | "auto_stop" | "timeout" | "collision" | "" (not done)
    wall_contacts: int = 0  # ticks with the body against a wall
    ped_contacts: int = 0  # ticks with the body blocked by a pedestrian
    success_radius: float = 0.0

    def hash(self) -> str:
        h = hashlib.sha256()
        for a in (self.robot_xy, self.robot_yaw, self.ped_xy):
            h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
        h.update(np.asarray(self.updates, dtype=np.float64).tobytes())
        return h.hexdigest()


class World:
    """One episode. `reset()` must be called before the first step (it returns an observation)."""

    def __init__(self, spec: Any, settings: WorldSettings | None = None, scene: Any = None) -> None:
        self.spec = spec
        self.settings = settings or WorldSettings()
        if scene is None:
            from sparkd.sim.scenes import make_scene

            scene = make_scene(spec.scene_kind, spec.scene_seed)
        self.scene = scene
        self.esdf = EsdfLookup.from_scene(scene)
        self.dt = float(self.settings.sim.dt)
        self.goal = np.asarray(spec.goal, dtype=np.float64).reshape(2)
        self._goal_field: np.ndarray | None = None
        self.max_steps = self.settings.max_steps(spec)
        self.reset()

    # ---- state ------------------------------------------------------------------------------
    @property
    def goal_field(self) -> np.ndarray:
        """Geodesic distance to the goal (H,W), m; computed once per world."""
        if self._goal_field is None:
            self._goal_field = np.asarray(self.scene.geodesic_to(self.goal), dtype=np.float32)
        return self._goal_field

    def geodesic_from(self, xy: np.ndarray) -> float:
        """Geodesic distance (m) from `xy` to the goal, Euclidean where the field has no value."""
        rc = np.asarray(self.scene.world_to_cell(np.asarray(xy, dtype=np.float64)))
        r, c = int(rc[0]), int(rc[1])
        f = self.goal_field
        euclid = float(np.linalg.norm(np.asarray(xy) - self.goal))
        if 0 <= r < f.shape[0] and 0 <= c < f.shape[1] and np.isfinite(f[r, c]):
            return max(float(f[r, c]), 0.0) if euclid > self.scene.resolution else euclid
        return euclid

    @property
    def pose(self) -> np.ndarray:
        return self.robot.pose.copy()

    @property
    def done(self) -> bool:
        return self._end_reason != ""

    @property
    def steps(self) -> int:
        return self._steps

    def pedestrian_states(self) -> np.ndarray:
        """(P,4) x, y, vx, vy."""
        return self.crowd.states()

    def distance_to_goal(self) -> float:
        return float(np.linalg.norm(self.robot.pose[:2] - self.goal))

    # ---- episode ----------------------------------------------------------------------------
    def reset(self) -> Observation:
        st = self.settings
        start = np.asarray(self.spec.start, dtype=np.float64).reshape(3)
        self.robot = Robot(start, st.robot_settings(), self.esdf)
        patrols = list(self.spec.pedestrians)
        if st.ped_speed_scale != 1.0:
            patrols = [_Scaled(p, st.ped_speed_scale) for p in patrols]
        self.crowd = Crowd(
            self.scene, patrols, st.crowd_settings(), int(self.spec.seed), start[:2], self.dt
        )
        self.time = 0.0
        self._steps = 0
        self._end_reason = ""
        self._plan_obj: object = None
        self._path_length = 0.0
        self._wall_contacts = 0
        self._ped_contacts = 0
        self._robot_xy: list[np.ndarray] = []
        self._robot_yaw: list[float] = []
        self._ped_xy: list[np.ndarray] = []
        self._updates: list[tuple[float, float]] = []
        self._record()
        return self.observe()

    def observe(self) -> Observation:
        rgb, depth = self.scene.renderer().render(*self._camera())
        return Observation(rgb, depth, self.robot.pose.copy(), self.time)

    def surface_ids(self) -> np.ndarray:
        """Privileged: per pixel of the current frame, the id of the surface the camera sees
        (`SceneRenderer.render_with_ids`: scene object index, wall, pedestrian, background)."""
        return self.scene.renderer().render_with_ids(*self._camera())[2]

    def _camera(self) -> tuple[np.ndarray, np.ndarray, float, int, int, float]:
        sim = self.settings.sim
        return (
            self.robot.pose,
            self.crowd.positions,
            self.crowd.settings.radius,
            sim.image_width,
            sim.image_height,
            sim.fov_deg,
        )

    def stop(self) -> None:
        if not self.done:
            self._end_reason = "stop"

    def record_update(self, lat_s: float, disp_m: float) -> None:
        """Staleness hook: one guidance update with its obs→guidance latency and ped displacement."""
        self._updates.append((float(lat_s), float(disp_m)))

    def step(
        self, traj: np.ndarray | None, dt: float | None = None, *, anchor: np.ndarray | None = None
    ) -> None:
        """Advance one tick, tracking `traj` (H,3) in the robot frame; None = brake to a stop.

        A new array object is a new plan, anchored at `anchor` (the pose it was planned from;
        default: the current pose). Passing the same object again keeps following the anchored
        plan, so a stale plan stays put in world coordinates.
        """
        if self.done:
            raise RuntimeError(f"episode {self.spec.episode_id} is over ({self._end_reason})")
        if traj is None:
            if self._plan_obj is not None:
                self.robot.set_plan(None)
                self._plan_obj = None
        elif traj is not self._plan_obj:
            saved = self.robot.pose.copy()
            if anchor is not None:
                self.robot.pose[:] = np.asarray(anchor, dtype=np.float64)
            self.robot.set_plan(traj)
            self.robot.pose[:] = saved
            self._plan_obj = traj
        res = self.robot.step(
            self.dt if dt is None else float(dt), self.crowd.positions, self.crowd.settings.radius
        )
        self._after_move(res.velocity, res.wall_contact, res.ped_contact, dt)

    def step_action(self, action: DiscreteAction | str) -> int:
        """Execute a discrete VLN action over as many ticks as it takes; returns the ticks used."""
        if isinstance(action, str):
            action = parse_action(action)
        if action.kind == "stop":
            self.stop()
            return 0
        rs = self.robot.settings
        self.robot.set_plan(None)
        self._plan_obj = None
        self.robot.v = self.robot.w = 0.0
        ticks = 0
        if action.kind == "forward":
            left = action.distance_m
            while left > 1e-9 and not self.done:
                v = min(rs.v_max, left / self.dt)
                res = self.robot.drive(
                    v, 0.0, self.dt, self.crowd.positions, self.crowd.settings.radius
                )
                left -= v * self.dt
                self._after_move(res.velocity, res.wall_contact, res.ped_contact, None)
                ticks += 1
        else:
            sign = 1.0 if action.kind == "turn_left" else -1.0
            left = action.angle_rad
            while left > 1e-9 and not self.done:
                w = min(rs.w_max, left / self.dt)
                res = self.robot.drive(
                    0.0, sign * w, self.dt, self.crowd.positions, self.crowd.settings.radius
                )
                left -= w * self.dt
                self._after_move(res.velocity, res.wall_contact, res.ped_contact, None)
                ticks += 1
        return ticks

    def _after_move(self, vel: np.ndarray, wall: bool, ped: bool, dt: float | None) -> None:
        dt = self.dt if dt is None else float(dt)
        self._path_length += float(np.linalg.norm(vel)) * dt
        self._wall_contacts += int(wall)
        self._ped_contacts += int(ped)
        self.crowd.step(dt, self.robot.pose[:2], vel)
        self.time += dt
        self._steps += 1
        self._record()
        r = self.settings.auto_stop_radius
        if self.settings.collision_ends_episode and self._in_contact():
            self._end_reason = "collision"
        elif r is not None and self.distance_to_goal() <= r:
            self._end_reason = "auto_stop"
        elif self._steps >= self.max_steps:
            self._end_reason = "timeout"

    def _in_contact(self) -> bool:
        if self.crowd.n == 0:
            return False
        d = np.linalg.norm(self.crowd.positions - self.robot.pose[:2], axis=1)
        return bool(d.min() < self.robot.settings.radius + self.crowd.settings.radius)

    def _record(self) -> None:
        self._robot_xy.append(self.robot.pose[:2].copy())
        self._robot_yaw.append(float(self.robot.pose[2]))
        self._ped_xy.append(self.crowd.positions.copy())

    # ---- results ----------------------------------------------------------------------------
    def trace(self) -> EpisodeTrace:
        p = self.crowd.n
        end = self.geodesic_from(self.robot.pose[:2])
        radius = float(self.spec.success_radius)
        return EpisodeTrace(
            dt=self.dt,
            robot_xy=np.array(self._robot_xy, dtype=np.float64).reshape(-1, 2),
            robot_yaw=np.array(self._robot_yaw, dtype=np.float64),
            ped_xy=np.array(self._ped_xy, dtype=np.float64).reshape(-1, p, 2),
            ped_radius=float(self.crowd.settings.radius),
            robot_radius=float(self.robot.settings.radius),
            goal=self.goal.copy(),
            geodesic_start=float(self.spec.geodesic_m),
            geodesic_end=end,
            path_length=self._path_length,
            success=self.done and end <= radius and self._end_reason != "collision",
            updates=list(self._updates),
            episode_id=str(self.spec.episode_id),
            end_reason=self._end_reason,
            wall_contacts=self._wall_contacts,
            ped_contacts=self._ped_contacts,
            success_radius=radius,
        )

    def trace_hash(self) -> str:
        return self.trace().hash()


@dataclass(frozen=True)
class _Scaled:
    """A patrol with its speed scaled (keeps the episode spec itself untouched)."""

    base: Any
    scale: float

    @property
    def waypoints(self) -> np.ndarray:
        return np.asarray(self.base.waypoints)

    @property
    def speed(self) -> float:
        return float(self.base.speed) * self.scale

    @property
    def pattern(self) -> str:
        return str(self.base.pattern)
