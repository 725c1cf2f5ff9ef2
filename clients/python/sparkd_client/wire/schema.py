"""Wire message types: one frozen dataclass per zenoh key (docs/contracts.md, DESIGN §2).

Every message carries `v` (schema version), `seq` (the publisher's counter; build messages with
`seq=0`, the bus publisher replaces it) and `stamp` (clock time of creation, s). Outputs of the
models also carry `available`: the virtual time at which a consumer may see them (DESIGN §3).
Fields are keyword-only. Each field's dataclass metadata holds its wire spec (dtype, shape
bounds, ranges); `encode` and `decode` enforce them. Arrays are compared by value in `==`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import ClassVar

import numpy as np
import numpy.typing as npt

from sparkd_client.wire.errors import WireError
from sparkd_client.wire.fields import (
    CHUNK_RE,
    INT64_MAX,
    INT64_MIN,
    ArrayField,
    BoolField,
    Field,
    FloatField,
    FloatMapField,
    IntField,
    IntTupleField,
    StrField,
)

SCHEMA_VERSION = 1

# Shape bounds (inclusive). Generous for the embedded models, small enough that a hostile
# payload cannot make a receiver allocate much.
MAX_IMAGE_SIDE = 1024
MAX_LAYERS = 64  # L, hidden-state layers streamed per token
MAX_HIDDEN_DIM = 16384  # D
MAX_SLOTS = 64  # N
MAX_SLOT_DIM = 4096  # d
MAX_HORIZON = 256  # H, trajectory waypoints
MAX_CANDIDATES = 256  # N_c
MAX_TEXT = 4096  # instruction characters
MAX_TOKEN_TEXT = 256
MAX_ID = 128  # episode ids
MAX_METRICS = 256

_U8 = np.dtype("|u1")
_F16 = np.dtype("<f2")
_F32 = np.dtype("<f4")
_F64 = np.dtype("<f8")

_NAT = IntField(0, INT64_MAX)  # seq, cycle, k, frame, tick
_ANY_INT = IntField(INT64_MIN, INT64_MAX)
_TIME = FloatField()
_SECONDS = FloatField(min=0.0)
_FLAG = BoolField()
_EPISODE = StrField(MAX_ID)
_SIDE = (1, MAX_IMAGE_SIDE)


def wire(f: Field) -> dict[str, Field]:
    """Dataclass field metadata carrying the wire spec `f`."""
    return {"wire": f}


@dataclass(frozen=True, kw_only=True, eq=False)
class WireMessage:
    """Base of all wire messages (use the `Message` union in annotations)."""

    TYPE: ClassVar[str] = ""  # the type tag on the wire; also the key suffix for robot keys
    SCHEMA_VERSION: ClassVar[int] = SCHEMA_VERSION

    v: int = SCHEMA_VERSION
    seq: int = field(default=0, metadata=wire(_NAT))
    stamp: float = field(metadata=wire(_TIME))

    def check(self) -> None:
        """Cross-field consistency; raise `WireError`. Per-field specs are checked first."""

    def __eq__(self, other: object) -> bool:
        if type(other) is not type(self):
            return NotImplemented
        for f in fields(self):
            a, b = getattr(self, f.name), getattr(other, f.name)
            if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
                if not (
                    isinstance(a, np.ndarray)
                    and isinstance(b, np.ndarray)
                    and a.dtype == b.dtype
                    and np.array_equal(a, b)
                ):
                    return False
            elif a != b:
                return False
        return True

    __hash__ = None  # type: ignore[assignment]


@dataclass(frozen=True, kw_only=True, eq=False)
class Obs(WireMessage):
    """One RGB-D observation with the robot pose (x, y, yaw) in the world frame."""

    TYPE: ClassVar[str] = "obs"
    episode_id: str = field(metadata=wire(_EPISODE))
    frame: int = field(metadata=wire(_NAT))
    rgb: npt.NDArray[np.uint8] = field(
        metadata=wire(ArrayField(_U8, (_SIDE, _SIDE, (3, 3))))
    )  # (H, W, 3)
    depth: npt.NDArray[np.float16] = field(
        metadata=wire(ArrayField(_F16, (_SIDE, _SIDE)))
    )  # (H, W) m
    pose: npt.NDArray[np.float64] = field(metadata=wire(ArrayField(_F64, ((3, 3),))))  # (3,)

    def check(self) -> None:
        if self.rgb.shape[:2] != self.depth.shape:
            raise WireError(f"Obs: rgb {self.rgb.shape} and depth {self.depth.shape} differ")


@dataclass(frozen=True, kw_only=True, eq=False)
class Instruction(WireMessage):
    TYPE: ClassVar[str] = "instruction"
    episode_id: str = field(metadata=wire(_EPISODE))
    text: str = field(metadata=wire(StrField(MAX_TEXT)))


@dataclass(frozen=True, kw_only=True, eq=False)
class VlmToken(WireMessage):
    """Token k of reasoner cycle `cycle`."""

    TYPE: ClassVar[str] = "vlm/token"
    available: float = field(metadata=wire(_TIME))
    cycle: int = field(metadata=wire(_NAT))
    k: int = field(metadata=wire(_NAT))
    token_id: int = field(metadata=wire(_ANY_INT))
    text: str = field(metadata=wire(StrField(MAX_TOKEN_TEXT)))
    final: bool = field(metadata=wire(_FLAG))


@dataclass(frozen=True, kw_only=True, eq=False)
class VlmHidden(WireMessage):
    """Hidden states of the streamed decoder layers after token k: row i is layer `layers[i]`."""

    TYPE: ClassVar[str] = "vlm/hidden"
    available: float = field(metadata=wire(_TIME))
    cycle: int = field(metadata=wire(_NAT))
    k: int = field(metadata=wire(_NAT))
    layers: tuple[int, ...] = field(metadata=wire(IntTupleField(MAX_LAYERS, 1, IntField(0, 4095))))
    hidden: npt.NDArray[np.float16] = field(
        metadata=wire(ArrayField(_F16, ((1, MAX_LAYERS), (1, MAX_HIDDEN_DIM))))
    )  # (L, D)

    def check(self) -> None:
        if self.hidden.shape[0] != len(self.layers):
            raise WireError(
                f"VlmHidden: hidden has {self.hidden.shape[0]} rows, layers {len(self.layers)}"
            )


@dataclass(frozen=True, kw_only=True, eq=False)
class BridgeSlots(WireMessage):
    """Slots R_t after token k of cycle `cycle`, computed for the observation at `obs_stamp`."""

    TYPE: ClassVar[str] = "bridge/slots"
    available: float = field(metadata=wire(_TIME))
    cycle: int = field(metadata=wire(_NAT))
    k: int = field(metadata=wire(_NAT))
    slots: npt.NDArray[np.float32] = field(
        metadata=wire(ArrayField(_F32, ((1, MAX_SLOTS), (1, MAX_SLOT_DIM))))
    )  # (N, d)
    obs_stamp: float = field(metadata=wire(_TIME))
    final: bool = field(metadata=wire(_FLAG))


@dataclass(frozen=True, kw_only=True, eq=False)
class PlanTraj(WireMessage):
    """The chosen trajectory (x, y, yaw; robot frame) with its candidates and scores.

    `slot_cycle`/`slot_k` name the slot version used (-1 when none), `slot_age` its age in s.
    """

    TYPE: ClassVar[str] = "plan/traj"
    available: float = field(metadata=wire(_TIME))
    traj: npt.NDArray[np.float32] = field(
        metadata=wire(ArrayField(_F32, ((1, MAX_HORIZON), (3, 3))))
    )  # (H, 3)
    candidates: npt.NDArray[np.float32] = field(
        metadata=wire(ArrayField(_F32, ((0, MAX_CANDIDATES), (1, MAX_HORIZON), (3, 3))))
    )  # (Nc, H, 3)
    scores: npt.NDArray[np.float32] = field(
        metadata=wire(ArrayField(_F32, ((0, MAX_CANDIDATES),)))
    )  # (Nc,)
    slot_cycle: int = field(metadata=wire(IntField(-1, INT64_MAX)))
    slot_k: int = field(metadata=wire(IntField(-1, INT64_MAX)))
    slot_age: float = field(metadata=wire(_TIME))
    obs_stamp: float = field(metadata=wire(_TIME))
    compute_s: float = field(metadata=wire(_SECONDS))
    fallback: bool = field(metadata=wire(_FLAG))

    def check(self) -> None:
        nc = self.candidates.shape[0]
        if self.candidates.shape[1:] != self.traj.shape or self.scores.shape != (nc,):
            raise WireError(
                f"PlanTraj: traj {self.traj.shape}, candidates {self.candidates.shape} and "
                f"scores {self.scores.shape} do not agree"
            )


@dataclass(frozen=True, kw_only=True, eq=False)
class Metrics(WireMessage):
    TYPE: ClassVar[str] = "metrics"
    episode_id: str = field(metadata=wire(_EPISODE))
    values: Mapping[str, float] = field(metadata=wire(FloatMapField(MAX_METRICS)))


@dataclass(frozen=True, kw_only=True, eq=False)
class ClockTick(WireMessage):
    """Tick `tick` of the sim clock: virtual time advances to `sim_time` in steps of `dt`."""

    TYPE: ClassVar[str] = "clock"
    tick: int = field(metadata=wire(_NAT))
    sim_time: float = field(metadata=wire(_TIME))
    dt: float = field(metadata=wire(FloatField(positive=True)))


@dataclass(frozen=True, kw_only=True, eq=False)
class ClockAck(WireMessage):
    """`component` finished the work of tick `tick`."""

    TYPE: ClassVar[str] = "clock/ack"
    tick: int = field(metadata=wire(_NAT))
    component: str = field(metadata=wire(StrField(64, 1, CHUNK_RE)))


Message = (
    Obs
    | Instruction
    | VlmToken
    | VlmHidden
    | BridgeSlots
    | PlanTraj
    | Metrics
    | ClockTick
    | ClockAck
)

MESSAGE_TYPES: Mapping[str, type[WireMessage]] = {
    cls.TYPE: cls
    for cls in (
        Obs,
        Instruction,
        VlmToken,
        VlmHidden,
        BridgeSlots,
        PlanTraj,
        Metrics,
        ClockTick,
        ClockAck,
    )
}

# (name, spec) of every field but `v`, in declaration order, per message class.
FIELD_SPECS: Mapping[type[WireMessage], tuple[tuple[str, Field], ...]] = {
    cls: tuple((f.name, f.metadata["wire"]) for f in fields(cls) if f.name != "v")
    for cls in MESSAGE_TYPES.values()
}
