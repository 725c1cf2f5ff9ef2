"""`sparkd.wire`: the wire format, re-exported unchanged from the light `sparkd_client.wire`.

The schema lives in the client distribution so a subscriber on another machine needs no torch.

`encode(msg) -> bytes` and `decode(data) -> Message`; `decode` raises `WireError`, and nothing
else, for any input that is not a valid message. See DESIGN §2 and docs/contracts.md.
"""

from sparkd_client.wire import (
    EXT_NDARRAY,
    FIELD_SPECS,
    MAX_MESSAGE_BYTES,
    MESSAGE_TYPES,
    SCHEMA_VERSION,
    BridgeSlots,
    ClockAck,
    ClockTick,
    Instruction,
    KeySpace,
    Message,
    Metrics,
    Obs,
    PlanTraj,
    VlmHidden,
    VlmToken,
    WireError,
    WireMessage,
    check_chunk,
    decode,
    encode,
    message_type_for_key,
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
