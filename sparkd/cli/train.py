"""`sparkd train {data,planner,critic,vlm,bridge,distill,detector,room_net,layout_prior,all}`:
reproduce the shipped checkpoints.

Data comes only from the train split (`data`; the detector and room_net stages render their own
frames of train scenes, and check themselves on val scenes); checkpoints are written to `--out` (default: the shipped
`sparkd/assets/`), with resumable training state next to them (`--resume`).
"""

from __future__ import annotations

import argparse
import json
import logging
import time
from pathlib import Path
from typing import Any

log = logging.getLogger("sparkd.train")

STAGES = (
    "data", "planner", "critic", "vlm", "bridge", "distill", "detector", "room_net",
    "layout_prior", "all",
)  # fmt: skip
DEFAULT_STEPS = {
    "planner": 600,
    "critic": 1200,
    "vlm": 2000,
    "bridge": 1200,
    "bridge_meanpool": 600,
    "distill": 3000,
    "detector": 1000,
    "room_net": 2000,
    "layout_prior": 2000,
}
DEFAULT_EPISODES = {"pointnav": 150, "vln": 250}
# detector stage: frames of the scenes of train VLN episodes 0..scenes-1, `poses` each; held out:
# the scenes of val episodes 9000.. (the recipe's, docs/recipes/2026-12-21), HELD_POSES each.
# 10 000 frames x 1000 steps (~8 min here): visible precision / recall 0.90 / 0.93 on these
# 1000 held-out frames (the shipped one, 50 000 frames x 3000 + 1500 steps: 0.94 / 0.96 on 3000)
DEFAULT_DETECTOR = {"scenes": 200, "poses": 50, "held": 20}
DETECTOR_HELD_OFFSET = 9000
DETECTOR_HELD_POSES = 50
DETECTOR_DATA_SEED = 17  # the recipe's frames (+ --seed)
# room_net stage: frames of the scenes of train VLN episodes 0..scenes-1, `poses` each; held out:
# the scenes of val episodes 9600.. (the recipe's calibration frames), ROOM_HELD_POSES each. The
# shipped recogniser: 1000 scenes x 60 poses, 6000 steps (docs/recipes/2026-12-22d, 33 min)
DEFAULT_ROOM = {"scenes": 200, "poses": 60, "held": 20}
ROOM_HELD_OFFSET = 9600
ROOM_HELD_POSES = 40
# layout_prior stage: s1's own maps on train PointNav episodes from LAYOUT_OFFSET, one record
# every LAYOUT_EVERY plans (~10 s an episode here); the last tenth of the episodes is held out
LAYOUT_OFFSET = 1000
LAYOUT_EVERY = 30


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = subparsers.add_parser("train", help="generate training data and train the models")
    p.add_argument("stage", choices=STAGES)
    p.add_argument(
        "--seed",
        type=int,
        default=0,
        help="training and data seed (detector frames: seed 17 + this, the recipe's at 0)",
    )
    p.add_argument("--steps", type=int, default=None, help="optimiser steps (default per model)")
    p.add_argument("--out", default=None, help="checkpoint root (default: sparkd/assets)")
    p.add_argument("--data-dir", default="data", help="where the .npz datasets live")
    p.add_argument("--resume", action="store_true", help="resume from the saved training state")
    p.add_argument("--workers", type=int, default=2, help="data generation processes")
    p.add_argument("--episodes", type=int, default=None, help="train episodes per task (data)")
    p.add_argument(
        "--threads", type=int, default=1, help="torch threads (1: fastest on a shared 2-core box)"
    )
    p.add_argument("--json", action="store_true", help="print the training metadata as JSON")
    p.add_argument(
        "--hf",
        default=None,
        metavar="PATH",
        help="bridge stage: train the bridges on the hidden states of this local transformers "
        "model (for `reasoner.backend: hf`) against the shipped, frozen planner; needs --out",
    )
    p.add_argument("--hf-device", default="cpu", help="torch device of the --hf model")
    p.add_argument("--hf-tokens", type=int, default=24, help="answer tokens per sample (--hf)")
    p.add_argument(
        "--answers",
        choices=("own", "label"),
        default="own",
        help="bridge stage: the answers whose hidden states the bridges learn from: the VLM's "
        "own greedy answers, right or wrong (the shipped bridges), or the privileged labels "
        "teacher-forced through the frozen VLM, so that the slots follow what an answer says "
        "(docs/models-journal.md, session of 2026-12-18 15:15 UTC)",
    )
    p.add_argument(
        "--visibility",
        choices=("geometric", "pixels"),
        default="geometric",
        help="data stage: what 'target visible' means in the VLN reasoning answers: the "
        "geometric test of the shipped data (centre in the camera cone, < 5 m, line of sight) "
        "or what the frame shows (>= 6 target pixels at any distance; docs/models.md, session "
        "of 2026-12-21)",
    )
    p.add_argument(
        "--width",
        type=int,
        default=64,
        help="distill stage: the fast planner's vector-field width (the teacher's is 128)",
    )
    d = DEFAULT_DETECTOR
    p.add_argument(
        "--det-scenes",
        type=int,
        default=d["scenes"],
        help=f"detector stage: train scenes, those of train VLN episodes 0..N-1 (default "
        f"{d['scenes']}; the shipped detector's recipe: 500)",
    )
    p.add_argument(
        "--det-poses",
        type=int,
        default=d["poses"],
        help=f"detector stage: random poses (frames) per train scene (default {d['poses']}: "
        f"{d['scenes'] * d['poses']} frames, ~1 min to render; the recipe: 100). With the default "
        f"{DEFAULT_STEPS['detector']} steps x 64 the whole stage takes ~8 min on 2 cores (~11 "
        "with other jobs running). Frames are cached in --data-dir, named by every argument",
    )
    p.add_argument(
        "--det-held",
        type=int,
        default=d["held"],
        help=f"detector stage: val scenes (of val episodes {DETECTOR_HELD_OFFSET}..) for the "
        f"held-out check in train.json, {DETECTOR_HELD_POSES} frames each (default "
        f"{d['held']}; 0: none)",
    )
    p.add_argument(
        "--det-hard",
        type=float,
        default=0.0,
        help="detector stage: share of the train frames queried with a near miss, a shown "
        "object's colour with another name or its name with another colour (default 0; the "
        "recipe's `hard` data: 0.3)",
    )
    p.add_argument(
        "--det-height",
        action="store_true",
        help="detector stage: the net also reads each pixel's height above the floor (a fifth "
        "input channel, `DetectorConfig.height`), from which an object's top, so its kind, reads "
        "directly",
    )
    r = DEFAULT_ROOM
    p.add_argument(
        "--room-scenes",
        type=int,
        default=r["scenes"],
        help=f"room_net stage: train scenes, those of train VLN episodes 0..N-1 (default "
        f"{r['scenes']}; the shipped recogniser's recipe: 1000). Frames are cached in --data-dir",
    )
    p.add_argument(
        "--room-poses",
        type=int,
        default=r["poses"],
        help=f"room_net stage: random poses (frames) per train scene (default {r['poses']}: "
        f"{r['scenes'] * r['poses']} frames; with {DEFAULT_STEPS['room_net']} steps x 64 the "
        "stage takes ~10 min on 2 cores)",
    )
    p.add_argument(
        "--room-held",
        type=int,
        default=r["held"],
        help=f"room_net stage: val scenes (of val episodes {ROOM_HELD_OFFSET}..) for the held-out "
        f"block accuracy in train.json, {ROOM_HELD_POSES} frames each (default {r['held']}; 0: none)",
    )
    p.add_argument(
        "--layout-episodes",
        type=int,
        default=100,
        help=f"layout_prior stage: train PointNav episodes {LAYOUT_OFFSET}.. whose own maps it "
        "learns from (default 100, ~10 s each here; cached in --data-dir)",
    )
    p.add_argument(
        "--layout-plans",
        type=int,
        default=None,
        help="layout_prior stage: cut each episode after this many plans (default: run it out)",
    )
    p.set_defaults(func=run)


