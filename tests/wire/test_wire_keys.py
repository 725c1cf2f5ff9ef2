"""The key space: every key of DESIGN §2, chunk validation, key -> message type lookup."""

from __future__ import annotations

import pytest

from sparkd.wire import (
    MESSAGE_TYPES,
    BridgeSlots,
    ClockAck,
    ClockTick,
    KeySpace,
    Obs,
    PlanTraj,
    VlmHidden,
    WireError,
    message_type_for_key,
)


def test_default_keys() -> None:
    ks = KeySpace()
    assert ks.obs == "sparkd/robot0/obs"
    assert ks.instruction == "sparkd/robot0/instruction"
    assert ks.vlm_token == "sparkd/robot0/vlm/token"
    assert ks.vlm_hidden == "sparkd/robot0/vlm/hidden"
    assert ks.bridge_slots == "sparkd/robot0/bridge/slots"
    assert ks.plan_traj == "sparkd/robot0/plan/traj"
    assert ks.metrics == "sparkd/robot0/metrics"
    assert ks.clock == "sparkd/clock"
    assert ks.clock_ack("planner") == "sparkd/clock/ack/planner"
    assert ks.alive("reasoner") == "sparkd/robot0/alive/reasoner"
    assert ks.all == "sparkd/robot0/**"


def test_custom_prefix_and_robot() -> None:
    ks = KeySpace(prefix="lab3/sparkd", robot="go2-01")
    assert ks.plan_traj == "lab3/sparkd/go2-01/plan/traj"
    assert ks.clock == "lab3/sparkd/clock"


@pytest.mark.parametrize(
    "kwargs",
    [
        {"robot": ""},
        {"robot": "a/b"},
        {"robot": "*"},
        {"robot": "**"},
        {"robot": "r$*"},
        {"robot": "r#1"},
        {"robot": "r?"},
        {"robot": "x" * 65},
        {"robot": "clock"},
        {"prefix": ""},
        {"prefix": "a//b"},
        {"prefix": "sparkd/"},
        {"prefix": "sp*"},
    ],
)
def test_bad_chunks_are_rejected(kwargs: dict[str, str]) -> None:
    with pytest.raises(WireError):
        KeySpace(**kwargs)


def test_bad_component_is_rejected() -> None:
    with pytest.raises(WireError, match="component"):
        KeySpace().clock_ack("a/b")
    with pytest.raises(WireError, match="component"):
        KeySpace().alive("**")


def test_key_for_and_back() -> None:
    ks = KeySpace(robot="r2")
    for cls in MESSAGE_TYPES.values():
        key = ks.clock_ack("planner") if cls is ClockAck else ks.key_for(cls)
        assert ks.message_type(key) is cls
        assert message_type_for_key(key) is cls
    assert ks.key_for(Obs) == ks.obs and ks.key_for(ClockTick) == ks.clock
    with pytest.raises(WireError):
        ks.key_for(ClockAck)


@pytest.mark.parametrize(
    ("key", "expected"),
    [
        ("sparkd/robot0/vlm/hidden", VlmHidden),
        ("sparkd/robot7/bridge/slots", BridgeSlots),
        ("sparkd/robot0/plan/traj", PlanTraj),
        ("sparkd/clock", ClockTick),
        ("sparkd/clock/ack/sim", ClockAck),
        ("sparkd/clock/ack/a/b", None),
        ("sparkd/robot0/alive/planner", None),
        ("sparkd/robot0/clock", None),
        ("sparkd/robot0", None),
        ("other/robot0/obs", None),
        ("sparkd/*/obs", None),
    ],
)
def test_message_type_for_key(key: str, expected: type | None) -> None:
    assert message_type_for_key(key) is expected
