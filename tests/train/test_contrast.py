"""Instruction-contrastive pairs (sparkd.train.contrast): two samples per pose, each pointing to
its own named object; npz layout accepted by the VLM and bridge loaders."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sparkd.models.reasoning import SIDES
from sparkd.train.contrast import SIDE_WORDS, generate_pairs, head_word, save, traj_heading
from sparkd.train.data import history_index, load


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


@pytest.fixture(scope="module")
def pairs() -> dict[str, np.ndarray]:
    return generate_pairs(3, split="train", poses_per_spec=60, max_specs=6, seed=0)


def test_split_guard() -> None:
    with pytest.raises(ValueError):
        generate_pairs(1, split="test")


def test_pairs_point_to_their_own_object(pairs: dict[str, np.ndarray]) -> None:
    n = len(pairs["t"])
    assert n >= 4 and n % 2 == 0
    for k in range(n // 2):
        a, b = 2 * k, 2 * k + 1
        assert np.array_equal(pairs["rgb"][a], pairs["rgb"][b])  # same observation
        assert pairs["instruction"][a] != pairs["instruction"][b]
        assert head_word(str(pairs["answer"][a])) != head_word(str(pairs["answer"][b]))
        for me, other in ((a, b), (b, a)):
            ans = str(pairs["answer"][me])
            bear = float(pairs["bearing"][me])
            side = SIDE_WORDS[head_word(ans)]
            assert side == 0 or side == np.sign(bear)
            # the target clause: the named object, visible on its own side
            target = ans.split(" . ")[1].split(" ")
            assert target[0] == "target" and target[-2] == "visible" and target[-1] in SIDES
            assert " ".join(target[1:-2]) in str(pairs["instruction"][me])
            want = (
                "left"
                if math.degrees(bear) > 15
                else "right"
                if math.degrees(bear) < -15
                else "ahead"
            )
            assert target[-1] == want
            h = traj_heading(pairs["traj"][me])
            assert abs(_wrap(h - bear)) < abs(_wrap(h - float(pairs["bearing"][other])))


def test_npz_matches_loaders(pairs: dict[str, np.ndarray], tmp_path) -> None:
    ref = {
        "rgb": (np.uint8, (64, 64, 3)),
        "depth": (np.float16, (64, 64)),
        "pose": (np.float32, (3,)),
        "goal": (np.float32, (2,)),
        "traj": (np.float32, (12, 3)),
        "cand": (np.float16, (16, 12, 3)),
        "value": (np.float32, (16,)),
        "t": (np.int32, ()),
        "episode": (np.int32, ()),
    }
    path = tmp_path / "c.npz"
    save(pairs, path)
    d = load(path)
    for k, (dt, shape) in ref.items():
        assert d[k].dtype == dt and d[k].shape[1:] == shape, k
    assert d["answer"].dtype.kind == "U" and d["instruction"].dtype.kind == "U"
    assert d["ep_success"].dtype == bool
    # every sample is its own episode: the VLM history is the current frame repeated
    h = history_index(d["episode"], 8)
    assert np.array_equal(h, np.repeat(np.arange(len(h))[:, None], 8, 1))
    from sparkd.models.vlm import VlmReasoner
    from sparkd.train.vlm import VlmBatcher

    r = VlmReasoner.load()
    frames, _, _ = VlmBatcher(d, r.tokenizer, r.cfg).batch(np.arange(2), np.zeros(2, bool))
    assert frames.shape == (2, 8, 3, 64, 64)
    assert torch_equal_frames(frames)


def torch_equal_frames(frames) -> bool:
    return bool((frames[:, :1] == frames).all())
