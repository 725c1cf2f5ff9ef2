"""Valid sample messages and hypothesis strategies for the wire tests."""

from __future__ import annotations

from typing import Any

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from sparkd.wire import (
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
)


def samples(rng: np.random.Generator | None = None) -> list[Message]:
    """One small valid message of every type."""
    rng = rng or np.random.default_rng(0)
    h, w, nc, horizon = 4, 5, 3, 6
    return [
        Obs(
            seq=1,
            stamp=0.5,
            episode_id="ep-1",
            frame=7,
            rgb=rng.integers(0, 256, (h, w, 3), dtype=np.uint8),
            depth=rng.uniform(0, 10, (h, w)).astype(np.float16),
            pose=np.array([1.0, -2.0, 0.3]),
        ),
        Instruction(seq=2, stamp=0.0, episode_id="ep-1", text="go to the red chair, ünïcode ok"),
        VlmToken(
            seq=3, stamp=1.0, available=1.2, cycle=4, k=1, token_id=42, text=" chair", final=False
        ),
        VlmHidden(
            seq=4,
            stamp=1.0,
            available=1.2,
            cycle=4,
            k=1,
            layers=(3, 7),
            hidden=rng.standard_normal((2, 16)).astype(np.float16),
        ),
        BridgeSlots(
            seq=5,
            stamp=1.0,
            available=1.25,
            cycle=4,
            k=1,
            slots=rng.standard_normal((4, 8)).astype(np.float32),
            obs_stamp=0.9,
            final=True,
        ),
        PlanTraj(
            seq=6,
            stamp=1.3,
            available=1.31,
            traj=rng.standard_normal((horizon, 3)).astype(np.float32),
            candidates=rng.standard_normal((nc, horizon, 3)).astype(np.float32),
            scores=rng.standard_normal(nc).astype(np.float32),
            slot_cycle=4,
            slot_k=1,
            slot_age=0.05,
            obs_stamp=1.25,
            compute_s=0.012,
            fallback=False,
        ),
        Metrics(seq=7, stamp=2.0, episode_id="ep-1", values={"SR": 100.0, "NE": 0.25}),
        ClockTick(seq=8, stamp=2.0, tick=40, sim_time=2.0, dt=0.05),
        ClockAck(seq=9, stamp=2.0, tick=40, component="planner"),
    ]


_finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
_nat = st.integers(0, 2**63 - 1)
_text = st.text(max_size=40)
_ids = st.text(max_size=20)
_chunk = st.from_regex(r"[A-Za-z0-9_.\-]{1,16}", fullmatch=True)


def _arr(dtype: Any, shape: Any) -> st.SearchStrategy[np.ndarray[Any, Any]]:
    kind = np.dtype(dtype).kind
    elements = (
        st.floats(allow_nan=False, allow_infinity=False, width=np.dtype(dtype).itemsize * 8)
        if kind == "f"
        else None
    )
    return hnp.arrays(dtype, shape, elements=elements)


def _dims(lo: int, hi: int) -> st.SearchStrategy[int]:
    return st.integers(lo, hi)


_common: dict[str, Any] = {"seq": _nat, "stamp": _finite}
_out: dict[str, Any] = {**_common, "available": _finite, "cycle": _nat, "k": _nat}


@st.composite
def _obs(draw: st.DrawFn) -> Obs:
    h, w = draw(_dims(1, 6)), draw(_dims(1, 6))
    return Obs(
        seq=draw(_nat),
        stamp=draw(_finite),
        episode_id=draw(_ids),
        frame=draw(_nat),
        rgb=draw(_arr(np.uint8, (h, w, 3))),
        depth=draw(_arr(np.float16, (h, w))),
        pose=draw(_arr(np.float64, (3,))),
    )


@st.composite
def _hidden(draw: st.DrawFn) -> VlmHidden:
    n = draw(_dims(1, 4))
    return VlmHidden(
        **{k: draw(v) for k, v in _out.items()},
        layers=tuple(draw(st.lists(st.integers(0, 4095), min_size=n, max_size=n))),
        hidden=draw(_arr(np.float16, (n, draw(_dims(1, 32))))),
    )


@st.composite
def _traj(draw: st.DrawFn) -> PlanTraj:
    nc, horizon = draw(_dims(0, 4)), draw(_dims(1, 8))
    return PlanTraj(
        **{k: draw(v) for k, v in _common.items()},
        available=draw(_finite),
        traj=draw(_arr(np.float32, (horizon, 3))),
        candidates=draw(_arr(np.float32, (nc, horizon, 3))),
        scores=draw(_arr(np.float32, (nc,))),
        slot_cycle=draw(st.integers(-1, 2**63 - 1)),
        slot_k=draw(st.integers(-1, 2**63 - 1)),
        slot_age=draw(_finite),
        obs_stamp=draw(_finite),
        compute_s=draw(st.floats(0, 1e6)),
        fallback=draw(st.booleans()),
    )


MESSAGES: st.SearchStrategy[Message] = st.one_of(
    _obs(),
    st.builds(Instruction, **_common, episode_id=_ids, text=_text),
    st.builds(
        VlmToken,
        **_out,
        token_id=st.integers(-(2**63), 2**63 - 1),
        text=_text,
        final=st.booleans(),
    ),
    _hidden(),
    st.builds(
        BridgeSlots,
        **_out,
        slots=st.tuples(_dims(1, 4), _dims(1, 16)).flatmap(lambda s: _arr(np.float32, s)),
        obs_stamp=_finite,
        final=st.booleans(),
    ),
    _traj(),
    st.builds(
        Metrics,
        **_common,
        episode_id=_ids,
        values=st.dictionaries(st.text(min_size=1, max_size=10), _finite, max_size=5),
    ),
    st.builds(
        ClockTick,
        **_common,
        tick=_nat,
        sim_time=_finite,
        dt=st.floats(1e-6, 10.0),
    ),
    st.builds(ClockAck, **_common, tick=_nat, component=_chunk),
)
