"""Word-level tokenizer for the benchmark's templated language (instructions and answers).

Text is lower-cased and split on whitespace with punctuation as separate words. The vocabulary
is built from the instruction templates seen in the training split plus the answer grammar
(`sparkd.models.reasoning`), and is stored in the VLM checkpoint's config.json, so a checkpoint
always decodes with the vocabulary it was trained on. Unknown words map to <unk>.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence

PAD, UNK, BOS, SEP, EOS = "<pad>", "<unk>", "<bos>", "<sep>", "<eos>"
SPECIALS = (PAD, UNK, BOS, SEP, EOS)

_SPLIT = re.compile(r"[a-z0-9]+|[^\sa-z0-9]")


def words(text: str) -> list[str]:
    """'Walk to the desk. Stop!' -> ['walk', 'to', 'the', 'desk', '.', 'stop', '!']"""
    return _SPLIT.findall(text.lower())


class WordTokenizer:
    def __init__(self, vocab: Sequence[str]) -> None:
        if tuple(vocab[: len(SPECIALS)]) != SPECIALS:
            raise ValueError(f"vocabulary must start with the special tokens {SPECIALS}")
        if len(set(vocab)) != len(vocab):
            raise ValueError("vocabulary has duplicate words")
        self.vocab: list[str] = list(vocab)
        self.index = {w: i for i, w in enumerate(self.vocab)}
        self.pad_id, self.unk_id, self.bos_id, self.sep_id, self.eos_id = range(len(SPECIALS))

    @classmethod
    def build(cls, texts: Iterable[str]) -> WordTokenizer:
        """Vocabulary = specials + every word of `texts`, in sorted order (deterministic)."""
        seen = {w for t in texts for w in words(t)}
        return cls([*SPECIALS, *sorted(seen - set(SPECIALS))])

    def __len__(self) -> int:
        return len(self.vocab)

    def encode(self, text: str) -> list[int]:
        return [self.index.get(w, self.unk_id) for w in words(text)]

    def decode(self, ids: Iterable[int], skip_special: bool = True) -> str:
        out = []
        for i in ids:
            w = self.vocab[int(i)] if 0 <= int(i) < len(self.vocab) else UNK
            if skip_special and w in SPECIALS:
                continue
            out.append(w)
        return " ".join(out)

    def token_text(self, token_id: int) -> str:
        return self.vocab[token_id] if 0 <= token_id < len(self.vocab) else UNK

    def prompt(self, instruction: str, max_words: int) -> list[int]:
        """Fixed-length prompt: <bos> instruction (truncated / <pad>-filled to max_words) <sep>.

        A fixed layout keeps the answer at the same position in every sample, so batched
        training, batched generation and single-sample generation need no attention masks.
        """
        ids = self.encode(instruction)[:max_words]
        ids = ids + [self.pad_id] * (max_words - len(ids))
        return [self.bos_id, *ids, self.sep_id]

    def to_list(self) -> list[str]:
        return list(self.vocab)
