"""Embedded VLM training: answer the instruction with the privileged reasoning text.

Samples are the VLN train rollouts of `sparkd.train.data` (8-frame histories 0.5 s apart).
Teacher-forced cross-entropy on the answer tokens. Augmentation: mirror every frame and swap the
words left <-> right in instruction and answer (directions stay true to the mirrored view).
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

import numpy as np
import torch

from sparkd.models.reasoning import answer_vocabulary
from sparkd.models.tokenizer import WordTokenizer
from sparkd.models.vlm import TinyVlm, VlmConfig, VlmReasoner
from sparkd.train.common import fit, metadata, setup, state_file
from sparkd.train.data import history_index

log = logging.getLogger(__name__)

_SWAP = {"left": "right", "right": "left"}


def mirror_text(text: str) -> str:
    return " ".join(_SWAP.get(w, w) for w in text.split(" "))


class VlmBatcher:
    """Tokenised VLN samples; `batch(idx, flip)` -> frames (B,F,3,S,S), prompt (B,P), answer (B,A)."""

    def __init__(self, data: dict[str, np.ndarray], tok: WordTokenizer, cfg: VlmConfig) -> None:
        self.data, self.tok, self.cfg = data, tok, cfg
        self.hist = history_index(data["episode"], cfg.n_frames)  # (S, F)
        self.n = len(data["episode"])
        self._enc: dict[tuple[int, bool], tuple[list[int], list[int]]] = {}

    def _encode(self, i: int, flip: bool) -> tuple[list[int], list[int]]:
        key = (i, flip)
        if key not in self._enc:
            ins, ans = str(self.data["instruction"][i]), str(self.data["answer"][i])
            if flip:
                ins, ans = mirror_text(ins.lower()), mirror_text(ans)
            a = [*self.tok.encode(ans)[: self.cfg.max_answer], self.tok.eos_id]
            a = a + [self.tok.pad_id] * (self.cfg.max_answer + 1 - len(a))
            self._enc[key] = (self.tok.prompt(ins, self.cfg.max_instr_words), a)
        return self._enc[key]

    def frames(self, idx: np.ndarray, flip: np.ndarray) -> torch.Tensor:
        f = torch.as_tensor(self.data["rgb"][self.hist[idx]])  # (B, F, h, w, 3) uint8
        x = f.permute(0, 1, 4, 2, 3).float() / 255.0  # (B, F, 3, h, w)
        fl = torch.as_tensor(flip)[:, None, None, None, None]
        return torch.where(fl, x.flip(-1), x)

    def batch(
        self, idx: np.ndarray, flip: np.ndarray
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        enc = [self._encode(int(i), bool(f)) for i, f in zip(idx, flip, strict=True)]
        prompt = torch.tensor([e[0] for e in enc])
        answer = torch.tensor([e[1] for e in enc])
        return self.frames(idx, flip), prompt, answer


def build_tokenizer(instructions: np.ndarray, answers: np.ndarray) -> WordTokenizer:
    texts = [
        *answer_vocabulary(),
        *map(str, np.unique(instructions)),
        *map(str, np.unique(answers)),
    ]
    return WordTokenizer.build(texts)


def concat_samples(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The keys both sample sets share (per-sample arrays only), b after a; b's episode ids are
    shifted past a's so histories never cross the boundary."""
    n_a, n_b = len(a["episode"]), len(b["episode"])
    keys = [k for k in a if k in b and len(a[k]) == n_a and len(b[k]) == n_b]
    out = {}
    for k in keys:
        va, vb = a[k], b[k]
        if k == "episode":
            vb = vb.astype(va.dtype) + int(va.max()) + 1
        if va.dtype.kind == "U" or vb.dtype.kind == "U":
            va, vb = va.astype(str), vb.astype(str)
        out[k] = np.concatenate([va, vb])
    return out


def init_from(path: str, data: dict[str, np.ndarray]) -> tuple[TinyVlm, WordTokenizer]:
    """The checkpoint's model, its vocabulary extended (appended) by the data's unseen words."""
    from sparkd.models.tokenizer import words

    r = VlmReasoner.load(path or None)
    vocab = r.tokenizer.to_list()
    seen = set(vocab)
    texts = [*map(str, np.unique(data["instruction"])), *map(str, np.unique(data["answer"]))]
    new = sorted({w for t in texts for w in words(t)} - seen)
    tok = WordTokenizer([*vocab, *new])
    cfg = VlmConfig(**{**r.cfg.__dict__, "vocab_size": max(r.cfg.vocab_size, len(tok))})
    model = TinyVlm(cfg)
    old = r.model.state_dict()
    own = model.state_dict()
    with torch.no_grad():
        for k, v in old.items():
            if own[k].shape == v.shape:
                own[k].copy_(v)
            else:  # embedding / tied LM head: copy the old rows
                own[k][: v.shape[0]].copy_(v)
    model.load_state_dict(own)
    model.train()
    log.info("vlm init from %r: vocab %d -> %d (+%s)", path, len(vocab), len(tok), new)
    return model, tok


