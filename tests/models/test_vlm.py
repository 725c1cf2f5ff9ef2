"""Embedded VLM: KV cache equals the full forward, token streaming, tokenizer, answer grammar."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from sparkd.models.reasoning import ReasoningLabels, heading_word
from sparkd.models.tokenizer import SPECIALS, WordTokenizer, words
from sparkd.models.vlm import TinyVlm, VlmConfig, VlmReasoner, frames_tensor

CFG = VlmConfig(
    vocab_size=64,
    d_model=32,
    n_layers=4,
    n_heads=2,
    vis_channels=(8, 8, 16, 16),
    max_instr_words=8,
    max_answer=12,
    stream_layers=(1, 2),
)


@pytest.fixture
def model() -> TinyVlm:
    torch.manual_seed(0)
    return TinyVlm(CFG).eval()


def test_kv_cache_decode_equals_full_forward(model: TinyVlm) -> None:
    frames = torch.rand(2, 8, 3, 64, 64)
    ids = torch.randint(5, 64, (2, 14))
    with torch.no_grad():
        full, _ = model(frames, ids)  # (B, n_visual + 14, V)
        logits, cache = model(frames, ids[:, :10])
        steps = [logits[:, -1]]
        for j in range(10, 14):
            logits, cache = model(None, ids[:, j : j + 1], cache)
            steps.append(logits[:, -1])
    n_vis = CFG.n_visual
    want = full[:, n_vis + 9 :]  # positions 9..13 of the text
    got = torch.stack(steps, dim=1)
    torch.testing.assert_close(got, want, rtol=1e-4, atol=1e-5)
    # a multi-token chunk on top of the cache agrees too
    with torch.no_grad():
        _, cache = model(frames, ids[:, :10])
        chunk, _ = model(None, ids[:, 10:14], cache)
    torch.testing.assert_close(chunk, full[:, n_vis + 10 :], rtol=1e-4, atol=1e-5)


def tiny_reasoner(model: TinyVlm) -> VlmReasoner:
    tok = WordTokenizer.build(["walk to the desk head left right . stop the next action is"])
    return VlmReasoner(model, tok)


def test_generate_streams_token_steps(model: TinyVlm) -> None:
    r = tiny_reasoner(model)
    frames = np.random.default_rng(0).integers(0, 255, (5, 48, 48, 3), dtype=np.uint8)
    steps = list(r.generate(frames, "walk to the desk", max_tokens=6))
    assert 0 < len(steps) <= 6 and steps[-1].final
    assert [s.k for s in steps] == list(range(1, len(steps) + 1))
    for s in steps:
        assert s.hidden.shape == (2, 32) and s.hidden.dtype == np.float32
        assert s.text == r.tokenizer.token_text(s.token_id)
    # batched greedy (used to build training data) gives the same tokens and hidden states
    x = frames_tensor(frames, CFG.n_frames, CFG.image_size)
    prompt = torch.tensor([r.tokenizer.prompt("walk to the desk", CFG.max_instr_words)])
    r.streamer.reset()
    toks, hid = model.greedy(x, prompt, len(steps), r.tokenizer.eos_id, 0, r.streamer)
    assert toks[0, : len(steps)].tolist() == [s.token_id for s in steps]
    assert hid is not None
    np.testing.assert_allclose(
        hid[0, : len(steps)].numpy(), np.stack([s.hidden for s in steps]), atol=1e-5
    )


def test_say_streams_the_hidden_states_of_a_forced_answer(model: TinyVlm) -> None:
    r = tiny_reasoner(model)
    frames = np.random.default_rng(1).integers(0, 255, (8, 48, 48, 3), dtype=np.uint8)
    free = next(iter(r.generate(frames, "walk to the desk")))
    text = "head right . the next action is stop"
    steps = list(r.generate(frames, "walk to the desk", say=text))
    assert [s.text for s in steps] == [*words(text), "<eos>"]
    assert [s.final for s in steps] == [False] * len(words(text)) + [True]
    np.testing.assert_array_equal(steps[0].hidden, free.hidden)  # same prompt, same first state
    # the state at token k depends on the tokens before k only: a text that differs in its
    # 8th word has the same first 8 states and another 9th
    other = list(r.generate(frames, "walk to the desk", say="head right . the next action is walk"))
    for a, b in zip(steps[:8], other[:8], strict=True):
        np.testing.assert_array_equal(a.hidden, b.hidden)
    assert not np.allclose(steps[8].hidden, other[8].hidden)
    # the answer is cut at max_tokens like a free one; unknown words are refused up front
    assert len(list(r.generate(frames, "walk", max_tokens=3, say=text))) == 3
    with pytest.raises(ValueError, match="purple"):
        list(r.generate(frames, "walk", say="head purple"))
    assert r.unknown_words("head purple") == ["purple"] and r.unknown_words(text) == []


def test_saying_its_own_answer_reproduces_the_shipped_vlm_stream() -> None:
    r = VlmReasoner.load()
    frames = np.random.default_rng(2).integers(0, 255, (8, 64, 64, 3), dtype=np.uint8)
    instruction = "Walk towards the desk in the office area. Stop next to the desk."
    own = list(r.generate(frames, instruction))
    assert own[-1].token_id == r.tokenizer.eos_id  # a whole answer of the grammar
    said = list(r.generate(frames, instruction, say=r.tokenizer.decode([s.token_id for s in own])))
    assert [s.token_id for s in said] == [s.token_id for s in own]
    for a, b in zip(own, said, strict=True):
        np.testing.assert_array_equal(a.hidden, b.hidden)


def test_streaming_off_same_tokens_no_hidden(model: TinyVlm) -> None:
    r = tiny_reasoner(model)
    frames = np.zeros((8, 64, 64, 3), np.uint8)
    on = [s.token_id for s in r.generate(frames, "walk", max_tokens=5)]
    r.streaming = False
    assert not r.streamer.enabled
    off = list(r.generate(frames, "walk", max_tokens=5))
    assert [s.token_id for s in off] == on
    assert all(s.hidden.shape == (0, 32) for s in off)
    assert r.stream_layers == (1, 2) and r.hidden_dim == 32


def test_tokenizer_roundtrip_and_prompt_layout() -> None:
    tok = WordTokenizer.build(["Walk to the red desk. Stop!"])
    assert tuple(tok.vocab[:5]) == SPECIALS
    assert words("Walk to the desk.") == ["walk", "to", "the", "desk", "."]
    ids = tok.encode("walk to the red desk .")
    assert tok.decode(ids) == "walk to the red desk ."
    assert tok.encode("purple")[0] == tok.unk_id
    p = tok.prompt("walk to the red desk", 8)
    assert len(p) == 10 and p[0] == tok.bos_id and p[-1] == tok.sep_id
    assert WordTokenizer(tok.to_list()).vocab == tok.vocab
    with pytest.raises(ValueError):
        WordTokenizer(["a", "b"])


def test_answer_grammar_is_coarse_first_and_parseable() -> None:
    from sparkd.sim.world import parse_action

    lab = ReasoningLabels(
        path_bearing=math.radians(35),
        at_goal=False,
        target="brown desk",
        target_bearing=math.radians(20),
        person_bearing=0.0,
        person_dist=1.5,
        goal_dist=6.0,
        free_m=1.0,
    )
    text = lab.answer()
    assert text.startswith("head left . target brown desk visible left . person ahead near")
    assert text.endswith("the next action is turn left 30 degrees")
    assert len(words(text)) >= 16
    act = parse_action(text)
    assert act.kind == "turn_left" and math.isclose(math.degrees(act.angle_rad), 30)
    fwd = ReasoningLabels(0.0, False, None, None, None, None, 1.0, 0.6).answer()
    assert parse_action(fwd).kind == "forward" and parse_action(fwd).distance_m == 0.5
    assert (
        parse_action(ReasoningLabels(0.0, True, None, None, None, None, 0.5, 1).answer()).kind
        == "stop"
    )
    assert heading_word(math.radians(-70), False) == "sharp right"


def test_vlm_answer_loss_falls() -> None:
    torch.manual_seed(0)
    m = TinyVlm(CFG)
    frames = torch.rand(4, 8, 3, 64, 64)
    prompt = torch.randint(5, 64, (4, CFG.prompt_len))
    answer = torch.randint(5, 64, (4, 6))
    opt = torch.optim.Adam(m.parameters(), lr=3e-3)
    losses = []
    for _ in range(40):
        loss = m.answer_loss(frames, prompt, answer, pad_id=0)
        opt.zero_grad()
        loss.backward()
        opt.step()
        losses.append(float(loss.detach()))
    assert losses[-1] < 0.5 * losses[0]
