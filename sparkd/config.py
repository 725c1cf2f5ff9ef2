"""The sparkd configuration: pydantic models for every section and the one place that resolves it.

`resolve_config(path, overrides, env)` reads a YAML file (default: the shipped
`configs/default.yaml`, which mirrors the model defaults below), applies CLI overrides (dotted
keys, `"planner.period_s": 0.2`), then `SPARKD_*` environment variables (`SPARKD_API__PORT=8601`,
double underscore between levels; `SPARKD_TOKEN` sets `api.token`). The result is a frozen
`SparkdConfig` that `main()` builds once and passes down; nothing reads a global. Any error is a
`ConfigError` naming the offending key, value and where it came from.
"""

from __future__ import annotations

import ipaddress
import itertools
import json
import os
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from sparkd.wire import KeySpace

DEFAULT_CONFIG_PATH = Path(__file__).resolve().parent.parent / "configs" / "default.yaml"
ENV_PREFIX = "SPARKD_"
_ENDPOINT_RE = re.compile(r"[a-z][a-z0-9-]*/\S+")


class ConfigError(ValueError):
    """A configuration value that is missing, unknown or invalid."""

    def __init__(self, message: str, key: str | None = None, value: Any = None) -> None:
        super().__init__(message)
        self.key = key
        self.value = value