def weighted_answer_loss(
    model: TinyVlm,
    frames: torch.Tensor,
    prompt: torch.Tensor,
    answer: torch.Tensor,
    tok: WordTokenizer,
    head_w: float,
    rest_w: torch.Tensor | None = None,
) -> torch.Tensor:
    """Teacher-forced CE (as `TinyVlm.answer_loss`) with the tokens up to the second '.' (the
    `head` and `target` clauses: which way, toward which object) weighted by `head_w`; `rest_w`
    (one weight per row, default 1) weights the tokens after it."""
    logits, _ = model(frames, torch.cat([prompt, answer[:, :-1]], dim=1))
    pred = logits[:, -answer.shape[1] :]
    ce = torch.nn.functional.cross_entropy(
        pred.flatten(0, 1), answer.flatten(), ignore_index=tok.pad_id, reduction="none"
    ).view(answer.shape)
    dot = tok.index.get(".", -1)
    seen = torch.cumsum((answer == dot).int(), dim=1)  # dots up to and including each token
    rest = torch.ones(answer.shape[0]) if rest_w is None else rest_w
    w = torch.where(seen - (answer == dot).int() < 2, head_w, rest[:, None])
    w = w * (answer != tok.pad_id).float()
    return (ce * w).sum() / w.sum().clamp(min=1.0)


def answer_accuracy(r: VlmReasoner, b: VlmBatcher, idx: np.ndarray) -> dict[str, float]:
    """Greedy answers vs labels on `idx`: exact match, first clause (heading), action clause."""
    frames, prompt, answer = b.batch(idx, np.zeros(len(idx), bool))
    toks, _ = r.model.greedy(frames, prompt, b.cfg.max_answer + 1, b.tok.eos_id, b.tok.pad_id)
    exact = head = act = 0
    for i in range(len(idx)):
        pred = b.tok.decode(toks[i].tolist())
        want = b.tok.decode(answer[i].tolist())
        exact += pred == want
        head += pred.split(" . ")[0] == want.split(" . ")[0]
        act += pred.split(" . ")[-1] == want.split(" . ")[-1]
    n = max(1, len(idx))
    return {"exact": exact / n, "heading": head / n, "action": act / n}


def train_vlm(
    data: dict[str, np.ndarray],
    out: Path,
    *,
    steps: int = 1500,
    batch: int = 16,
    lr: float = 1e-3,
    seed: int = 0,
    resume: bool = False,
    state_dir: Path | None = None,
    cfg: VlmConfig | None = None,
    progress: bool = False,
    val: dict[str, np.ndarray] | None = None,
    data_meta: dict[str, Any] | None = None,
    init: str | None = None,
    extra: dict[str, np.ndarray] | None = None,
    extra_frac: float = 0.0,
    head_w: float = 1.0,
    extra_rest_w: float = 1.0,
) -> dict[str, Any]:
    """`init`: a VLM checkpoint folder ("" = shipped) to fine-tune (its config and vocabulary,
    extended by the unseen words of the data; new embedding rows start small-random);
    `extra` + `extra_frac`: a second sample set (e.g. `sparkd.train.contrast` pairs) drawn for
    that fraction of every batch; `head_w`: loss weight of the tokens of the first two clauses
    (`head …` and `target …`, up to the second '.') relative to the rest (1 = plain CE);
    `extra_rest_w`: weight of the rest of the `extra` samples' answers (0 = they teach only
    which way and which object: contrast pairs have only nearby objects and would otherwise bias
    the distance and `stop` clauses)."""
    rng = setup(seed)
    if extra is not None:
        data = concat_samples(data, extra)
    if init is not None:
        model, tok = init_from(init, data)
        cfg = model.cfg
    else:
        tok = build_tokenizer(data["instruction"], data["answer"])
        cfg = cfg or VlmConfig()
        cfg = VlmConfig(**{**cfg.__dict__, "vocab_size": len(tok)})
        model = TinyVlm(cfg)
    b = VlmBatcher(data, tok, cfg)
    n_extra = 0 if extra is None else len(extra["episode"])
    n_main = b.n - n_extra

    def loss(_s: int) -> torch.Tensor:
        if n_extra and extra_frac > 0.0:
            k = round(batch * extra_frac)
            idx = np.concatenate(
                [rng.integers(n_main, size=batch - k), n_main + rng.integers(n_extra, size=k)]
            )
        else:
            idx = rng.integers(b.n, size=batch)
        frames, prompt, answer = b.batch(idx, rng.random(batch) < 0.5)
        if head_w == 1.0 and extra_rest_w == 1.0:
            return model.answer_loss(frames, prompt, answer, tok.pad_id)
        rest_w = torch.where(torch.from_numpy(idx >= n_main), extra_rest_w, 1.0)
        return weighted_answer_loss(model, frames, prompt, answer, tok, head_w, rest_w)

    stats = fit(
        {"vlm": model},
        loss,
        steps=steps,
        lr=lr,
        state_path=state_file(out, state_dir),
        resume=resume,
        progress=progress,
        desc="vlm",
    )
    r = VlmReasoner(model, tok)
    if val is not None:
        vb = VlmBatcher(val, tok, cfg)
        stats["val"] = answer_accuracy(r, vb, np.arange(min(200, vb.n)))
    stats["train_acc"] = answer_accuracy(r, b, rng.integers(b.n, size=200))
    meta = metadata(
        model="vlm",
        seed=seed,
        batch=batch,
        lr=lr,
        samples=b.n,
        data=data_meta,
        init=init,
        extra_samples=n_extra,
        extra_frac=extra_frac,
        head_w=head_w,
        extra_rest_w=extra_rest_w,
        **stats,
    )
    r.save(str(out), train_meta=meta)
    log.info("vlm saved to %s: %s", out, stats)
    return meta
