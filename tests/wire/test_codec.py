"""Round trips, validation on both sides, zero-copy arrays and the no-torch import rule."""

from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import replace
from typing import Any

import msgpack
import numpy as np
import pytest
from hypothesis import given, settings
from wire_samples import MESSAGES, samples

from sparkd.wire import (
    EXT_NDARRAY,
    FIELD_SPECS,
    MAX_MESSAGE_BYTES,
    MESSAGE_TYPES,
    ClockTick,
    Instruction,
    Message,
    Obs,
    PlanTraj,
    VlmHidden,
    VlmToken,
    WireError,
    decode,
    encode,
)


def _raw(msg: Message) -> dict[str, Any]:
    """The msgpack map of an encoded message, ext arrays left as ExtType."""
    out: dict[str, Any] = msgpack.unpackb(encode(msg), raw=False)
    return out


def _pack(obj: dict[str, Any]) -> bytes:
    return msgpack.packb(obj, use_bin_type=True)  # type: ignore[no-any-return]


@settings(max_examples=300, deadline=None)
@given(MESSAGES)
def test_round_trip_every_type(msg: Message) -> None:
    data = encode(msg)
    back = decode(data)
    assert type(back) is type(msg)
    assert back == msg
    assert encode(back) == data


def test_samples_cover_every_type() -> None:
    assert {type(m) for m in samples()} == set(MESSAGE_TYPES.values())


def test_array_fields_keep_dtype_shape_and_values() -> None:
    obs = samples()[0]
    assert isinstance(obs, Obs)
    back = decode(encode(obs))
    assert isinstance(back, Obs)
    for name in ("rgb", "depth", "pose"):
        a, b = getattr(obs, name), getattr(back, name)
        assert b.dtype == a.dtype and b.shape == a.shape
        np.testing.assert_array_equal(a, b)


def test_decoded_array_is_a_read_only_view_of_the_payload() -> None:
    hidden = np.random.default_rng(1).standard_normal((8, 4096)).astype(np.float16)
    msg = VlmHidden(stamp=0.0, available=0.0, cycle=0, k=0, layers=tuple(range(8)), hidden=hidden)
    back = decode(encode(msg))
    assert isinstance(back, VlmHidden)
    arr = back.hidden
    assert not arr.flags.owndata and not arr.flags.writeable and arr.flags.aligned
    base: Any = arr
    while isinstance(base, np.ndarray):
        base = base.base
    # The array's memory is the ext payload msgpack handed over: header + data, nothing copied.
    assert isinstance(base, bytes)
    assert len(base) - arr.nbytes < 64
    assert np.shares_memory(arr, np.frombuffer(base, np.uint8))


def test_non_contiguous_arrays_encode() -> None:
    traj = samples()[5]
    assert isinstance(traj, PlanTraj)
    strided = replace(traj, traj=np.asfortranarray(traj.traj))
    assert not strided.traj.flags.c_contiguous
    assert decode(encode(strided)) == traj


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"type": "vlm/tokens"}, "unknown message type"),
        ({"type": 3}, "unknown message type"),
        ({"v": 2}, "unknown schema version"),
        ({"v": True}, "unknown schema version"),
        ({"k": "1"}, r"VlmToken.k: expected int"),
        ({"k": True}, r"VlmToken.k: expected int"),
        ({"k": -1}, r"VlmToken.k: -1 outside"),
        ({"final": 1}, r"VlmToken.final: expected bool"),
        ({"stamp": math.nan}, r"VlmToken.stamp: not finite"),
        ({"available": -math.inf}, r"VlmToken.available: not finite"),
        ({"text": "x" * 257}, r"VlmToken.text: length 257"),
        ({"extra": 1}, "unknown fields"),
    ],
)
def test_decode_rejects_bad_fields(change: dict[str, Any], match: str) -> None:
    obj = _raw(samples()[2])
    obj.update(change)
    with pytest.raises(WireError, match=match):
        decode(_pack(obj))


def test_decode_rejects_missing_field() -> None:
    obj = _raw(samples()[2])
    del obj["cycle"]
    with pytest.raises(WireError, match="missing fields \\['cycle'\\]"):
        decode(_pack(obj))


def _ext(dtype: str, shape: tuple[int, ...], body: bytes, code: int = EXT_NDARRAY) -> Any:
    head = dtype.encode().ljust(4, b"\0") + bytes([len(shape), 0, 0, 0])
    head += b"".join(n.to_bytes(4, "little") for n in shape)
    head += b"\0" * (-len(head) % 8)
    return msgpack.ExtType(code, head + body)


@pytest.mark.parametrize(
    ("hidden", "match"),
    [
        (_ext("<f4", (2, 16), bytes(128)), r"VlmHidden.hidden: dtype <f4, expected <f2"),
        (_ext("<i8", (2, 16), bytes(256)), "dtype .* not allowed"),
        (_ext(">f2", (2, 16), bytes(64)), "dtype .* not allowed"),
        (_ext("<f2", (2, 16), bytes(63)), "needs 64 bytes, got 63"),
        (_ext("<f2", (2, 16), bytes(64), code=7), "unknown msgpack ext type 7"),
        (_ext("<f2", (2, 8, 2), bytes(64)), r"shape \(2, 8, 2\), expected"),
        (_ext("<f2", (65, 1), bytes(130)), r"shape \(65, 1\)"),
        (_ext("<f2", (2, 16385), bytes(2 * 16385 * 2)), r"shape \(2, 16385\)"),
        (_ext("<f2", (2**31, 2**31), bytes(8)), "needs"),
        (_ext("<f2", (2, 1), np.array([1, np.inf], np.float16).tobytes()), "nan or inf"),
        (_ext("<f2", (2, 1), np.array([np.nan, 0], np.float16).tobytes()), "nan or inf"),
        (b"\0" * 64, "VlmHidden.hidden: expected ndarray, got bytes"),
    ],
)
def test_decode_rejects_bad_arrays(hidden: Any, match: str) -> None:
    obj = _raw(samples()[3])
    obj["hidden"] = hidden
    with pytest.raises(WireError, match=match):
        decode(_pack(obj))