def _steps(args: argparse.Namespace, name: str) -> int:
    return int(args.steps) if args.steps is not None else DEFAULT_STEPS[name]


def _data(args: argparse.Namespace) -> dict[str, Any]:
    from tqdm import tqdm

    from sparkd.train.data import DataSettings, generate

    out: dict[str, Any] = {}
    for task, n in DEFAULT_EPISODES.items():
        n = args.episodes or n
        with tqdm(total=n, desc=f"data[{task}]", dynamic_ncols=True) as bar:
            out[task] = generate(
                task,
                "train",
                n,
                Path(args.data_dir) / f"train_{task}.npz",
                workers=args.workers,
                settings=DataSettings(seed=args.seed, visibility=args.visibility),
                progress=bar.update,
            )
    return out


def run(args: argparse.Namespace) -> int:
    import torch

    from sparkd.models.checkpoint import ASSETS

    torch.set_num_threads(args.threads)
    if args.hf is not None and (args.stage != "bridge" or not args.out):
        raise SystemExit(
            "--hf trains only the bridge stage, into a folder of its own: "
            "sparkd train bridge --hf PATH --out DIR (the shipped bridges fit the embedded VLM)"
        )
    if args.hf is not None and args.answers == "label":
        raise SystemExit(
            "--answers label teacher-forces the labels through the embedded VLM; with --hf the "
            "bridges learn from the model's own answers (--answers own)"
        )
    root = Path(args.out) if args.out else ASSETS
    ddir = Path(args.data_dir)
    every = ["data", "planner", "critic", "vlm", "bridge", "distill", "detector", "room_net"]
    stages = every if args.stage == "all" else [args.stage]
    if "detector" in stages:
        _check_detector_flags(args)
    if "layout_prior" in stages and (
        args.layout_episodes < 2 or (args.layout_plans is not None and args.layout_plans < 1)
    ):
        raise SystemExit(
            f"--layout-episodes ({args.layout_episodes}) must be >= 2 and --layout-plans "
            f"({args.layout_plans}) >= 1"
        )
    if "room_net" in stages and (args.room_scenes < 1 or args.room_poses < 1 or args.room_held < 0):
        raise SystemExit(
            f"--room-scenes ({args.room_scenes}) and --room-poses ({args.room_poses}) must be "
            f">= 1, --room-held ({args.room_held}) >= 0"
        )
    report: dict[str, Any] = {}
    t0 = time.monotonic()
    for stage in stages:
        t = time.monotonic()
        report[stage] = _run_stage(stage, args, root, ddir)
        log.info("stage %s done in %.0f s", stage, time.monotonic() - t)
    report["total_s"] = round(time.monotonic() - t0, 1)
    if args.json:
        print(json.dumps(report, indent=2, default=str))
    return 0


