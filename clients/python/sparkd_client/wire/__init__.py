"""sparkd wire format: message schema, msgpack codec and zenoh key space (numpy + msgpack only).

`encode(msg) -> bytes` and `decode(data) -> Message`; `decode` raises `WireError`, and nothing
else, for any input that is not a valid message. See DESIGN §2 and docs/contracts.md.
"""

from sparkd_client.wire.codec import EXT_NDARRAY, MAX_MESSAGE_BYTES, decode, encode
from sparkd_client.wire.errors import WireError
from sparkd_client.wire.keys import KeySpace, check_chunk, message_type_for_key
from sparkd_client.wire.schema import (
    FIELD_SPECS,
    MESSAGE_TYPES,
    SCHEMA_VERSION,
    BridgeSlots,
    ClockAck,
    ClockTick,
    Instruction,
    Message,
    Metrics,
    Obs,
    PlanTraj,
    VlmHidden,
    VlmToken,
    WireMessage,
)

__all__ = [
    "EXT_NDARRAY",
    "FIELD_SPECS",
    "MAX_MESSAGE_BYTES",
    "MESSAGE_TYPES",
    "SCHEMA_VERSION",
    "BridgeSlots",
    "ClockAck",
    "ClockTick",
    "Instruction",
    "KeySpace",
    "Message",
    "Metrics",
    "Obs",
    "PlanTraj",
    "VlmHidden",
    "VlmToken",
    "WireError",
    "WireMessage",
    "check_chunk",
    "decode",
    "encode",
    "message_type_for_key",
]
