"""Tiny randomly initialised real transformers models, built offline, for the hf tests."""

from __future__ import annotations

from pathlib import Path

import torch
import transformers as tf

WORDS = (
    "walk to the desk chair left right ahead stop turn move forward cm degrees . , a b c d e f g"
    " user assistant :"
)


def tiny_tokenizer(extra: tuple[str, ...] = ()) -> tf.PreTrainedTokenizerFast:
    from tokenizers import Tokenizer
    from tokenizers.models import WordLevel
    from tokenizers.pre_tokenizers import Whitespace

    specials = ["<pad>", "<unk>", "<s>", "</s>", *extra]
    vocab = {w: i for i, w in enumerate([*specials, *WORDS.split()])}
    tok = Tokenizer(WordLevel(vocab, unk_token="<unk>"))
    tok.pre_tokenizer = Whitespace()
    return tf.PreTrainedTokenizerFast(
        tokenizer_object=tok,
        unk_token="<unk>",
        pad_token="<pad>",
        bos_token="<s>",
        eos_token="</s>",
        extra_special_tokens={"image_token": extra[0]} if extra else {},
    )


def text_cfg(cls: type, vocab: int) -> object:
    return cls(
        vocab_size=vocab,
        hidden_size=32,
        intermediate_size=64,
        num_hidden_layers=4,
        num_attention_heads=4,
        num_key_value_heads=2,
        max_position_embeddings=256,
        eos_token_id=3,
        bos_token_id=2,
        pad_token_id=0,
    )


def save_causal(tmp_path: Path, name: str) -> Path:
    torch.manual_seed(0)
    tok = tiny_tokenizer()
    cfg_cls, model_cls = {
        "llama": (tf.LlamaConfig, tf.LlamaForCausalLM),
        "qwen2": (tf.Qwen2Config, tf.Qwen2ForCausalLM),
    }[name]
    model = model_cls(text_cfg(cfg_cls, len(tok)))
    out = tmp_path / name
    model.save_pretrained(out)
    tok.save_pretrained(out)
    return out


def save_llava(tmp_path: Path) -> Path:
    torch.manual_seed(0)
    tok = tiny_tokenizer(("<image>",))
    image_id = tok.convert_tokens_to_ids("<image>")
    vision = tf.CLIPVisionConfig(
        hidden_size=32,
        intermediate_size=64,
        num_hidden_layers=2,
        num_attention_heads=4,
        image_size=32,
        patch_size=8,
        projection_dim=32,
    )
    cfg = tf.LlavaConfig(
        vision_config=vision,
        text_config=text_cfg(tf.LlamaConfig, len(tok)),
        image_token_id=image_id,
        vision_feature_layer=-1,
        vision_feature_select_strategy="default",
    )
    model = tf.LlavaForConditionalGeneration(cfg)
    proc = tf.LlavaProcessor(
        image_processor=getattr(tf, "CLIPImageProcessorPil", tf.CLIPImageProcessor)(
            size={"shortest_edge": 32}, crop_size={"height": 32, "width": 32}
        ),
        tokenizer=tok,
        patch_size=8,
        vision_feature_select_strategy="default",
        image_token="<image>",
        num_additional_image_tokens=1,  # CLIP's CLS token, dropped by the "default" strategy
    )
    out = tmp_path / "llava"
    model.save_pretrained(out)
    proc.save_pretrained(out)
    return out