def test_decode_checks_cross_field_consistency() -> None:
    obj = _raw(samples()[3])
    obj["layers"] = [1, 2, 3]
    with pytest.raises(WireError, match="hidden has 2 rows, layers 3"):
        decode(_pack(obj))


@pytest.mark.parametrize("data", [b"", b"\xc1", b"\x91" * 10_000, b"\xdd\xff\xff\xff\xff", "str"])
def test_decode_rejects_garbage(data: Any) -> None:
    with pytest.raises(WireError):
        decode(data)


def test_decode_rejects_oversized_payload() -> None:
    with pytest.raises(WireError, match="bytes >"):
        decode(bytes(MAX_MESSAGE_BYTES + 1))


def test_decode_accepts_memoryview_and_bytearray() -> None:
    msg = samples()[3]
    data = encode(msg)
    assert decode(memoryview(data)) == msg
    assert decode(bytearray(data)) == msg


def test_float_fields_accept_ints_on_the_wire() -> None:
    obj = _raw(samples()[7])
    obj["sim_time"] = 2
    back = decode(_pack(obj))
    assert isinstance(back, ClockTick)
    assert back.sim_time == 2.0 and isinstance(back.sim_time, float)


@pytest.mark.parametrize(
    ("msg", "match"),
    [
        (Instruction(stamp=0.0, episode_id="e", text="x" * 4097), "Instruction.text: length"),
        (Instruction(v=2, stamp=0.0, episode_id="e", text="x"), r"Instruction.v: 2"),
        (Instruction(stamp=math.inf, episode_id="e", text="x"), "stamp: not finite"),
        (ClockTick(stamp=0.0, tick=1, sim_time=0.0, dt=0.0), r"ClockTick.dt: 0.0 not > 0"),
        (ClockTick(stamp=0.0, tick=True, sim_time=0.0, dt=0.1), "ClockTick.tick: expected int"),
        (ClockTick(seq=-1, stamp=0.0, tick=1, sim_time=0.0, dt=0.1), "ClockTick.seq"),
        (
            VlmToken(stamp=0, available=0, cycle=0, k=0, token_id=2**63, text="", final=False),
            "token_id",
        ),
    ],
)
def test_encode_rejects_bad_scalars(msg: Message, match: str) -> None:
    with pytest.raises(WireError, match=match):
        encode(msg)


def test_encode_rejects_bad_arrays() -> None:
    obs = samples()[0]
    assert isinstance(obs, Obs)
    bad: dict[str, Any] = {
        "depth": obs.depth.astype(np.float32),  # wrong dtype: no silent conversion
        "pose": np.array([0.0, np.nan, 0.0]),
        "rgb": np.zeros((1025, 5, 3), np.uint8),
    }
    for name, value in bad.items():
        with pytest.raises(WireError, match=f"Obs.{name}"):
            encode(replace(obs, **{name: value}))
    with pytest.raises(WireError, match=r"rgb .* and depth .* differ"):
        encode(replace(obs, rgb=np.zeros((3, 5, 3), np.uint8)))
    with pytest.raises(WireError, match="not a wire message"):
        encode(object())  # type: ignore[arg-type]


def test_numpy_scalars_are_normalised() -> None:
    msg = ClockTick(seq=np.int64(3), stamp=np.float32(0.5), tick=np.uint8(2), sim_time=1, dt=0.05)  # type: ignore[arg-type]
    back = decode(encode(msg))
    assert isinstance(back, ClockTick)
    assert (back.seq, back.stamp, back.tick, back.sim_time) == (3, 0.5, 2, 1.0)
    assert type(back.seq) is int and type(back.sim_time) is float


def test_every_field_has_a_spec() -> None:
    for cls, specs in FIELD_SPECS.items():
        names = [name for name, _ in specs]
        assert names[:2] == ["seq", "stamp"], cls
        assert len(set(names)) == len(names)


def test_messages_are_frozen_and_compare_by_value() -> None:
    a, b = samples(), samples()
    assert a == b
    with pytest.raises(AttributeError):
        a[2].seq = 5  # type: ignore[misc]
    hidden = a[3]
    assert isinstance(hidden, VlmHidden)
    assert hidden != replace(hidden, hidden=hidden.hidden + np.float16(1))


@pytest.mark.parametrize(
    ("module", "banned"),
    [("sparkd.wire", ("torch", "zenoh")), ("sparkd_client", ("torch", "zenoh"))],
)
def test_import_is_light(module: str, banned: tuple[str, ...]) -> None:
    code = (
        f"import sys, {module}, sparkd_client.wire\n"
        f"bad = [m for m in {banned!r} if m in sys.modules]\n"
        "assert not bad, bad\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)
