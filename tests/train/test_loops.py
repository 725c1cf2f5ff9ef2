"""A few steps of every training loop on tiny synthetic data make the loss fall; resume works."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from tiny_data import synthetic

from sparkd.models.bridge import LatentBridge
from sparkd.models.critic import CriticConfig, SafetyCritic
from sparkd.models.planner import FlowPlanner, FlowPlannerNet, PlannerConfig
from sparkd.models.vlm import VlmConfig, VlmReasoner
from sparkd.train.bridge import forced_hidden, train_bridge, vlm_hidden
from sparkd.train.common import fit, load_state
from sparkd.train.critic import train_critic
from sparkd.train.planner import train_planner
from sparkd.train.vlm import train_vlm

TINY_P = PlannerConfig(d=16, enc_channels=(4, 8, 8, 16), n_layers=1, n_heads=2)
TINY_C = CriticConfig(d=16, enc_channels=(4, 4, 8, 16), n_layers=1, n_heads=2)
TINY_V = VlmConfig(
    d_model=16,
    n_layers=2,
    n_heads=2,
    vis_channels=(4, 4, 8, 16),
    max_instr_words=6,
    max_answer=10,
    stream_layers=(1,),
)


def test_planner_loop(tmp_path: Path) -> None:
    import sparkd.train.planner as tp

    orig = tp.FlowPlannerNet
    tp.FlowPlannerNet = lambda cfg: orig(TINY_P)  # type: ignore[assignment,misc]
    try:
        meta = train_planner(synthetic(), tmp_path / "planner", steps=60, batch=16, lr=3e-3)
    finally:
        tp.FlowPlannerNet = orig  # type: ignore[misc]
    assert meta["final_loss"] < meta["first_loss"]
    p = FlowPlanner.load(str(tmp_path / "planner"))
    assert p.cfg == TINY_P and (tmp_path / "planner" / "train.json").exists()


def test_critic_loop(tmp_path: Path) -> None:
    d = synthetic()
    meta = train_critic(d, tmp_path / "critic", steps=60, batch=8, lr=3e-3, cfg=TINY_C, val=d)
    assert meta["final_loss"] < meta["first_loss"]
    assert meta["val"]["picked_value"] >= meta["val"]["random_value"]
    SafetyCritic.load(str(tmp_path / "critic"))


def test_vlm_and_bridge_loops(tmp_path: Path) -> None:
    d = synthetic()
    meta = train_vlm(d, tmp_path / "vlm", steps=80, batch=8, lr=3e-3, cfg=TINY_V, val=d)
    assert meta["final_loss"] < 0.7 * meta["first_loss"]
    r = VlmReasoner.load(str(tmp_path / "vlm"))
    _toks, hidden, lengths = vlm_hidden(r, d, batch=10)
    assert hidden.shape[1:] == (TINY_V.max_answer + 1, 1, 16) and (lengths >= 1).all()
    planner = FlowPlannerNet(TINY_P)
    meta = train_bridge(
        planner,
        d,
        hidden,
        lengths,
        d,
        tmp_path / "bridge",
        steps=40,
        batch=8,
        planner_out=tmp_path / "planner",
    )
    assert meta["final_loss"] < meta["first_loss"]
    b = LatentBridge.load(str(tmp_path / "bridge"))
    assert b(hidden[0, :3].astype(np.float32)).shape == (8, 16)
    FlowPlanner.load(str(tmp_path / "planner"))


def test_forced_hidden_of_the_own_answer_is_what_the_streamer_records(tmp_path: Path) -> None:
    d = synthetic()
    train_vlm(d, tmp_path / "vlm", steps=30, batch=8, lr=3e-3, cfg=TINY_V, val=d)
    r = VlmReasoner.load(str(tmp_path / "vlm"))
    toks, hidden, lengths = vlm_hidden(r, d, batch=10)
    own = {**d, "answer": np.array([r.tokenizer.decode(t) for t in toks])}
    toks_f, hidden_f, lengths_f = forced_hidden(r, own, batch=7)
    assert (lengths_f == lengths).all()
    for i, k in enumerate(lengths):
        # an answer cut at max_answer tokens ends with <eos> when forced, not with its next word
        n = min(int(k), TINY_V.max_answer)
        assert (toks_f[i, :n] == toks[i, :n]).all()
        np.testing.assert_allclose(
            hidden_f[i, :k].astype(np.float32), hidden[i, :k].astype(np.float32), atol=2e-2
        )
    # another answer text gives other states from its first differing token on
    _, hidden_l, _ = forced_hidden(r, d, batch=7)
    assert np.abs(hidden_l.astype(np.float32) - hidden_f.astype(np.float32)).max() > 0.1


def test_fit_resume_restores_state(tmp_path: Path) -> None:
    torch.manual_seed(0)
    m = torch.nn.Linear(3, 1)
    x, y = torch.randn(32, 3), torch.randn(32, 1)
    state = tmp_path / "s.safetensors"
    fit(
        {"m": m},
        lambda _s: ((m(x) - y) ** 2).mean(),
        steps=20,
        lr=1e-2,
        state_path=state,
        save_every=10,
    )
    w = m.weight.detach().clone()
    m2 = torch.nn.Linear(3, 1)
    opt = torch.optim.AdamW(m2.parameters())
    assert load_state(state, {"m": m2}, opt) == 20
    torch.testing.assert_close(m2.weight, w)
    stats = fit(
        {"m": m2},
        lambda _s: ((m2(x) - y) ** 2).mean(),
        steps=25,
        lr=1e-2,
        state_path=state,
        resume=True,
    )
    assert stats["steps"] == 25


def test_weighted_answer_loss_rest_weight_zero_ignores_the_later_clauses() -> None:
    """`extra_rest_w=0` (the contrast pairs teach only `head` and `target`): with a zero rest
    weight the loss does not see the answer after the second '.', with weight 1 it does."""
    from sparkd.models.vlm import TinyVlm
    from sparkd.train.vlm import VlmBatcher, build_tokenizer, weighted_answer_loss

    d = synthetic(4)
    d["answer"] = np.array(
        ["head left . target desk . goal far", "head left . target desk . goal near"] * 2
    )
    tok = build_tokenizer(d["instruction"], d["answer"])
    cfg = VlmConfig(**{**TINY_V.__dict__, "vocab_size": len(tok)})
    torch.manual_seed(0)
    model = TinyVlm(cfg)
    frames, prompt, answer = VlmBatcher(d, tok, cfg).batch(np.arange(4), np.zeros(4, bool))
    swapped = answer.clone()
    swapped[0] = answer[1]  # row 0 now says "goal near": the same first two clauses

    def loss(a: torch.Tensor, rest: float) -> float:
        with torch.no_grad():
            return weighted_answer_loss(
                model, frames, prompt, a, tok, 5.0, torch.full((4,), rest)
            ).item()

    assert torch.equal(answer[:, :6], swapped[:, :6]) and not torch.equal(answer, swapped)
    assert abs(loss(answer, 0.0) - loss(swapped, 0.0)) < 1e-6
    assert abs(loss(answer, 1.0) - loss(swapped, 1.0)) > 1e-4