class Section(BaseModel):
    """Base of every section: unknown keys are errors, resolved configs are immutable."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class RobotSettings(Section):
    id: str = "robot0"
    key_prefix: str = "sparkd"

    @field_validator("id")
    @classmethod
    def _robot_id(cls, value: str) -> str:
        KeySpace(robot=value)  # raises WireError, a ValueError, naming the problem
        return value

    @field_validator("key_prefix")
    @classmethod
    def _prefix(cls, value: str) -> str:
        KeySpace(prefix=value)
        return value

    def keys(self) -> KeySpace:
        return KeySpace(prefix=self.key_prefix, robot=self.id)


class ZenohSettings(Section):
    mode: Literal["peer", "client", "router"] = "peer"
    listen: list[str] = Field(default_factory=lambda: ["tcp/127.0.0.1:7447"])
    connect: list[str] = Field(default_factory=list)
    multicast_scouting: bool = False

    @field_validator("listen", "connect")
    @classmethod
    def _endpoints(cls, value: list[str]) -> list[str]:
        for endpoint in value:
            if not _ENDPOINT_RE.fullmatch(endpoint):
                raise ValueError(f"{endpoint!r} is not a zenoh endpoint like tcp/HOST:PORT")
        return value

    def json5_entries(self) -> list[tuple[str, str]]:
        """(key, JSON5 value) pairs for `zenoh.Config.insert_json5`."""
        return [
            ("mode", json.dumps(self.mode)),
            ("listen/endpoints", json.dumps(self.listen)),
            ("connect/endpoints", json.dumps(self.connect)),
            ("scouting/multicast/enabled", json.dumps(self.multicast_scouting)),
        ]


class ApiSettings(Section):
    host: str = "127.0.0.1"
    port: int = Field(default=8600, ge=1, le=65535)
    token: str | None = Field(default=None, repr=False)  # bearer token; set via SPARKD_TOKEN
    max_body_bytes: int = Field(default=1 << 20, ge=1024)

    @property
    def is_loopback(self) -> bool:
        if self.host == "localhost":
            return True
        try:
            return ipaddress.ip_address(self.host).is_loopback
        except ValueError:
            return False

    @model_validator(mode="after")
    def _token_off_loopback(self) -> ApiSettings:
        if not self.is_loopback and not self.token:
            raise ValueError(f"binding {self.host!r} (not loopback) requires SPARKD_TOKEN")
        return self


class ClockSettings(Section):
    mode: Literal["wall", "sim"] = "wall"
    dt: float = Field(default=0.05, gt=0, le=10)


class PlannerSettings(Section):
    period_s: float = Field(default=0.1, gt=0)
    n_candidates: int = Field(default=16, ge=1, le=256)
    euler_steps: int = Field(default=5, ge=1, le=100)
    horizon: int = Field(default=12, ge=1, le=256)
    waypoint_dt: float = Field(default=0.25, gt=0)
    traj_ttl_s: float = Field(default=0.5, gt=0)
    max_slot_age_s: float = Field(default=2.0, gt=0)
    route: bool = True  # point goals: plan along a route on the robot's own map (EgoMap)
    recovery: bool = True  # with route: follow the route for a while when the robot stalls
    turn: bool = False  # with route: turn in place while the route's waypoint lies behind
    # with route: the layout prior's cost (`EgoMapConfig.layout_cost`; 0 = off): a
    # never-observed cell the prior calls wall costs 1 + layout_cost * P per metre to cross;
    # `layout_checkpoint` None = the shipped `layout_prior` (for the "learned" source)
    layout_cost: float = Field(default=10.0, ge=0)
    layout_checkpoint: Path | None = None
    # with route: the layout prior as obstacles (`EgoMapConfig.layout_block_p`; null = off):
    # never-observed cells with P >= this block the route while a way round them exists
    layout_block_p: float | None = Field(default=0.5, gt=0, le=1)
    # the prior: "wall_lines" (seen wall-high straight runs go on through the unseen, up to
    # `wall_lines_m`; `EgoMapConfig.layout_source`) or "learned" (`layout_checkpoint`). The
    # default since 2026-12-24, with the walker memory below (val choice, docs/models-journal.md);
    # `layout_cost: 0` with `layout_block_p: null` turns the prior off
    layout_source: Literal["learned", "wall_lines"] = "wall_lines"
    wall_lines_m: float = Field(default=8.0, gt=0)
    # slot goals: turn in place while the slots' intent (`sparkd.models.intent`) is "back" or
    # "sharp left / right"; the probe reads one bridge's slots (`intent_checkpoint`, None = the
    # shipped `intent_label`, which reads the seek front-end's `bridge_label`)
    slot_turn: bool = False
    intent_checkpoint: Path | None = None
    # slot goals: a stalled robot pressed against a seen obstacle of its own map steps off it
    # (`sparkd.models.recovery.SlotRecovery`, the point route's recovery without a route)
    slot_recovery: bool = False
    # point goals with route: a memory of the walkers the camera saw (`sparkd.models.walkers`,
    # tracks kept `walker_keep_s` after last seen); when τ* passes within 0.9 m of one's
    # prediction in the next 2 s, the flow's unvetoed candidate that keeps clear and gets
    # furthest towards the goal replaces it (no escapes off the plan's way)
    walker_memory: bool = True
    walker_keep_s: float = Field(default=2.0, gt=0)
    # slot goals: the same memory (its `walker_keep_s`), with progress along τ*'s own way in
    # place of the goal (`sparkd.models.walkers.slot_goal`), on a map of its own
    slot_walker_memory: bool = False
    # the shipped planner to run: "fast" (a vector field of width 64 distilled from the wide
    # one, `sparkd train distill`; the default since 2026-12-23) or "wide" (width 128, the one
    # the bridges were trained against; "default" is its old name); `checkpoint` (a folder)
    # takes precedence
    variant: Literal["wide", "fast"] = "fast"
    # benchmark workers set this (`sparkd.bench.learned`): under the sim clock, compute a plan
    # while the driver steps its world and release it before the next tick's ack; exact only
    # for a driver that reads plans after each tick and acts on them from the next tick on
    # (never with the daemon's simulator, where it is ignored)
    compute_ahead: bool = False
    checkpoint: Path | None = None  # a planner checkpoint folder; None = the shipped `variant`
    critic_checkpoint: Path | None = None  # a safety critic checkpoint folder; None = shipped

    @field_validator("checkpoint", "critic_checkpoint", "intent_checkpoint", "layout_checkpoint")
    @classmethod
    def _checkpoint(cls, value: Path | None) -> Path | None:
        if value is not None and not (Path(value) / "model.safetensors").is_file():
            raise ValueError(f"{value} is not a checkpoint folder (no model.safetensors in it)")
        return value

    @field_validator("variant", mode="before")
    @classmethod
    def _old_variant_name(cls, value: object) -> object:
        return "wide" if value == "default" else value  # the wide planner's name until 2026-12-23


class ReasonerSettings(Section):
    min_cycle_s: float = Field(default=0.5, ge=0)
    max_tokens: int = Field(default=32, ge=1, le=4096)
    frames: int = Field(default=8, ge=1, le=64)
    stream_layers: list[int] | None = None  # decoder layers to stream; None = the model's default
    # "embedded": the shipped VLM (or the checkpoint folder `model_path`); "hf": a transformers
    # VLM or causal LM from the local folder `model_path` (extra `hf`), which needs a bridge
    # trained on its hidden states (`sparkd train bridge --hf PATH --out DIR`)
    backend: Literal["embedded", "hf"] = "embedded"
    model_path: Path | None = None
    bridge_checkpoint: Path | None = None  # None = the shipped bridge (embedded VLM only)
    meanpool_checkpoint: Path | None = None  # the `meanpool` method's bridge, likewise
    device: str = "cpu"  # hf: torch device of the model (e.g. "cuda")
    dtype: Literal["float32", "float16", "bfloat16"] = "float32"  # hf: weights' dtype
    # who says the answer the VLM streams: "vlm", its own decoding; "seek", the perception and
    # search front-end (`sparkd.models.seeker`: target detector, evidence on the own map,
    # frontier search), teacher-forced through the VLM, with the bridge trained on such answers
    # (shipped `bridge_label` / `bridge_meanpool_label` unless bridge_checkpoint /
    # meanpool_checkpoint is set); embedded backend only
    front_end: Literal["vlm", "seek"] = "vlm"
    detector_checkpoint: Path | None = None  # seek: None = the shipped target detector
    # seek: refuse to stop at an object whose measured top does not fit the target's name
    # (`sparkd.models.extent`, the seeker's `size_check`)
    seek_size_check: bool = True
    # seek: the answer names no heading further off the robot's than this many degrees (the
    # seeker's `turn_clamp_deg`; None: the waypoint's bearing as it lies)
    seek_turn_clamp_deg: float | None = Field(default=None, gt=0.0, le=180.0)
    # seek: the room recogniser (`sparkd.models.room_net`) steers the search toward the room the
    # instruction names and refuses estimates it reads as another room (the seeker's `room_net`)
    seek_room_net: bool = False
    # seek_room_net and seek_room_extents: None = the shipped room recogniser
    room_net_checkpoint: Path | None = None
    # seek: the own map split into rooms, each read whole by that recogniser; estimates in a room
    # read as another kind than the named one are refused and its frontiers cost more (the
    # seeker's `room_extents`, `sparkd.models.room_extents`; the default from 2026-12-24 21:13 to
    # 2026-12-25 00:42 UTC, and with the hold below from 06:36 to 07:20 UTC: each time its
    # confirmation on fresh val failed on contacts, docs/models.md)
    seek_room_extents: bool = False
    # seek_room_extents: hold such an estimate instead of refuting it, release it when its room
    # reads as the named kind again, and release all when the search runs out (the seeker's
    # `extents_hold`): +4.0 [+1.5, +6.7] SR over 480 paired fresh val episodes, then +2.1
    # [-0.2, +4.4] SR with +1.0 [-1.0, +3.1] contacts over 480 more (pooled +3.0 [+1.2, +4.8] SR,
    # +0.1 contacts); +0.0 SR and +4.5 [+1.0, +8.0] contacts on its one test shot
    seek_extents_hold: bool = False
    # seek: the route to a target estimate starts on a copy of the explorer's map, everything seen
    # so far, instead of an empty map (the seeker's `route_memory`)
    seek_route_memory: bool = False
    # seek: the explorer's map predicts unseen stretches of seen straight walls, for its routes
    # and its frontiers (the seeker's `wall_lines`)
    seek_wall_lines: bool = False
    # seek: the frontier search's bonus for a wide frontier, metres off its cost per metre of its
    # length, at most 3 (the seeker's `explore_gain`; 0: the nearest frontier)
    seek_frontier_gain: float = Field(default=0.0, ge=0.0)
    # seek: at a re-pick the current frontier is kept unless another costs this many metres less
    # (the seeker's `explore_hold_m`; 0: the cheapest each time)
    seek_frontier_hold_m: float = Field(default=0.0, ge=0.0)

    @field_validator("detector_checkpoint", "room_net_checkpoint")
    @classmethod
    def _checkpoint(cls, value: Path | None) -> Path | None:
        if value is not None and not (Path(value) / "model.safetensors").is_file():
            raise ValueError(f"{value} is not a checkpoint folder (no model.safetensors in it)")
        return value

    @field_validator("stream_layers")
    @classmethod
    def _layers(cls, value: list[int] | None) -> list[int] | None:
        if value is not None and (not value or len(value) > 64 or min(value) < 0):
            raise ValueError("stream_layers must be 1..64 non-negative layer indices")
        return value

    @model_validator(mode="after")
    def _hf(self) -> ReasonerSettings:
        if self.backend == "hf" and (self.model_path is None or self.bridge_checkpoint is None):
            raise ValueError(
                "backend hf needs model_path (a local transformers model folder) and "
                "bridge_checkpoint (a bridge trained on its hidden states: "
                "sparkd train bridge --hf PATH --out DIR)"
            )
        if self.front_end == "seek" and self.backend != "embedded":
            raise ValueError(
                "front_end seek teacher-forces its answers through the embedded VLM; "
                "backend hf streams only the model's own answers"
            )
        if self.backend == "embedded" and self.device != "cpu":
            raise ValueError("the embedded VLM runs on the CPU; device is for backend hf")
        if self.seek_extents_hold and not self.seek_room_extents:
            raise ValueError(
                "seek_extents_hold changes the room extents' veto: set seek_room_extents too"
            )
        return self


class LatencySettings(Section):
    model: str = "zero"  # zero | measured | profile:NAME (configs/latency/NAME.yaml)
    scale: float = Field(default=1.0, gt=0)  # multiplies measured costs

    @field_validator("model")
    @classmethod
    def _spec(cls, value: str) -> str:
        if value in ("zero", "measured") or re.fullmatch(r"profile:[A-Za-z0-9_.\-]+", value):
            return value
        raise ValueError(f"{value!r} is not zero, measured or profile:NAME")


class SimSettings(Section):
    camera_width: int = Field(default=128, ge=8, le=1024)
    camera_height: int = Field(default=96, ge=8, le=1024)
    fov_deg: float = Field(default=90.0, gt=0, lt=180)


class SeedRange(Section):
    """Episode seeds `start <= seed < stop` of one split."""

    start: int = Field(ge=0)
    stop: int

    @model_validator(mode="after")
    def _ordered(self) -> SeedRange:
        if self.stop <= self.start:
            raise ValueError(f"empty seed range [{self.start}, {self.stop})")
        return self


class SplitsSettings(Section):
    train: SeedRange = SeedRange(start=0, stop=100_000)
    val: SeedRange = SeedRange(start=100_000, stop=110_000)
    test: SeedRange = SeedRange(start=200_000, stop=210_000)

    @model_validator(mode="after")
    def _disjoint(self) -> SplitsSettings:
        ranges = sorted((r.start, r.stop, name) for name, r in self.items())
        for (_, stop, a), (start, _, b) in itertools.pairwise(ranges):
            if start < stop:
                raise ValueError(f"seed ranges of {a} and {b} overlap")
        return self

    def items(self) -> list[tuple[str, SeedRange]]:
        return [("train", self.train), ("val", self.val), ("test", self.test)]


class BenchSettings(Section):
    out: Path = Path("runs/bench")
    workers: int = Field(default=1, ge=1, le=256)


class ModelsSettings(Section):
    asset_dir: Path | None = None  # None = the checkpoints shipped in sparkd/assets


class SparkdConfig(Section):
    robot: RobotSettings = RobotSettings()
    zenoh: ZenohSettings = ZenohSettings()
    api: ApiSettings = ApiSettings()
    clock: ClockSettings = ClockSettings()
    planner: PlannerSettings = PlannerSettings()
    reasoner: ReasonerSettings = ReasonerSettings()
    latency: LatencySettings = LatencySettings()
    sim: SimSettings = SimSettings()
    splits: SplitsSettings = SplitsSettings()
    bench: BenchSettings = BenchSettings()
    models: ModelsSettings = ModelsSettings()

    @property
    def keys(self) -> KeySpace:
        return self.robot.keys()

    @model_validator(mode="after")
    def _slot_turn(self) -> SparkdConfig:
        p, r = self.planner, self.reasoner
        if p.slot_turn and p.intent_checkpoint is None and r.front_end != "seek":
            raise ValueError(
                "planner.slot_turn with the shipped intent probe needs reasoner.front_end seek "
                "(it reads the slots of the seek front-end's bridge_label); for another bridge "
                "set planner.intent_checkpoint (python -m sparkd.train.intent --bridge ...)"
            )
        return self


def _load_yaml(path: Path) -> dict[str, Any]:
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ConfigError(f"cannot read config {path}: {exc}") from exc
    except yaml.YAMLError as exc:
        raise ConfigError(f"config {path} is not valid YAML: {exc}") from exc
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"config {path} must be a mapping, got {type(data).__name__}")
    return data


def _parse_text(key: str, text: str) -> Any:
    """Text from the CLI or the environment: `null` is None (turns off an optional setting,
    e.g. `planner.layout_block_p=null`), JSON for lists and maps, else left to pydantic."""
    if text.strip() == "null":
        return None
    if text.strip()[:1] in ("[", "{"):
        try:
            return json.loads(text)
        except json.JSONDecodeError as exc:
            raise ConfigError(f"{key} = {text!r}: not valid JSON ({exc})", key, text) from None
    return text


def _set(data: dict[str, Any], key: str, value: Any) -> None:
    parts = key.split(".")
    if not all(parts):
        raise ConfigError(f"bad config key {key!r}", key, value)
    node = data
    for i, part in enumerate(parts[:-1]):
        child = node.setdefault(part, {})
        if not isinstance(child, dict):
            where = ".".join(parts[: i + 1])
            raise ConfigError(f"{key}: {where} is not a section", key, value)
        node = child
    node[parts[-1]] = value


def env_overrides(env: Mapping[str, str]) -> dict[str, tuple[str, str]]:
    """{dotted key: (value, variable)} from `SPARKD_SECTION__FIELD` variables and SPARKD_TOKEN.

    Other variables under SPARKD_ (no double underscore) are not configuration and are ignored.
    """
    out: dict[str, tuple[str, str]] = {}
    for name, value in sorted(env.items()):
        if name == "SPARKD_TOKEN":
            out["api.token"] = (value, name)
        elif name.startswith(ENV_PREFIX) and "__" in name:
            out[name[len(ENV_PREFIX) :].lower().replace("__", ".")] = (value, name)
    return out


def parse_overrides(items: Sequence[str]) -> dict[str, str]:
    """`["planner.period_s=0.2", ...]` (e.g. repeated `--set` flags) to a dict."""
    out: dict[str, str] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"override {item!r} is not KEY=VALUE", item)
        out[key.strip()] = value
    return out


def _error(exc: ValidationError, sources: Mapping[str, str]) -> ConfigError:
    lines = []
    first_key: str | None = None
    first_value: Any = None
    for err in exc.errors():
        key = ".".join(str(p) for p in err["loc"])
        value = err.get("input")
        source = sources.get(key, "")
        value_text = "" if isinstance(value, dict) else f" = {value!r:.80}"
        lines.append(f"{key}{value_text}{source}: {err['msg']}")
        if first_key is None:
            first_key, first_value = key, value
    return ConfigError("invalid config: " + "; ".join(lines), first_key, first_value)


def resolve_config(
    path: str | Path | None = None,
    overrides: Mapping[str, Any] | None = None,
    env: Mapping[str, str] | None = None,
) -> SparkdConfig:
    """YAML file, then CLI `overrides` (dotted keys), then `SPARKD_*` variables of `env`."""
    if path is not None:
        file = Path(path)
        if not file.is_file():
            raise ConfigError(f"config file {file} does not exist", "config", str(file))
        data = _load_yaml(file)
    elif DEFAULT_CONFIG_PATH.is_file():
        file, data = DEFAULT_CONFIG_PATH, _load_yaml(DEFAULT_CONFIG_PATH)
    else:  # an installed wheel without the repo: the model defaults are the shipped defaults
        file, data = None, {}
    layers: list[tuple[str, Any, str]] = [
        (key, value, " (from override)") for key, value in (overrides or {}).items()
    ]
    env_items = env_overrides(os.environ if env is None else env).items()
    layers += [(key, value, f" (from env {name})") for key, (value, name) in env_items]
    sources: dict[str, str] = {}
    for key, value, source in layers:
        if not isinstance(key, str):
            raise ConfigError(f"override key {key!r} is not a string", str(key), value)
        _set(data, key, _parse_text(key, value) if isinstance(value, str) else value)
        sources[key] = source
    try:
        return SparkdConfig.model_validate(data)
    except ValidationError as exc:
        err = _error(exc, sources)
        if file is not None:
            err.args = (f"{err.args[0]} [config file {file}]",)
        raise err from None
