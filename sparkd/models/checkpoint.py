"""Checkpoint files: `model.safetensors` + `config.json` (+ `train.json` metadata) in a folder.

No pickle anywhere: weights are safetensors, configs are JSON dataclasses. Shipped checkpoints
live in `sparkd/assets/<name>/`; `load(None)` resolves there.
"""

from __future__ import annotations

import dataclasses
import json
import logging
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

from safetensors.torch import load_file, save_file
from torch import nn

log = logging.getLogger(__name__)

ASSETS = Path(__file__).resolve().parent.parent / "assets"

C = TypeVar("C")
M = TypeVar("M", bound=nn.Module)


def asset_dir(name: str) -> Path:
    return ASSETS / name


def config_from_dict(cls: type[C], data: dict[str, Any]) -> C:
    names = {f.name for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
    kwargs = {k: (tuple(v) if isinstance(v, list) else v) for k, v in data.items() if k in names}
    return cls(**kwargs)


def save_checkpoint(
    path: str | Path,
    model: nn.Module,
    config: Any,
    extra: dict[str, Any] | None = None,
    train_meta: dict[str, Any] | None = None,
) -> Path:
    """Write weights (fp16 on disk, loaded back into fp32), config (+ extra) and metadata."""
    out = Path(path)
    out.mkdir(parents=True, exist_ok=True)
    state = {}
    for k, v in model.state_dict().items():
        v = v.detach().contiguous().clone()
        state[k] = v.half() if v.is_floating_point() else v
    save_file(state, str(out / "model.safetensors"))
    cfg = dataclasses.asdict(config)
    if extra:
        cfg.update(extra)
    (out / "config.json").write_text(json.dumps(cfg, indent=2) + "\n")
    if train_meta is not None:
        (out / "train.json").write_text(json.dumps(train_meta, indent=2) + "\n")
    return out


def read_config(path: str | Path) -> dict[str, Any]:
    return dict(json.loads((Path(path) / "config.json").read_text()))


def load_weights(path: str | Path, model: nn.Module) -> None:
    state = load_file(str(Path(path) / "model.safetensors"))
    model.load_state_dict(state)  # copies (and casts fp16 -> the parameters' fp32)


def resolve(path: str | Path | None, name: str) -> Path | None:
    """The checkpoint folder to load: `path`, else the shipped asset, else None (random init)."""
    if path is not None:
        p = Path(path)
        if not (p / "model.safetensors").exists():
            raise FileNotFoundError(f"no checkpoint at {p} (model.safetensors missing)")
        return p
    p = asset_dir(name)
    if (p / "model.safetensors").exists():
        return p
    log.warning("no shipped %s checkpoint in %s: using a random initialisation", name, p)
    return None


def load_net(
    path: str | Path | None, name: str, config_cls: type[C], net_cls: Callable[[C], M]
) -> M:
    """`net_cls(config)` with the weights of the checkpoint `path`, else of the shipped asset
    `name`, else (nothing shipped) a random initialisation of the default config."""
    ckpt = resolve(path, name)
    if ckpt is None:
        return net_cls(config_cls())
    net = net_cls(config_from_dict(config_cls, read_config(ckpt)))
    load_weights(ckpt, net)
    return net


def param_count(model: nn.Module) -> int:
    return sum(p.numel() for p in model.parameters())


def set_eval(model: nn.Module) -> nn.Module:
    model.eval()
    for p in model.parameters():
        p.requires_grad_(False)
    return model


__all__ = [
    "ASSETS",
    "asset_dir",
    "config_from_dict",
    "load_net",
    "load_weights",
    "param_count",
    "read_config",
    "resolve",
    "save_checkpoint",
    "set_eval",
]
