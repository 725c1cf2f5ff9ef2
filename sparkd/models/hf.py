"""Hugging Face `transformers` backend (extra `hf`): a real causal LM or VLM as the reasoner.

`HfReasoner.load(path)` opens a model saved with `save_pretrained` from a LOCAL folder (never the
network: `local_files_only=True`): a causal LM through `AutoModelForCausalLM`, or a VLM (any
config with a `vision_config`: LLaVA, Qwen2-VL, …) through `AutoModelForImageTextToText` with its
processor. The `HiddenStreamer` hooks the same upper-middle layer subset of the language model's
decoder layers as the embedded reasoner (paper: 16–23 of 32 -> [n/2, 3n/4)), and `generate`
decodes greedily one token per forward pass with the model's KV cache, yielding the same
`TokenStep`s as `sparkd.models.vlm.VlmReasoner`. `device` puts the model on an accelerator
(inputs follow it; the streamed hidden states come back to the CPU as float32).
"""

from __future__ import annotations

import inspect
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from sparkd.models.streamer import HiddenStreamer
from sparkd.models.vlm import TokenStep


def decoder_layers(model: nn.Module) -> nn.ModuleList:
    """The language model's decoder layers: the longest ModuleList named `*.layers`, preferring
    ones outside a vision tower."""
    best: tuple[int, str, nn.ModuleList] | None = None
    for name, mod in model.named_modules():
        if not isinstance(mod, nn.ModuleList) or not name.endswith("layers"):
            continue
        if any(v in name for v in ("vision", "visual", "image")):
            continue
        if best is None or len(mod) > best[0]:
            best = (len(mod), name, mod)
    if best is None:
        raise ValueError(f"no decoder layer list found in {type(model).__name__}")
    return best[2]


def default_stream_layers(n_layers: int) -> tuple[int, ...]:
    """Upper-middle half, 0-based: 32 layers -> 16..23 like the paper; 4 -> (2,)."""
    lo, hi = n_layers // 2, max(n_layers // 2 + 1, (3 * n_layers) // 4)
    return tuple(range(lo, hi))


