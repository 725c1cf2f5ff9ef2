"""Shared training machinery: optimiser, LR schedule, resumable state (safetensors), metadata."""

from __future__ import annotations

import datetime as dt
import json
import logging
import math
import signal
import threading
import time
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

import numpy as np
import torch
from safetensors.torch import load_file, save_file
from torch import nn

log = logging.getLogger(__name__)


def setup(seed: int, threads: int | None = None) -> np.random.Generator:
    """Seed torch and return the numpy generator of a run (threads: leave None to keep the
    caller's setting, e.g. the CLI's --threads)."""
    if threads is not None:
        torch.set_num_threads(threads)
    torch.manual_seed(seed)
    return np.random.default_rng(seed)


def lr_at(step: int, total: int, base: float, warmup: int = 100) -> float:
    if step < warmup:
        return base * (step + 1) / warmup
    p = (step - warmup) / max(1, total - warmup)
    return base * (0.1 + 0.9 * 0.5 * (1 + math.cos(math.pi * min(1.0, p))))


def save_state(
    path: Path, modules: dict[str, nn.Module], opt: torch.optim.Optimizer, step: int
) -> None:
    """Resumable training state without pickle: weights + AdamW moments in one safetensors."""
    tensors: dict[str, torch.Tensor] = {}
    for name, m in modules.items():
        for k, v in m.state_dict().items():
            tensors[f"model.{name}.{k}"] = v.detach().contiguous().clone()
    params = [p for g in opt.param_groups for p in g["params"]]
    for i, p in enumerate(params):
        st = opt.state.get(p, {})
        for k in ("exp_avg", "exp_avg_sq", "step"):
            if k in st:
                tensors[f"opt.{i}.{k}"] = (
                    torch.as_tensor(st[k]).detach().clone().reshape(-1)
                    if k == "step"
                    else st[k].detach().clone()
                )
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    save_file(tensors, str(tmp), metadata={"step": str(step)})
    tmp.replace(path)


def load_state(path: Path, modules: dict[str, nn.Module], opt: torch.optim.Optimizer) -> int:
    from safetensors import safe_open

    tensors = load_file(str(path))
    with safe_open(str(path), "pt") as f:
        step = int((f.metadata() or {}).get("step", 0))
    for name, m in modules.items():
        pre = f"model.{name}."
        m.load_state_dict({k[len(pre) :]: v for k, v in tensors.items() if k.startswith(pre)})
    params = [p for g in opt.param_groups for p in g["params"]]
    for i, p in enumerate(params):
        if f"opt.{i}.exp_avg" in tensors:
            opt.state[p] = {
                "exp_avg": tensors[f"opt.{i}.exp_avg"],
                "exp_avg_sq": tensors[f"opt.{i}.exp_avg_sq"],
                "step": tensors[f"opt.{i}.step"].reshape(()),
            }
    return step


def fit(
    modules: dict[str, nn.Module],
    loss_fn: Callable[[int], torch.Tensor],
    *,
    steps: int,
    lr: float,
    state_path: Path | None = None,
    resume: bool = False,
    params: Iterable[nn.Parameter] | list[dict[str, Any]] | None = None,
    weight_decay: float = 0.01,
    log_every: int = 100,
    save_every: int = 500,
    progress: bool = False,
    desc: str = "train",
) -> dict[str, Any]:
    """Run `steps` AdamW steps of `loss_fn(step)`; returns losses (first/last averages, time)."""
    groups = (
        params
        if params is not None
        else [p for m in modules.values() for p in m.parameters() if p.requires_grad]
    )
    opt = torch.optim.AdamW(groups, lr=lr, weight_decay=weight_decay)
    bases = [g["lr"] for g in opt.param_groups]
    start = 0
    if resume and state_path is not None and state_path.exists():
        start = load_state(state_path, modules, opt)
        log.info("%s: resumed at step %d from %s", desc, start, state_path)
    for m in modules.values():
        m.train()
    losses: list[float] = []
    t0 = time.monotonic()
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=steps, initial=start, desc=desc, dynamic_ncols=True)
    stop = {"now": False}

    def _on_signal(signum: int, _frame: Any) -> None:
        stop["now"] = True  # finish this step, save the resumable state, then raise

    old = signal.signal(signal.SIGTERM, _on_signal) if _main_thread() else None
    for step in range(start, steps):
        if stop["now"]:
            if state_path is not None:
                save_state(state_path, modules, opt, step)
                log.info("%s: interrupted, state saved at step %d to %s", desc, step, state_path)
            raise KeyboardInterrupt(f"{desc} interrupted at step {step}")
        for g, base in zip(opt.param_groups, bases, strict=True):
            g["lr"] = lr_at(step, steps, base)
        loss = loss_fn(step)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_([p for g in opt.param_groups for p in g["params"]], 1.0)
        opt.step()
        losses.append(float(loss.detach()))
        if bar is not None:
            bar.update(1)
            if step % 20 == 0:
                bar.set_postfix(loss=f"{np.mean(losses[-50:]):.4f}")
        if (step + 1) % log_every == 0:
            log.info("%s step %d loss %.4f", desc, step + 1, float(np.mean(losses[-log_every:])))
        if state_path is not None and (step + 1) % save_every == 0:
            save_state(state_path, modules, opt, step + 1)
    if old is not None:
        signal.signal(signal.SIGTERM, old)
    if bar is not None:
        bar.close()
    if state_path is not None and steps > start:
        save_state(state_path, modules, opt, steps)
    for m in modules.values():
        m.eval()
    k = max(1, min(50, len(losses) // 4))
    return {
        "steps": steps,
        "first_loss": float(np.mean(losses[:k])) if losses else None,
        "final_loss": float(np.mean(losses[-k:])) if losses else None,
        "train_s": round(time.monotonic() - t0, 1),
    }


def _main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


def state_file(out: Path, state_dir: Path | None = None) -> Path:
    """Where the resumable training state of the checkpoint `out` lives: `state_dir` (default:
    next to `out`) / `<name>.state.safetensors`."""
    return (state_dir or out.parent) / f"{out.name}.state.safetensors"


def metadata(**kw: Any) -> dict[str, Any]:
    return {"date": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"), **kw}


def save_arrays(path: str | Path, data: dict[str, np.ndarray]) -> Path:
    """Write named arrays to a compressed .npz (no pickle); a killed run leaves no half-written
    file (written beside, then renamed)."""
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp.npz")
    arrays: dict[str, Any] = dict(data)
    np.savez_compressed(tmp, **arrays)
    tmp.replace(out)
    return out


def load_arrays(path: str | Path) -> dict[str, np.ndarray]:
    with np.load(path, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


def write_json(path: Path, obj: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(obj, indent=2) + "\n")
