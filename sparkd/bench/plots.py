"""Pictures of episodes: a top-down map with trajectories and an egocentric RGB-D strip.

matplotlib with the Agg backend (no display needed); pyplot is imported inside the functions so
importing this module stays cheap. The top-down view follows the paper's figures: occupancy in
grey, objects labelled, executed path blue, reference path orange, goal as a red pin, pedestrian
tracks fading from light (early) to dark (late).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_topdown(
    scene: Any, trace: Any, reference_path: np.ndarray, path: str | Path, title: str = ""
) -> Path:
    """Top-down PNG of one episode (`trace`: an `EpisodeTrace`)."""
    plt = _pyplot()
    h, w = scene.occupancy.shape
    ox, oy = float(scene.origin[0]), float(scene.origin[1])
    res = float(scene.resolution)
    extent = (ox, ox + w * res, oy, oy + h * res)
    fig, ax = plt.subplots(figsize=(7, 7 * h / max(w, 1) + 0.6), dpi=110)
    ax.imshow(~scene.occupancy, cmap="gray", origin="lower", extent=extent, vmin=-0.6, vmax=1.0)
    for o in scene.objects:
        cx, cy = o.center
        sx, sy = o.size
        rgb = np.asarray(o.rgb, dtype=np.float64) / 255.0
        ax.add_patch(plt.Rectangle((cx - sx / 2, cy - sy / 2), sx, sy, color=rgb, alpha=0.6, lw=0))
        ax.text(cx, cy, o.name, fontsize=6, ha="center", va="center", color="black")
    ped = np.asarray(trace.ped_xy)  # (T,P,2)
    if ped.ndim == 3 and ped.shape[1]:
        t = np.linspace(0.15, 1.0, ped.shape[0])
        for k in range(ped.shape[1]):
            ax.scatter(ped[:, k, 0], ped[:, k, 1], c=t, cmap="Reds", s=2, vmin=0.0, vmax=1.0, lw=0)
            ax.add_patch(plt.Circle(ped[-1, k], trace.ped_radius, color="darkred", alpha=0.8))
    ref = np.asarray(reference_path)
    ax.plot(ref[:, 0], ref[:, 1], color="tab:orange", lw=2, label="reference path")
    xy = np.asarray(trace.robot_xy)
    ax.plot(xy[:, 0], xy[:, 1], color="tab:blue", lw=2, label="executed")
    ax.add_patch(plt.Circle(xy[-1], trace.robot_radius, color="tab:blue"))
    gx, gy = trace.goal
    ax.plot(
        [gx], [gy], marker="v", color="red", markersize=12, markeredgecolor="black", label="goal"
    )
    ax.plot(
        [xy[0, 0]], [xy[0, 1]], marker="o", color="tab:blue", markersize=7, markeredgecolor="black"
    )
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="upper right", fontsize=7)
    ax.set_title(title or str(getattr(trace, "episode_id", "")), fontsize=9)
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, bbox_inches="tight")
    plt.close(fig)
    return out


def plot_rgbd_strip(
    frames: Sequence[tuple[np.ndarray, np.ndarray]],
    path: str | Path,
    times: Sequence[float] | None = None,
    depth_max: float = 5.0,
) -> Path:
    """A strip PNG: egocentric RGB frames on top, their depth (viridis, 0–depth_max m) below."""
    plt = _pyplot()
    n = len(frames)
    if n == 0:
        raise ValueError("plot_rgbd_strip needs at least one (rgb, depth) frame")
    fig, axes = plt.subplots(2, n, figsize=(1.9 * n, 4.0), dpi=110, squeeze=False)
    for i, (rgb, depth) in enumerate(frames):
        axes[0, i].imshow(rgb)
        im = axes[1, i].imshow(depth, cmap="viridis", vmin=0.0, vmax=depth_max)
        if times is not None:
            axes[0, i].set_title(f"t = {times[i]:.1f} s", fontsize=8)
        for a in axes[:, i]:
            a.set_xticks([])
            a.set_yticks([])
    axes[0, 0].set_ylabel("RGB", fontsize=8)
    axes[1, 0].set_ylabel("depth", fontsize=8)
    fig.colorbar(im, ax=list(axes[1]), fraction=0.02, pad=0.01, label="m")
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, bbox_inches="tight")
    plt.close(fig)
    return out


def example_pictures(
    out_dir: str | Path = "docs/img", seed: int = 100_004, method: str = "expert"
) -> list[Path]:
    """Run one val episode with `method` and write topdown.png and rgbd_strip.png to `out_dir`."""
    from sparkd.bench.runner import BenchSettings, get_method
    from sparkd.sim.episodes import make_episode
    from sparkd.sim.scenes import make_scene
    from sparkd.sim.world import World

    bench = BenchSettings()
    spec = make_episode("pointnav", "val", seed, bench.sim)
    scene = make_scene(spec.scene_kind, spec.scene_seed, bench.sim)
    m = get_method(method)
    world = World(spec, bench.world_settings(m), scene=scene)
    ctl = m.make(world)
    sim = bench.sim.model_copy(update={"image_width": 160, "image_height": 120})
    frames, times = [], []
    traj = None
    every_frame = max(round(1.0 / world.dt), 1)
    while not world.done:
        if world.steps % 2 == 0:
            traj = ctl.plan(world)
        if world.steps % every_frame == 0 and len(frames) < 8:
            from sparkd.sim.render import render_rgbd

            rgb, depth = render_rgbd(
                scene, world.pose, world.crowd.positions, 0.3, sim.image_width, sim.image_height
            )
            frames.append((rgb, depth))
            times.append(world.time)
        world.step(traj)
    out = Path(out_dir)
    title = f"{spec.episode_id} ({spec.scene_kind}) — {method}"
    return [
        plot_topdown(scene, world.trace(), spec.reference_path, out / "topdown.png", title),
        plot_rgbd_strip(frames, out / "rgbd_strip.png", times, bench.sim.depth_max),
    ]