class HfReasoner:
    def __init__(
        self,
        model: nn.Module,
        tokenizer: Any,
        processor: Any | None = None,
        stream_layers: Sequence[int] | None = None,
        streaming: bool = True,
        chat: bool = True,
        device: str | torch.device = "cpu",
    ) -> None:
        self.device = torch.device(device)
        self.model = model.to(self.device).eval()
        self.chat = chat  # use the checkpoint's chat template, if it has one
        self.tokenizer = tokenizer
        self.processor = processor
        self.layers = decoder_layers(model)
        self._stream_layers = tuple(stream_layers or default_stream_layers(len(self.layers)))
        self.streamer = HiddenStreamer(self.layers, self._stream_layers, enabled=streaming)
        params = inspect.signature(model.forward).parameters
        self._cache_kw = "cache" if "cache" in params else "past_key_values"
        cfg = model.config
        text_cfg = cfg.get_text_config() if hasattr(cfg, "get_text_config") else cfg
        self._hidden_dim = int(text_cfg.hidden_size)
        eos = getattr(text_cfg, "eos_token_id", None) or getattr(tokenizer, "eos_token_id", None)
        self.eos_ids = set(eos if isinstance(eos, list) else [eos] if eos is not None else [])

    @classmethod
    def load(
        cls,
        path: str | Path,
        stream_layers: Sequence[int] | None = None,
        dtype: torch.dtype = torch.float32,
        chat: bool = True,
        device: str | torch.device = "cpu",
    ) -> HfReasoner:
        import transformers as tf

        if not (Path(path) / "config.json").is_file():
            raise FileNotFoundError(
                f"no transformers model at {path} (a local folder written by save_pretrained, "
                "with config.json; models are never downloaded)"
            )
        path = str(path)
        config = tf.AutoConfig.from_pretrained(path, local_files_only=True)
        if getattr(config, "vision_config", None) is not None:
            model = tf.AutoModelForImageTextToText.from_pretrained(
                path, local_files_only=True, dtype=dtype
            )
            processor = tf.AutoProcessor.from_pretrained(path, local_files_only=True)
            return cls(
                model, processor.tokenizer, processor, stream_layers, chat=chat, device=device
            )
        model = tf.AutoModelForCausalLM.from_pretrained(path, local_files_only=True, dtype=dtype)
        tokenizer = tf.AutoTokenizer.from_pretrained(path, local_files_only=True)
        return cls(model, tokenizer, None, stream_layers, chat=chat, device=device)

    @property
    def stream_layers(self) -> tuple[int, ...]:
        return self._stream_layers

    @property
    def hidden_dim(self) -> int:
        return self._hidden_dim

    @property
    def streaming(self) -> bool:
        return self.streamer.enabled

    @streaming.setter
    def streaming(self, on: bool) -> None:
        self.streamer.enabled = on

    def _inputs(self, frames: np.ndarray | None, instruction: str) -> dict[str, torch.Tensor]:
        """The prompt: the model's own chat format when it ships one (instruction-tuned
        checkpoints do; for Qwen2-VL it also wraps the image in its vision start/end tokens),
        else the bare instruction (after the image token, for a VLM)."""
        if self.processor is None or frames is None or len(frames) == 0:
            if self.chat and getattr(self.tokenizer, "chat_template", None):
                text = self.tokenizer.apply_chat_template(
                    [{"role": "user", "content": instruction}],
                    add_generation_prompt=True,
                    tokenize=False,
                )
                enc = self.tokenizer(text, return_tensors="pt", add_special_tokens=False)
            else:
                enc = self.tokenizer(instruction, return_tensors="pt")
            return {"input_ids": enc["input_ids"], "attention_mask": enc["attention_mask"]}
        images = [np.asarray(f) for f in np.asarray(frames)[-1:]]  # newest frame
        if self.chat and getattr(self.processor, "chat_template", None):
            content = [{"type": "image"}, {"type": "text", "text": instruction}]
            text = self.processor.apply_chat_template(
                [{"role": "user", "content": content}], add_generation_prompt=True, tokenize=False
            )
        else:
            text = f"{getattr(self.processor, 'image_token', '<image>')} {instruction}"
        return dict(self.processor(images=images, text=text, return_tensors="pt"))

    def _to_device(self, v: Any) -> Any:
        """A tensor input on the model's device; images (floating point) also in its dtype."""
        if not torch.is_tensor(v):
            return v
        if v.is_floating_point():
            return v.to(self.device, dtype=self.model.dtype)
        return v.to(self.device)

    def _forward(self, inputs: dict[str, Any], cache: Any) -> tuple[torch.Tensor, Any]:
        inputs = {k: self._to_device(v) for k, v in inputs.items()}
        with torch.inference_mode():
            out = self.model(**inputs, **{self._cache_kw: cache}, use_cache=True)
        new_cache = getattr(out, "cache", None)
        if new_cache is None:
            new_cache = getattr(out, "past_key_values", None)
        return out.logits, new_cache

    def generate(
        self, frames: np.ndarray | None, instruction: str, max_tokens: int = 32
    ) -> Iterator[TokenStep]:
        """Greedy decoding, one TokenStep (with the stream-layer hidden) per generated token."""
        inputs = self._inputs(frames, instruction)
        self.streamer.reset()
        empty = np.zeros((0, self.hidden_dim), np.float32)
        logits, cache = self._forward(inputs, None)
        for k in range(1, max_tokens + 1):
            tok = int(logits[0, -1].argmax())
            hidden = self.streamer.step()[0].cpu().numpy() if self.streaming else empty  # (L, D)
            final = tok in self.eos_ids or k == max_tokens
            text = self.tokenizer.decode([tok])
            yield TokenStep(k, tok, text, hidden, final)
            if final:
                return
            # One sequence, no padding: every cached position is attended, so a step needs no
            # attention mask, and without one each model derives the new token's position from
            # its cache (Qwen2-VL adds its M-RoPE delta; a full-length mask there would give
            # positions for the whole sequence and break at the first cached step).
            logits, cache = self._forward({"input_ids": torch.tensor([[tok]])}, cache)
