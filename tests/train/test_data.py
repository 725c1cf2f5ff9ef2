"""Training data: perturbations, frame histories, split guard, one real rollout."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sparkd.train.data import history_index, perturb, rotate
from sparkd.train.vlm import mirror_text


def straight() -> np.ndarray:
    t = np.linspace(0.25, 3.0, 12)
    return np.stack([t, 0 * t, 0 * t], -1).astype(np.float32)


def test_rotate_and_perturb() -> None:
    r = rotate(straight(), math.pi / 2)
    np.testing.assert_allclose(r[:, 0], 0, atol=1e-6)
    np.testing.assert_allclose(r[:, 1], straight()[:, 0], atol=1e-6)
    rng = np.random.default_rng(0)
    outs = [perturb(straight(), rng, straight()[::-1].copy()) for _ in range(20)]
    assert all(o.shape == (12, 3) and np.isfinite(o).all() for o in outs)
    assert any(not np.allclose(o, straight()) for o in outs)


def test_history_index_stays_in_episode() -> None:
    ep = np.array([0, 0, 0, 1, 1, 2])
    h = history_index(ep, 3)
    assert h.tolist() == [[0, 0, 0], [0, 0, 1], [0, 1, 2], [3, 3, 3], [3, 3, 4], [5, 5, 5]]


def test_mirror_text_swaps_directions() -> None:
    assert mirror_text("head left . person right near") == "head right . person left near"


def test_test_split_refused(tmp_path: object) -> None:
    from sparkd.train.data import generate

    with pytest.raises(ValueError, match="train"):
        generate("pointnav", "test", 1, "/nonexistent.npz")


@pytest.mark.slow
def test_one_rollout_has_labels() -> None:
    from sparkd.sim.episodes import make_episodes
    from sparkd.train.data import DataSettings, rollout

    spec = make_episodes("vln", "train", 1, seed_offset=3)[0]
    d = rollout(spec, DataSettings(), 0)
    n = len(d["t"])
    assert n > 5
    assert d["rgb"].shape == (n, 64, 64, 3) and d["traj"].shape == (n, 12, 3)
    assert d["cand"].shape[:2] == (n, 16) and d["value"].shape == (n, 16)
    assert all(a.startswith("head ") and "the next action is" in a for a in d["answer"])
    # the expert trajectory is the first critic candidate; it is rarely the least safe
    assert (d["value"][:, 0] >= np.median(d["value"], axis=1)).mean() > 0.5