def _need_inputs(
    stage: str, args: argparse.Namespace, root: Path, pn_path: Path, vln_path: Path
) -> None:
    """A clear error, before any work, when a stage's training data or the checkpoints it
    builds on are missing (instead of a traceback from deep inside the loader)."""
    data = {
        "planner": [pn_path],
        "critic": [pn_path, vln_path],
        "vlm": [vln_path],
        "bridge": [vln_path] if args.hf is not None else [pn_path, vln_path],
        "distill": [pn_path, vln_path],
    }.get(stage, [])
    for path in data:
        if not path.exists():
            raise SystemExit(f"no training data at {path}: run `sparkd train data` first")
    models = {
        "bridge": [] if args.hf is not None else ["vlm", "planner"],
        "distill": ["vlm", "planner", "bridge", "bridge_meanpool"],
    }
    for name in models.get(stage, []):
        if not (root / name / "model.safetensors").exists():
            raise SystemExit(
                f"the {stage} stage builds on the {name} checkpoint, and {root / name} has none: "
                f"train that stage into the same --out first, or copy sparkd/assets/{name} there"
            )


def _run_stage(stage: str, args: argparse.Namespace, root: Path, ddir: Path) -> Any:
    if stage == "data":
        return _data(args)
    if stage == "detector":
        return _detector(args, root, ddir)
    if stage == "room_net":
        return _room_net(args, root, ddir)
    if stage == "layout_prior":
        return _layout_prior(args, root, ddir)
    from sparkd.train.data import load

    pn_path, vln_path = ddir / "train_pointnav.npz", ddir / "train_vln.npz"
    files = {"files": [str(pn_path), str(vln_path)], "split": "train", "data_seed": args.seed}
    _need_inputs(stage, args, root, pn_path, vln_path)
    if stage == "planner":
        from sparkd.train.planner import concat, train_planner

        d = concat([load(pn_path)])
        return train_planner(
            d,
            root / "planner",
            steps=_steps(args, "planner"),
            seed=args.seed,
            resume=args.resume,
            state_dir=ddir / "state",
            progress=True,
            data_meta=files,
        )
    if stage == "critic":
        import numpy as np

        from sparkd.train.critic import train_critic

        pn, vln = load(pn_path), load(vln_path)
        keys = ("rgb", "depth", "cand", "value")
        d = {k: np.concatenate([pn[k], vln[k]]) for k in keys}
        n = len(d["value"])
        hold = max(1, n // 20)  # last 5 % (whole episodes of the VLN file) to check selection
        train = {k: v[:-hold] for k, v in d.items()}
        val = {k: v[-hold:] for k, v in d.items()}
        return train_critic(
            train,
            root / "critic",
            steps=_steps(args, "critic"),
            seed=args.seed,
            resume=args.resume,
            state_dir=ddir / "state",
            progress=True,
            val=val,
            data_meta=files,
        )
    if stage == "vlm":
        from sparkd.train.vlm import train_vlm

        vln = load(vln_path)
        ep = vln["episode"]
        cut = int(ep.max() * 0.95)  # hold out the last 5 % of train episodes for model selection
        train = {k: v[ep < cut] for k, v in vln.items() if len(v) == len(ep)}
        val = {k: v[ep >= cut] for k, v in vln.items() if len(v) == len(ep)}
        return train_vlm(
            train,
            root / "vlm",
            steps=_steps(args, "vlm"),
            seed=args.seed,
            resume=args.resume,
            state_dir=ddir / "state",
            progress=True,
            val=val,
            data_meta=files,
        )
    if stage == "bridge" and args.hf is not None:
        return _hf_bridges(args, root, ddir, {**files, "files": [str(vln_path)]}, vln_path)
    if stage == "bridge":
        from sparkd.models.planner import FlowPlanner
        from sparkd.models.vlm import VlmReasoner
        from sparkd.train.bridge import forced_hidden, train_bridge, vlm_hidden
        from sparkd.train.planner import concat

        vln = load(vln_path)
        vln = {k: v for k, v in vln.items() if len(v) == len(vln["episode"])}
        pn = concat([load(pn_path), vln])
        reasoner = VlmReasoner.load(str(root / "vlm"))
        answers = forced_hidden if args.answers == "label" else vlm_hidden
        _, hidden, lengths = answers(reasoner, vln, progress=True)
        files = {**files, "answers": args.answers}
        planner = FlowPlanner.load(str(root / "planner")).net
        out = {}
        out["xattn"] = train_bridge(
            planner,
            vln,
            hidden,
            lengths,
            pn,
            root / "bridge",
            kind="xattn",
            planner_out=root / "planner",
            steps=_steps(args, "bridge"),
            seed=args.seed,
            resume=args.resume,
            state_dir=ddir / "state",
            progress=True,
            data_meta=files,
        )
        out["meanpool"] = train_bridge(
            planner,
            vln,
            hidden,
            lengths,
            pn,
            root / "bridge_meanpool",
            kind="meanpool",
            train_planner=False,
            steps=_steps(args, "bridge_meanpool") if args.steps is None else args.steps,
            seed=args.seed,
            resume=args.resume,
            state_dir=ddir / "state",
            progress=True,
            data_meta=files,
        )
        return out
    if stage == "distill":
        return _distill(args, root, ddir, files, pn_path, vln_path)
    raise ValueError(f"unknown stage {stage!r}")


def _distill(
    args: argparse.Namespace,
    root: Path,
    ddir: Path,
    files: dict[str, Any],
    pn_path: Path,
    vln_path: Path,
) -> dict[str, Any]:
    """The fast planner (`planner_fast`): a `--width`-wide vector field distilled from the
    planner under `root` on the PointNav and VLN training data, with the slots of both bridges
    (`sparkd.train.distill`)."""
    from sparkd.models.bridge import LatentBridge
    from sparkd.models.planner import FlowPlanner
    from sparkd.models.vlm import VlmReasoner
    from sparkd.train.bridge import vlm_hidden
    from sparkd.train.data import load
    from sparkd.train.distill import distill_planner

    vln = load(vln_path)
    vln = {k: v for k, v in vln.items() if len(v) == len(vln["episode"])}
    reasoner = VlmReasoner.load(str(root / "vlm"))
    _, hidden, lengths = vlm_hidden(reasoner, vln, progress=True)
    bridges = [
        LatentBridge.load(str(root / LatentBridge.asset_name(kind)), kind=kind).net
        for kind in ("xattn", "meanpool")
    ]
    return distill_planner(
        FlowPlanner.load(str(root / "planner")).net,
        load(pn_path),
        root / "planner_fast",
        width=args.width,
        vln=vln,
        hidden=hidden,
        lengths=lengths,
        bridges=bridges,
        steps=_steps(args, "distill"),
        seed=args.seed,
        resume=args.resume,
        state_dir=ddir / "state",
        progress=True,
        data_meta=files,
    )


def _hf_bridges(
    args: argparse.Namespace,
    root: Path,
    ddir: Path,
    files: dict[str, Any],
    vln_path: Path,
) -> dict[str, Any]:
    """Both bridges on the hidden states of the `--hf` model; the shipped planner stays frozen
    (it is shared with the embedded VLM), so only the bridges learn to speak its language."""
    from sparkd.models.hf import HfReasoner
    from sparkd.models.planner import FlowPlanner
    from sparkd.train.bridge import hf_hidden, train_bridge
    from sparkd.train.data import load

    vln = load(vln_path)
    vln = {k: v for k, v in vln.items() if len(v) == len(vln["episode"])}
    reasoner = HfReasoner.load(args.hf, device=args.hf_device)
    _, hidden, lengths = hf_hidden(reasoner, vln, args.hf_tokens, progress=True)
    planner = FlowPlanner.load().net
    meta = {**files, "hf_model": str(args.hf)}
    out: dict[str, Any] = {}
    for kind, name in (("xattn", "bridge"), ("meanpool", "bridge_meanpool")):
        out[kind] = train_bridge(
            planner,
            vln,
            hidden,
            lengths,
            vln,
            root / name,
            kind=kind,
            train_planner=False,
            steps=_steps(args, name),
            seed=args.seed,
            resume=args.resume,
            state_dir=ddir / "state",
            progress=True,
            data_meta=meta,
        )
    return out


def _check_detector_flags(args: argparse.Namespace) -> None:
    """Bad --det-* sizes stop `train detector` / `train all` before any work."""
    if args.det_scenes < 1 or args.det_poses < 1 or args.det_held < 0:
        raise SystemExit(
            f"--det-scenes ({args.det_scenes}) and --det-poses ({args.det_poses}) must be >= 1, "
            f"--det-held ({args.det_held}) >= 0"
        )
    if not 0.0 <= args.det_hard <= 0.5:
        raise SystemExit(f"--det-hard must be a share in [0, 0.5], got {args.det_hard}")


def _detector_frames(
    split: str, scenes: int, poses: int, offset: int, seed: int, hard: float, ddir: Path
) -> tuple[dict[str, Any], dict[str, Any]]:
    """Rendered detector frames and their description, from the cache file whose name holds
    every generation argument (the frames are deterministic), else generated and cached."""
    from tqdm import tqdm

    from sparkd.train.detector import gen_detector_data, load_detector_data, save_detector_data

    tag = f"_hard{hard:g}" if hard else ""
    path = ddir / f"detector_{split}_{offset}+{scenes}x{poses}_seed{seed}{tag}.npz"
    desc = {
        "split": split,
        "episodes": f"vln {split} {offset}..{offset + scenes - 1}",
        "poses_per_scene": poses,
        "data_seed": seed,
        "hard": hard,
        "file": str(path),
    }
    if path.exists():
        log.info("detector frames: reusing %s (delete it to render them again)", path)
        return load_detector_data(path), desc
    with tqdm(total=scenes, desc=f"detector data[{split}]", dynamic_ncols=True) as bar:
        data = gen_detector_data(split, scenes, poses, offset, seed, hard, progress=bar.update)
    save_detector_data(path, data)
    return data, desc


def _detector(args: argparse.Namespace, root: Path, ddir: Path) -> dict[str, Any]:
    """The target detector (`sparkd.train.detector`), all heads from scratch, on frames of train
    scenes; checked on frames of val scenes (`--det-held`), never the test split."""
    from sparkd.train.common import state_file
    from sparkd.train.detector import train_detector

    seed = DETECTOR_DATA_SEED + args.seed
    train, desc = _detector_frames(
        "train", args.det_scenes, args.det_poses, 0, seed, args.det_hard, ddir
    )
    held = None
    if args.det_held:
        held, held_desc = _detector_frames(
            "val", args.det_held, DETECTOR_HELD_POSES, DETECTOR_HELD_OFFSET,
            DETECTOR_DATA_SEED, 0.0, ddir,
        )  # fmt: skip
        desc = {**desc, "held_out": held_desc}
    out = root / "detector"
    from sparkd.models.detector import DetectorConfig

    det, meta = train_detector(
        train,
        _steps(args, "detector"),
        held=held,
        seed=args.seed,
        cfg=DetectorConfig(height=args.det_height),
        state_path=state_file(out, ddir / "state"),
        resume=args.resume,
        progress=True,
        data_meta=desc,
    )
    det.save(str(out), train_meta=meta)
    log.info("detector saved to %s (held out: %s)", out, meta.get("held_out"))
    return meta


def _room_frames(
    split: str, scenes: int, poses: int, offset: int, ddir: Path
) -> tuple[dict[str, Any], dict[str, Any]]:
    """Rendered room-labelled frames and their description, from the cache file whose name holds
    every generation argument (the frames are deterministic), else generated and cached."""
    from tqdm import tqdm

    from sparkd.train.room_net import gen_room_data, load_room_data, save_room_data

    path = ddir / f"room_{split}_{offset}+{scenes}x{poses}.npz"
    desc = {
        "split": split,
        "episodes": f"vln {split} {offset}..{offset + scenes - 1}",
        "poses_per_scene": poses,
        "file": str(path),
    }
    if path.exists():
        log.info("room frames: reusing %s (delete it to render them again)", path)
        return load_room_data(path), desc
    with tqdm(total=scenes, desc=f"room data[{split}]", dynamic_ncols=True) as bar:
        data = gen_room_data(split, scenes, poses, offset, progress=bar.update)
    save_room_data(path, data)
    return data, desc


def _room_net(args: argparse.Namespace, root: Path, ddir: Path) -> dict[str, Any]:
    """The room recogniser (`sparkd.train.room_net`) from scratch on frames of train scenes;
    checked on frames of val scenes (`--room-held`), never the test split."""
    from sparkd.train.common import state_file
    from sparkd.train.room_net import train_room_net

    train, desc = _room_frames("train", args.room_scenes, args.room_poses, 0, ddir)
    held = None
    if args.room_held:
        held, held_desc = _room_frames(
            "val", args.room_held, ROOM_HELD_POSES, ROOM_HELD_OFFSET, ddir
        )
        desc = {**desc, "held_out": held_desc}
    out = root / "room_net"
    rec, meta = train_room_net(
        train,
        _steps(args, "room_net"),
        held=held,
        seed=args.seed,
        state_path=state_file(out, ddir / "state"),
        resume=args.resume,
        progress=True,
        data_meta=desc,
    )
    rec.save(str(out), train_meta=meta)
    log.info("room_net saved to %s (held out: %s)", out, meta.get("held_out"))
    return meta


def _layout_prior(args: argparse.Namespace, root: Path, ddir: Path) -> dict[str, Any]:
    """The layout prior (`sparkd.train.layout_prior`) from scratch on s1's own maps of train
    episodes (generated once, cached by their arguments), held out: the last tenth of them."""
    from tqdm import tqdm

    from sparkd.train.common import state_file
    from sparkd.train.layout_prior import gen_layout_data, train_layout_prior

    n = args.layout_episodes
    cut = "" if args.layout_plans is None else f"_cut{args.layout_plans}"
    path = ddir / f"layout_train_{LAYOUT_OFFSET}+{n}_every{LAYOUT_EVERY}{cut}.npz"
    if path.exists():
        log.info("layout records: reusing %s (delete it to record them again)", path)
    else:
        with tqdm(total=n, desc="layout data[train]", dynamic_ncols=True) as bar:
            gen_layout_data(
                path, "train", n, LAYOUT_OFFSET, LAYOUT_EVERY, max_plans=args.layout_plans,
                progress=lambda done, total: bar.update(done - bar.n),
            )  # fmt: skip
    out = root / "layout_prior"
    meta = train_layout_prior(
        path, out, steps=_steps(args, "layout_prior"), seed=args.seed,
        state_path=state_file(out, ddir / "state"), resume=args.resume, progress=True,
    )  # fmt: skip
    log.info("layout_prior saved to %s (held out: %s)", out, meta.get("held_out"))
    return meta
