"""The transformers backend on tiny randomly initialised real architectures, built offline."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

tf = pytest.importorskip("transformers")
tokenizers = pytest.importorskip("tokenizers")

from tiny_hf import save_causal, save_llava, text_cfg, tiny_tokenizer  # noqa: E402

from sparkd.models.hf import HfReasoner, decoder_layers, default_stream_layers  # noqa: E402


def reference_greedy(r: HfReasoner, frames: np.ndarray | None, text: str, n: int) -> list[int]:
    inputs = r._inputs(frames, text)
    with torch.inference_mode():
        out = r.model.generate(**inputs, max_new_tokens=n, do_sample=False, min_new_tokens=n)
    return out[0, inputs["input_ids"].shape[1] :].tolist()


@pytest.mark.parametrize("arch", ["llama", "qwen2"])
def test_causal_lm_streams_tokens_with_hidden(tmp_path: Path, arch: str) -> None:
    r = HfReasoner.load(save_causal(tmp_path, arch))
    assert len(decoder_layers(r.model)) == 4
    assert r.stream_layers == default_stream_layers(4) == (2,)
    steps = list(r.generate(None, "walk to the desk", max_tokens=6))
    assert [s.k for s in steps] == list(range(1, len(steps) + 1))
    assert steps[-1].final and not any(s.final for s in steps[:-1])
    for s in steps:
        assert s.hidden.shape == (1, 32) and s.hidden.dtype == np.float32
    # token-by-token decoding with the cache reproduces transformers' own greedy generate
    ref = reference_greedy(r, None, "walk to the desk", len(steps))
    ids = [s.token_id for s in steps]
    assert ids == ref[: len(ids)]


def test_causal_lm_hidden_matches_output_hidden_states(tmp_path: Path) -> None:
    r = HfReasoner.load(save_causal(tmp_path, "llama"), stream_layers=(1, 2))
    first = next(iter(r.generate(None, "walk to the desk", max_tokens=1)))
    inputs = r._inputs(None, "walk to the desk")
    with torch.inference_mode():
        out = r.model(**inputs, output_hidden_states=True)
    # hidden_states[i + 1] is the output of decoder layer i
    want = torch.stack([out.hidden_states[i + 1][0, -1] for i in (1, 2)]).numpy()
    np.testing.assert_allclose(first.hidden, want, rtol=1e-4, atol=1e-5)


def test_streaming_off_yields_same_tokens_without_hidden(tmp_path: Path) -> None:
    r = HfReasoner.load(save_causal(tmp_path, "qwen2"))
    on = [s.token_id for s in r.generate(None, "turn left", max_tokens=5)]
    r.streaming = False
    steps = list(r.generate(None, "turn left", max_tokens=5))
    assert [s.token_id for s in steps] == on
    assert all(s.hidden.shape == (0, 32) for s in steps)


def test_llava_vlm_streams_with_image(tmp_path: Path) -> None:
    check_vlm_stream(HfReasoner.load(save_llava(tmp_path)), max_tokens=5, min_steps=1)


def check_vlm_stream(r: HfReasoner, max_tokens: int, min_steps: int) -> None:
    """Token-by-token decoding with the image reproduces transformers' greedy `generate`, every
    step carries the stream-layer hidden, and the image matters (another picture changes it)."""
    frames = np.random.default_rng(0).integers(0, 255, (8, 64, 64, 3), dtype=np.uint8)
    steps = list(r.generate(frames, "walk to the desk", max_tokens=max_tokens))
    assert len(steps) >= min_steps and all(s.hidden.shape == (1, 32) for s in steps)
    ref = reference_greedy(r, frames, "walk to the desk", len(steps))
    assert [s.token_id for s in steps] == ref[: len(steps)]
    other = next(iter(r.generate(255 - frames, "walk to the desk", max_tokens=1)))
    assert not np.allclose(other.hidden, steps[0].hidden)


QWEN_SPECIAL = ("<|image_pad|>", "<|vision_start|>", "<|vision_end|>", "<|video_pad|>")


class TinyQwen2VLProcessor:
    """What `Qwen2VLProcessor` does for one image: expand the image pad token to the number of
    merged patches between vision start/end, and mark the image tokens in `mm_token_type_ids`.
    (The real processor cannot be built here: its video half needs torchvision, which the CPU
    torch build has no wheel beside.) The model and the image processor are the real ones."""

    image_token = "<|image_pad|>"

    def __init__(self, image_processor: object, tokenizer: object) -> None:
        self.image_processor, self.tokenizer = image_processor, tokenizer

    def __call__(self, images: list, text: str, return_tensors: str = "pt") -> dict:
        enc = self.image_processor(images=images, return_tensors=return_tensors)
        n = int(enc["image_grid_thw"][0].prod()) // self.image_processor.merge_size**2
        wrapped = "<|vision_start|>" + self.image_token * n + "<|vision_end|>"
        t = self.tokenizer(text.replace(self.image_token, wrapped), return_tensors=return_tensors)
        image_id = self.tokenizer.convert_tokens_to_ids(self.image_token)
        return {
            "input_ids": t["input_ids"],
            "attention_mask": t["attention_mask"],
            "pixel_values": enc["pixel_values"],
            "image_grid_thw": enc["image_grid_thw"],
            "mm_token_type_ids": (t["input_ids"] == image_id).int(),
        }


def tiny_qwen2vl() -> HfReasoner:
    torch.manual_seed(0)
    tok = tiny_tokenizer(QWEN_SPECIAL)
    ids = {t: tok.convert_tokens_to_ids(t) for t in QWEN_SPECIAL}
    text = {
        **text_cfg(tf.Qwen2Config, len(tok)).to_dict(),
        "rope_parameters": {"rope_type": "default", "mrope_section": [2, 1, 1], "rope_theta": 1e4},
    }
    for k in ("model_type", "architectures", "transformers_version"):
        text.pop(k, None)
    cfg = tf.Qwen2VLConfig(
        text_config=text,
        vision_config={
            "depth": 2,
            "embed_dim": 32,
            "hidden_size": 32,
            "num_heads": 4,
            "patch_size": 8,
            "spatial_merge_size": 2,
            "temporal_patch_size": 2,
            "mlp_ratio": 2,
        },
        image_token_id=ids["<|image_pad|>"],
        video_token_id=ids["<|video_pad|>"],
        vision_start_token_id=ids["<|vision_start|>"],
        vision_end_token_id=ids["<|vision_end|>"],
    )
    model = tf.Qwen2VLForConditionalGeneration(cfg)
    image_cls = getattr(tf, "Qwen2VLImageProcessorPil", tf.Qwen2VLImageProcessor)
    ip = image_cls(
        size={"shortest_edge": 32 * 32, "longest_edge": 64 * 64},
        patch_size=8,
        merge_size=2,
        temporal_patch_size=2,
    )
    return HfReasoner(model, tok, TinyQwen2VLProcessor(ip, tok))


def test_qwen2vl_mrope_decoding_with_cache_matches_generate() -> None:
    """Qwen2-VL's M-RoPE positions after the prefill come from the model's own rope deltas and
    its cache: a decoding step that passed the full-length attention mask got positions for the
    whole sequence and broke at the first cached token."""
    r = tiny_qwen2vl()
    assert len(decoder_layers(r.model)) == 4 and r.stream_layers == (2,)
    check_vlm_stream(r, max_tokens=6, min_steps=2)


CHAT = (
    "{% for m in messages %}<s> {{ m['role'] }} : "
    "{% if m['content'] is string %}{{ m['content'] }}{% else %}{% for c in m['content'] %}"
    "{% if c['type'] == 'image' %}<image> {% else %}{{ c['text'] }}{% endif %}{% endfor %}"
    "{% endif %} </s>{% endfor %}{% if add_generation_prompt %}<s> assistant :{% endif %}"
)


def test_chat_template_formats_the_prompt_when_the_checkpoint_has_one(tmp_path: Path) -> None:
    """Instruction-tuned checkpoints ship a chat template; the prompt then follows it (for a VLM
    with the image where the template puts it), and `chat=False` gives the bare instruction."""
    path = save_causal(tmp_path, "llama")
    tok = tf.AutoTokenizer.from_pretrained(path, local_files_only=True)
    tok.chat_template = CHAT
    tok.save_pretrained(path)
    r = HfReasoner.load(path)
    ids = r._inputs(None, "walk to the desk")["input_ids"][0].tolist()
    assert r.tokenizer.decode(ids) == "<s> user : walk to the desk </s> <s> assistant :"
    steps = list(r.generate(None, "walk to the desk", max_tokens=4))
    assert [s.token_id for s in steps] == reference_greedy(r, None, "walk to the desk", 4)[:4]
    bare = HfReasoner.load(path, chat=False)._inputs(None, "walk to the desk")["input_ids"][0]
    assert r.tokenizer.decode(bare.tolist(), skip_special_tokens=True) == "walk to the desk"

    vpath = save_llava(tmp_path)
    proc = tf.AutoProcessor.from_pretrained(vpath, local_files_only=True)
    proc.chat_template = CHAT
    proc.save_pretrained(vpath)
    v = HfReasoner.load(vpath)
    frames = np.random.default_rng(0).integers(0, 255, (8, 64, 64, 3), dtype=np.uint8)
    text = v.tokenizer.decode(v._inputs(frames, "walk to the desk")["input_ids"][0].tolist())
    assert text.startswith("<s> user : <image>") and text.endswith(
        "walk to the desk </s> <s> assistant :"
    )
    steps = list(v.generate(frames, "walk to the desk", max_tokens=3))
    assert [s.token_id for s in steps] == reference_greedy(v, frames, "walk to the desk", 3)[:3]


def test_hf_hidden_records_what_the_reasoner_streams(tmp_path: Path) -> None:
    """The bridge's training hidden states (`sparkd.train.bridge.hf_hidden`) are exactly the
    stream the reasoner process publishes for the same frames and instruction."""
    from sparkd.train.bridge import hf_hidden

    r = HfReasoner.load(save_causal(tmp_path, "llama"), stream_layers=(1, 2))
    texts = ["walk to the desk", "turn left", "stop"]
    data = {
        "episode": np.array([0, 0, 1]),
        "rgb": np.zeros((3, 8, 8, 3), np.uint8),
        "instruction": np.array(texts),
    }
    toks, hid, lengths = hf_hidden(r, data, max_tokens=5)
    assert hid.shape == (3, 5, 2, 32) and hid.dtype == np.float16
    for i, text in enumerate(texts):
        steps = list(r.generate(None, text, max_tokens=5))
        assert lengths[i] == len(steps) and toks[i, : len(steps)].tolist() == [
            s.token_id for s in steps
        ]
        want = np.stack([s.hidden for s in steps])
        np.testing.assert_allclose(hid[i, : len(steps)], want, rtol=2e-3, atol=2e-3)


def test_a_missing_model_folder_is_a_clear_error(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match=r"no transformers model at .*missing"):
        HfReasoner.load(tmp_path / "missing")
