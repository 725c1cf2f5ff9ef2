"""Embedded VLM reasoner: a small vision-language causal transformer with a KV cache.

Input: the 8 most recent RGB frames (64×64) + the instruction; output: a reasoning answer of
K ≈ 20 words ending in a discrete action (grammar in `sparkd.models.reasoning`). A CNN shared
across frames turns each frame into a 1×4 row of visual tokens (left to right) (+ frame and cell embeddings);
the sequence is [visual tokens | <bos> instruction <pad>… <sep> | answer <eos>], all causal.
`VlmReasoner.generate` decodes greedily one token at a time and yields a `TokenStep` with the
stream-layer hidden states h_L^(k) captured by `HiddenStreamer`.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from sparkd.models.checkpoint import (
    config_from_dict,
    load_weights,
    read_config,
    resolve,
    save_checkpoint,
    set_eval,
)
from sparkd.models.layers import MLP
from sparkd.models.reasoning import answer_vocabulary
from sparkd.models.streamer import HiddenStreamer
from sparkd.models.tokenizer import WordTokenizer, words

KVCache = list[tuple[torch.Tensor, torch.Tensor]]  # per layer (B, nh, T, hd) keys, values


@dataclass(frozen=True)
class VlmConfig:
    vocab_size: int = 128
    n_frames: int = 8
    image_size: int = 64
    vis_channels: tuple[int, ...] = (16, 32, 64, 128)
    vis_grid: tuple[int, int] = (1, 4)  # visual tokens per frame: rows × cols (left..right)
    d_model: int = 128
    n_layers: int = 6
    n_heads: int = 4
    mlp_ratio: float = 4.0
    max_instr_words: int = 24
    max_answer: int = 32
    stream_layers: tuple[int, ...] = (2, 3, 4)  # 0-based: layers 3–5 of 6, the upper middle

    @property
    def n_visual(self) -> int:
        return self.n_frames * self.vis_grid[0] * self.vis_grid[1]

    @property
    def prompt_len(self) -> int:
        return self.max_instr_words + 2  # <bos> words <sep>

    @property
    def max_len(self) -> int:
        return self.n_visual + self.prompt_len + self.max_answer + 1


@dataclass(frozen=True)
class TokenStep:
    k: int  # 1-based index of the generated token
    token_id: int
    text: str
    hidden: np.ndarray  # float32 (L, D); (0, D) when streaming is off
    final: bool


class VisionEncoder(nn.Module):
    def __init__(self, cfg: VlmConfig) -> None:
        super().__init__()
        layers: list[nn.Module] = []
        c_in = 3
        for c in cfg.vis_channels:
            layers += [nn.Conv2d(c_in, c, 3, stride=2, padding=1), nn.GELU()]
            c_in = c
        self.net = nn.Sequential(*layers)
        self.pool = nn.AdaptiveAvgPool2d(cfg.vis_grid)
        self.proj = nn.Linear(c_in, cfg.d_model)
        g = cfg.vis_grid[0] * cfg.vis_grid[1]
        self.cell = nn.Parameter(torch.zeros(1, 1, g, cfg.d_model))
        self.frame = nn.Parameter(torch.zeros(1, cfg.n_frames, 1, cfg.d_model))
        nn.init.normal_(self.cell, std=0.02)
        nn.init.normal_(self.frame, std=0.02)

    def forward(self, frames: torch.Tensor) -> torch.Tensor:
        b, f = frames.shape[:2]  # frames (B, F, 3, S, S) in [0, 1]
        x = self.pool(self.net(frames.flatten(0, 1)))  # (B*F, C, gr, gc)
        x = self.proj(x.flatten(2).transpose(1, 2))  # (B*F, g, D)
        x = x.view(b, f, -1, x.shape[-1]) + self.cell + self.frame  # (B, F, g, D)
        return x.flatten(1, 2)  # (B, F*g, D)


class CausalSelfAttention(nn.Module):
    def __init__(self, cfg: VlmConfig) -> None:
        super().__init__()
        self.n_heads = cfg.n_heads
        self.qkv = nn.Linear(cfg.d_model, 3 * cfg.d_model)
        self.proj = nn.Linear(cfg.d_model, cfg.d_model)

    def forward(
        self, x: torch.Tensor, cache: tuple[torch.Tensor, torch.Tensor] | None
    ) -> tuple[torch.Tensor, tuple[torch.Tensor, torch.Tensor]]:
        b, t, c = x.shape
        q, k, v = self.qkv(x).split(c, dim=2)
        q, k, v = (z.view(b, t, self.n_heads, -1).transpose(1, 2) for z in (q, k, v))
        if cache is not None:  # append to the past keys/values
            k = torch.cat([cache[0], k], dim=2)  # (B, nh, T_past + t, hd)
            v = torch.cat([cache[1], v], dim=2)
        if cache is None or t == 1:
            # prefill: causal among the new tokens; one-token decode: attends to everything
            y = F.scaled_dot_product_attention(q, k, v, is_causal=cache is None and t > 1)
        else:
            past = k.shape[2] - t
            mask = torch.ones(t, past + t, dtype=torch.bool).tril(diagonal=past)
            y = F.scaled_dot_product_attention(q, k, v, attn_mask=mask)
        return self.proj(y.transpose(1, 2).reshape(b, t, c)), (k, v)


class DecoderBlock(nn.Module):
    def __init__(self, cfg: VlmConfig) -> None:
        super().__init__()
        self.ln1 = nn.LayerNorm(cfg.d_model)
        self.attn = CausalSelfAttention(cfg)
        self.ln2 = nn.LayerNorm(cfg.d_model)
        self.mlp = MLP(cfg.d_model, cfg.mlp_ratio)
        self.cache_out: tuple[torch.Tensor, torch.Tensor] | None = None

    def forward(
        self, x: torch.Tensor, cache: tuple[torch.Tensor, torch.Tensor] | None = None
    ) -> torch.Tensor:
        # Returns only the hidden states (B, T, D) so forward hooks see them directly; the new
        # keys/values are left in `cache_out` for the caller to collect.
        a, self.cache_out = self.attn(self.ln1(x), cache)
        x = x + a
        return x + self.mlp(self.ln2(x))


class TinyVlm(nn.Module):
    def __init__(self, cfg: VlmConfig) -> None:
        super().__init__()
        self.cfg = cfg
        self.vision = VisionEncoder(cfg)
        self.tok_emb = nn.Embedding(cfg.vocab_size, cfg.d_model)
        self.pos_emb = nn.Embedding(cfg.max_len, cfg.d_model)
        self.layers = nn.ModuleList(DecoderBlock(cfg) for _ in range(cfg.n_layers))
        self.ln_f = nn.LayerNorm(cfg.d_model)
        self.lm_head = nn.Linear(cfg.d_model, cfg.vocab_size, bias=False)
        self.lm_head.weight = self.tok_emb.weight  # tied
        self.apply(self._init)

    @staticmethod
    def _init(m: nn.Module) -> None:
        if isinstance(m, nn.Linear | nn.Embedding):
            nn.init.normal_(m.weight, std=0.02)
        if isinstance(m, nn.Linear) and m.bias is not None:
            nn.init.zeros_(m.bias)

    def forward(
        self,
        frames: torch.Tensor | None,  # (B, F, 3, S, S) in [0, 1], only on the first call
        ids: torch.Tensor,  # (B, T)
        cache: KVCache | None = None,
    ) -> tuple[torch.Tensor, KVCache]:
        """Logits (B, T', V) for the new positions (T' = visual + T on prefill), and the cache."""
        x = self.tok_emb(ids)  # (B, T, D)
        if frames is not None:
            x = torch.cat([self.vision(frames), x], dim=1)  # (B, n_visual + T, D)
        past = 0 if cache is None else cache[0][0].shape[2]
        if past + x.shape[1] > self.cfg.max_len:
            raise ValueError(f"sequence of {past + x.shape[1]} > max_len {self.cfg.max_len}")
        x = x + self.pos_emb(torch.arange(past, past + x.shape[1]))
        new_cache: KVCache = []
        for i, layer in enumerate(self.layers):
            x = layer(x, None if cache is None else cache[i])
            assert layer.cache_out is not None
            new_cache.append(layer.cache_out)
            layer.cache_out = None
        return self.lm_head(self.ln_f(x)), new_cache

    def answer_loss(
        self, frames: torch.Tensor, prompt: torch.Tensor, answer: torch.Tensor, pad_id: int
    ) -> torch.Tensor:
        """Teacher-forced cross-entropy on the answer tokens (answer (B, A) ends with <eos>)."""
        logits, _ = self(frames, torch.cat([prompt, answer[:, :-1]], dim=1))
        pred = logits[:, -answer.shape[1] :]  # (B, A, V): position of <sep> predicts answer[0]
        return F.cross_entropy(pred.flatten(0, 1), answer.flatten(), ignore_index=pad_id)

    @torch.inference_mode()
    def greedy(
        self,
        frames: torch.Tensor,  # (B, F, 3, S, S)
        prompt: torch.Tensor,  # (B, P)
        max_tokens: int,
        eos_id: int,
        pad_id: int,
        streamer: HiddenStreamer | None = None,
    ) -> tuple[torch.Tensor, torch.Tensor | None]:
        """Batched greedy decoding: tokens (B, K) (pad after <eos>), hidden (B, K, L, D) or None."""
        logits, cache = self(frames, prompt)
        done = torch.zeros(prompt.shape[0], dtype=torch.bool)
        toks, hids = [], []
        for _ in range(max_tokens):
            nxt = logits[:, -1].argmax(-1)  # (B,)
            if streamer is not None:
                hids.append(streamer.step())  # (B, L, D) of the pass that produced `nxt`
            nxt = torch.where(done, torch.full_like(nxt, pad_id), nxt)
            toks.append(nxt)
            done = done | (nxt == eos_id)
            if bool(done.all()):
                break
            logits, cache = self(None, nxt[:, None], cache)
        hidden = torch.stack(hids, dim=1) if hids else None
        return torch.stack(toks, dim=1), hidden


def frames_tensor(frames: np.ndarray, n_frames: int, size: int) -> torch.Tensor:
    """uint8 (F, h, w, 3), oldest first -> (1, n_frames, 3, size, size) in [0, 1].

    Fewer than n_frames: the oldest frame is repeated in front; more: the newest are kept.
    """
    f = np.asarray(frames)
    if f.ndim == 3:
        f = f[None]
    if len(f) == 0:
        raise ValueError("need at least one frame")
    f = f[-n_frames:]
    if len(f) < n_frames:
        f = np.concatenate([np.repeat(f[:1], n_frames - len(f), axis=0), f], axis=0)
    x = torch.as_tensor(np.ascontiguousarray(f)).permute(0, 3, 1, 2).float() / 255.0
    if x.shape[-2:] != (size, size):
        x = F.interpolate(x, size=(size, size), mode="bilinear", align_corners=False)
    return x[None]


def default_tokenizer() -> WordTokenizer:
    return WordTokenizer.build(answer_vocabulary())


class VlmReasoner:
    """Runtime wrapper: tokenizer + model + hidden streamer; numpy in, TokenSteps out."""

    name = "vlm"

    def __init__(self, model: TinyVlm, tokenizer: WordTokenizer, streaming: bool = True) -> None:
        if len(tokenizer) > model.cfg.vocab_size:
            raise ValueError(f"tokenizer has {len(tokenizer)} words > {model.cfg.vocab_size}")
        self.model = set_eval(model)
        self.cfg = model.cfg
        self.tokenizer = tokenizer
        self.streamer = HiddenStreamer(model.layers, self.cfg.stream_layers, enabled=streaming)

    @classmethod
    def load(cls, path: str | None = None) -> VlmReasoner:
        ckpt = resolve(path, cls.name)
        if ckpt is None:
            tok = default_tokenizer()
            return cls(TinyVlm(VlmConfig(vocab_size=len(tok))), tok)
        raw = read_config(ckpt)
        model = TinyVlm(config_from_dict(VlmConfig, raw))
        load_weights(ckpt, model)
        return cls(model, WordTokenizer(raw["vocab"]))

    def save(self, path: str, train_meta: dict[str, object] | None = None) -> None:
        save_checkpoint(path, self.model, self.cfg, {"vocab": self.tokenizer.to_list()}, train_meta)

    @property
    def stream_layers(self) -> tuple[int, ...]:
        return self.cfg.stream_layers

    @property
    def hidden_dim(self) -> int:
        return self.cfg.d_model

    @property
    def streaming(self) -> bool:
        return self.streamer.enabled

    @streaming.setter
    def streaming(self, on: bool) -> None:
        self.streamer.enabled = on

    def unknown_words(self, text: str) -> list[str]:
        """The words of `text` outside the vocabulary (`generate(say=text)` refuses those)."""
        return [w for w in words(text) if w not in self.tokenizer.index]

    def generate(
        self,
        frames: np.ndarray,
        instruction: str,
        max_tokens: int | None = None,
        say: str | None = None,
    ) -> Iterator[TokenStep]:
        """Greedy decoding with the KV cache; one TokenStep per generated token.

        frames: uint8 (F, h, w, 3), oldest first. The last step has final=True (it is <eos>
        or the max_tokens-th token). `say`: teacher forcing, the answer's tokens are this text's
        (then <eos>) instead of the argmax, so the streamed hidden states are those the VLM has
        when it says that text (e.g. a perception front-end's answer in the VLM's grammar); a
        word outside the vocabulary raises ValueError before anything is computed.
        """
        limit = min(max_tokens or self.cfg.max_answer, self.cfg.max_answer)
        forced: list[int] | None = None
        if say is not None:
            forced = [*self.tokenizer.encode(say), self.tokenizer.eos_id]
            unknown = self.unknown_words(say)
            if unknown:
                raise ValueError(f"words outside the VLM's vocabulary in {say!r}: {unknown}")
        x = frames_tensor(frames, self.cfg.n_frames, self.cfg.image_size)
        prompt = torch.tensor([self.tokenizer.prompt(instruction, self.cfg.max_instr_words)])
        self.streamer.reset()
        empty = np.zeros((0, self.cfg.d_model), np.float32)
        with torch.inference_mode():
            logits, cache = self.model(x, prompt)
        for k in range(1, limit + 1):
            tok = int(logits[0, -1].argmax()) if forced is None else forced[k - 1]
            hidden = self.streamer.step()[0].numpy() if self.streaming else empty  # (L, D)
            final = tok == self.tokenizer.eos_id or k == limit  # a forced answer ends in <eos>
            yield TokenStep(k, tok, self.tokenizer.token_text(tok), hidden, final)
            if final:
                return
            with torch.inference_mode():
                logits, cache = self.model(None, torch.tensor([[tok]]), cache)

    def answer(self, frames: np.ndarray, instruction: str, max_tokens: int | None = None) -> str:
        ids = [s.token_id for s in self.generate(frames, instruction, max_tokens)]
        return self.tokenizer.decode(ids)
