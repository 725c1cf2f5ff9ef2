"""The zenoh key space (DESIGN §2): every key a sparkd component publishes or subscribes to.

Robot keys live under `{prefix}/{robot}/...`; the sim clock is shared by all robots under
`{prefix}/clock`. The prefix may have several chunks (`lab3/sparkd`); every chunk, the robot id
and component names must match `[A-Za-z0-9_.-]{1,64}`, so no key ever needs escaping and no id
can smuggle a wildcard (`*`, `**`, `$*`) into a key expression.
"""

from __future__ import annotations

from dataclasses import dataclass

from sparkd_client.wire.errors import WireError
from sparkd_client.wire.fields import CHUNK_RE
from sparkd_client.wire.schema import MESSAGE_TYPES, ClockAck, ClockTick, WireMessage


def check_chunk(what: str, chunk: object) -> str:
    """Return `chunk` if it is a valid key chunk, else raise `WireError` naming `what`."""
    if not isinstance(chunk, str) or not CHUNK_RE.fullmatch(chunk):
        raise WireError(f"{what}: {chunk!r:.80} is not a key chunk ([A-Za-z0-9_.-]{{1,64}})")
    return chunk


@dataclass(frozen=True)
class KeySpace:
    prefix: str = "sparkd"
    robot: str = "robot0"

    def __post_init__(self) -> None:
        if not isinstance(self.prefix, str):
            raise WireError(f"key prefix: {self.prefix!r:.80} is not a string")
        for chunk in self.prefix.split("/"):
            check_chunk("key prefix", chunk)
        check_chunk("robot id", self.robot)
        if self.robot == "clock":  # `{prefix}/clock/...` belongs to the shared sim clock
            raise WireError("robot id: 'clock' is reserved")

    @property
    def robot_root(self) -> str:
        return f"{self.prefix}/{self.robot}"

    def robot_key(self, suffix: str) -> str:
        return f"{self.prefix}/{self.robot}/{suffix}"

    @property
    def obs(self) -> str:
        return self.robot_key("obs")

    @property
    def instruction(self) -> str:
        return self.robot_key("instruction")

    @property
    def vlm_token(self) -> str:
        return self.robot_key("vlm/token")

    @property
    def vlm_hidden(self) -> str:
        return self.robot_key("vlm/hidden")

    @property
    def bridge_slots(self) -> str:
        return self.robot_key("bridge/slots")

    @property
    def plan_traj(self) -> str:
        return self.robot_key("plan/traj")

    @property
    def metrics(self) -> str:
        return self.robot_key("metrics")

    @property
    def clock(self) -> str:
        return f"{self.prefix}/clock"

    @property
    def all(self) -> str:
        """Key expression matching everything of this robot (not the shared clock)."""
        return f"{self.prefix}/{self.robot}/**"

    def clock_ack(self, component: str) -> str:
        return f"{self.prefix}/clock/ack/{check_chunk('component', component)}"

    @property
    def clock_ack_all(self) -> str:
        return f"{self.prefix}/clock/ack/*"

    def alive(self, component: str) -> str:
        return self.robot_key(f"alive/{check_chunk('component', component)}")

    def key_for(self, cls: type[WireMessage]) -> str:
        """The key a message of type `cls` is published on (ClockAck: use `clock_ack`)."""
        if cls is ClockTick:
            return self.clock
        if cls is ClockAck or MESSAGE_TYPES.get(cls.TYPE) is not cls:
            raise WireError(f"no single key for {cls.__name__}")
        return self.robot_key(cls.TYPE)

    def message_type(self, key: str) -> type[WireMessage] | None:
        """The message type published on concrete `key` in this key space, or None."""
        if key == self.clock:
            return ClockTick
        ack = f"{self.prefix}/clock/ack/"
        if key.startswith(ack):
            return ClockAck if CHUNK_RE.fullmatch(key[len(ack) :]) else None
        root = f"{self.robot_root}/"
        if not key.startswith(root):
            return None
        cls = MESSAGE_TYPES.get(key[len(root) :])
        return None if cls is None or cls is ClockAck or cls is ClockTick else cls


def message_type_for_key(key: str, prefix: str = "sparkd") -> type[WireMessage] | None:
    """The message type on concrete `key` for any robot under `prefix`, or None."""
    if not key.startswith(prefix + "/"):
        return None
    rest = key[len(prefix) + 1 :]
    if rest == "clock" or rest.startswith("clock/"):
        return KeySpace(prefix).message_type(key)
    robot, _, _ = rest.partition("/")
    if not CHUNK_RE.fullmatch(robot):
        return None
    return KeySpace(prefix, robot).message_type(key)
