"""Closed-loop self-checks on the VAL split (never test): s1 PointNav, VLN stream, agreement.

A light stand-in for the benchmark runner, so the training loop can select and report models:
the world is frozen while models compute (idealized mode) except that, in VLN, the reasoner's
tokens arrive over time at `token_s` per token after a `prefill_s` (profile-like) so the planner
acts on growing prefixes exactly as `stream` does.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from sparkd.models.bridge import LatentBridge
from sparkd.models.detector import TargetDetector
from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.intent import SlotTurn
from sparkd.models.obs import MotionHistory
from sparkd.models.planner import FlowPlanner, PlanResult, PointGoal, SlotGoal, retime
from sparkd.models.recovery import (
    RecoveryConfig,
    RouteTurn,
    SlotRecovery,
    StallRecovery,
    TurnConfig,
    slot_map,
)
from sparkd.models.room_net import RoomRecogniser
from sparkd.models.vlm import VlmReasoner
from sparkd.models.walkers import WalkerWatch, WatchConfig, slot_goal

PLAN_EVERY = 2  # ticks (0.1 s)
STOP_RADIUS = 0.6  # s1 stops this close to its point goal


@dataclass
class EpisodeResult:
    success: bool
    collision: bool
    geodesic_end: float
    ped_contacts: int
    end_reason: str = ""
    stuck_s: float = 0.0  # time spent having moved < 0.1 m in the 3 s before


STUCK_WINDOW_S = 3.0


def _result(world: Any) -> EpisodeResult:

    tr = world.trace()
    d = (
        np.linalg.norm(tr.ped_xy - tr.robot_xy[:, None], axis=-1)
        if tr.ped_xy.size
        else np.zeros((1, 1))
    )
    col = bool((d < tr.robot_radius + tr.ped_radius).any())
    lag = max(1, round(STUCK_WINDOW_S / world.dt))
    xy = tr.robot_xy
    moved = np.hypot(*(xy[lag:] - xy[:-lag]).T) if len(xy) > lag else np.zeros(0)
    return EpisodeResult(
        bool(tr.success),
        col,
        float(tr.geodesic_end),
        int(tr.ped_contacts),
        str(tr.end_reason),
        float((moved < 0.1).sum() * world.dt),
    )


def plan_in_motion(
    planner: FlowPlanner,
    obs: Any,
    goal: PointGoal | SlotGoal,
    history: MotionHistory,
    t: float,
    pose: np.ndarray,
    seed: int,
    select: str,
    push: bool = True,
) -> PlanResult:
    """One plan as the planner process makes it: the motion-aware critic (and planner) get the
    depth frame `MOTION_GAP_S` before `t` and the odometry since, from `history`, which this frame
    joins (`push=False`: it does not, so the history stays empty and every plan sees "nothing
    moved")."""
    prev_depth, ego = history.previous(t, pose)
    if push:
        history.push(t, obs.depth, pose)
    return planner.plan(
        obs.rgb,
        obs.depth,
        goal,
        seed=seed,
        select=select,  # type: ignore[arg-type]
        prev_depth=prev_depth,
        ego=ego,
    )


def run_pointnav(
    spec: Any,
    planner: FlowPlanner | None,
    select: str = "critic",
    controller: str | None = None,
    route: EgoMapConfig | None = None,
    on_plan: Callable[[Any, Any, PlanResult, int], np.ndarray | None] | None = None,
    world_settings: Any = None,
    recovery: RecoveryConfig | None = None,
    walkers: WatchConfig | None = None,
    turn: TurnConfig | None = None,
    on_map: Callable[[Any, EgoMap], None] | None = None,
) -> EpisodeResult:
    """`route`: steer the planner through waypoints on the robot's own map (`EgoMap`);
    `recovery` (with `route`): follow that route for a while when the robot stalls;
    `turn` (with `route`): turn in place while the route's waypoint lies behind (`RouteTurn`);
    `walkers` (with `route`): keep τ* clear of tracked walkers closing in (`WalkerWatch`).

    `on_plan(world, obs, result, tick)`, called after every plan (diagnostics and data
    collection): may record what it likes, return the (H, 3) trajectory to execute instead of τ*,
    or end the episode (`world.stop()`). `on_map(world, egomap)` (with `route`): called after
    every own-map update (data collection); may end the episode. `world_settings`: a `WorldSettings` other than the default (e.g. for training data)."""
    from sparkd.sim.controllers import make_controller
    from sparkd.sim.robot import world_to_robot
    from sparkd.sim.world import World

    world = World(spec, world_settings)
    ctrl = make_controller(controller, world) if controller else None
    history = MotionHistory()
    egomap = EgoMap(route) if route is not None else None
    if egomap is not None:
        egomap.reset(world.pose[:2], world.goal)
    stall = StallRecovery(recovery) if recovery is not None and egomap is not None else None
    watch = WalkerWatch(walkers) if walkers is not None and egomap is not None else None
    shim = RouteTurn(turn) if turn is not None and egomap is not None else None
    tick = 0
    traj = None
    while not world.done:
        if tick % PLAN_EVERY == 0:
            if ctrl is not None:
                traj = ctrl.plan(world)
            else:
                assert planner is not None
                g = world_to_robot(world.pose, world.goal)
                if float(np.linalg.norm(g)) < STOP_RADIUS:
                    world.stop()
                    break
                obs = world.observe()
                wp = world.goal
                if egomap is not None:
                    egomap.update(obs.depth, world.pose, world.time)
                    if on_map is not None:
                        on_map(world, egomap)
                        if world.done:  # the hook ended the episode
                            break
                    wp = egomap.waypoint(world.pose)
                    g = world_to_robot(world.pose, wp)
                res = plan_in_motion(
                    planner, obs, PointGoal(g), history, world.time, world.pose, tick, select
                )
                traj = res.traj
                if watch is not None and egomap is not None:
                    watch.update(egomap, world.pose[:2], world.time)
                    pace = planner.point_pace
                    cands = retime(res.candidates, pace)
                    scores = None if select == "random" else res.scores  # no critic at all
                    pick = watch.choose(traj, cands, scores, world.pose, world.time, g, egomap)
                    if pick is not None:
                        traj = pick
                rescue = None
                if stall is not None and egomap is not None:
                    rescue = stall.step(world.time, world.pose, egomap)
                    if rescue is not None:
                        traj = rescue
                if shim is not None and rescue is None:
                    spin = shim.step(world.pose, wp)
                    if spin is not None:
                        traj = spin
                if on_plan is not None:
                    override = on_plan(world, obs, res, tick)
                    if world.done:  # the hook ended the episode
                        break
                    if override is not None:
                        traj = override
        world.step(traj)
        tick += 1
    return _result(world)


def next_cycle(
    start: float, n_tokens: int, cycle_s: float, prefill_s: float, token_s: float
) -> tuple[float, float]:
    """A reasoner cycle started at `start` that streams `n_tokens` tokens -> (when its last
    token is out, when the next cycle may start: then, and no sooner than `cycle_s` after
    `start`). One reasoner decodes one answer at a time, so cycles never overlap: an answer
    longer than the cycle delays the next one instead of being cut short by it."""
    end = start + prefill_s + token_s * max(n_tokens - 1, 0)
    return end, max(start + cycle_s, end)


def run_vln(
    spec: Any,
    reasoner: VlmReasoner,
    bridge: LatentBridge,
    planner: FlowPlanner,
    *,
    cycle_s: float = 0.5,
    prefill_s: float = 0.15,
    token_s: float = 0.03,
    vlm_stop: bool = True,
    on_cycle: Callable[[float, str, int], None] | None = None,
    detector: TargetDetector | None = None,
    slot_turn: SlotTurn | None = None,
    room_net: RoomRecogniser | None = None,
    slot_recovery: SlotRecovery | None = None,
    walkers: WatchConfig | None = None,
    select: str = "critic",
    critic_motion: bool = True,
) -> tuple[EpisodeResult, float]:
    """VLN `stream`; returns the result and the early-vs-full heading agreement of its cycles.

    `detector`: the seek front-end (`sparkd.models.seeker`) says each cycle's answer, which the
    VLM streams teacher-forced (`generate(..., say=...)`); the front-end steps on every planner
    frame. The heading agreement is then not measured (nan). `room_net`: the front-end's room
    recogniser (`Seeker(room_net=...)`; None: none).

    Cycles run back to back, as the reasoner process runs them (`sparkd.runtime.reasoner`): the
    next one starts once this one's last token is out and at least `cycle_s` after its start
    (`next_cycle`). `vlm_stop`: the episode ends when a cycle's answer says "stop", once its last
    token is available (the benchmark's rule for every VLM method); False = only the time budget
    ends it. `on_cycle(t, text, n_tokens)`, called at every cycle's start (diagnostics).
    `slot_turn`: the planner's rotation shim for slot goals (`sparkd.models.intent`), reset here.
    `slot_recovery`: the planner's step off an obstacle the stalled robot is pressed against
    (`sparkd.models.recovery.SlotRecovery`), on its own map of the robot's depth; reset here.
    `walkers`: the planner's walker memory for slot goals (`WalkerWatch` on that own map): τ* is
    re-picked among the unvetoed candidates when it passes too near a walker seen, progress
    measured along τ*'s own way (`slot_goal`); before the recovery, as in the planner process.
    `select`: "critic" (τ* = the critic's pick, the shipped rule) or "random" (a random candidate,
    the critic's ablation: the walker memory then re-picks among every candidate, as `s1_random`).
    `critic_motion`: the motion-aware critic gets the depth frame 0.5 s ago and the odometry since,
    as the planner process gives it for every goal; False = "nothing moved" at every plan, what
    this loop gave it before 2026-12-25 13:48 UTC (the logs of earlier sessions reproduce so).
    """
    from sparkd.runtime.simulator import says_stop
    from sparkd.sim.world import World

    if select not in ("critic", "random"):
        raise ValueError(f"select must be 'critic' or 'random', got {select!r}")

    world = World(spec)
    history = MotionHistory()  # the motion critic's frame 0.5 s ago, as the planner process keeps
    if slot_turn is not None:
        slot_turn.reset()
    own_map = None
    if slot_recovery is not None:
        slot_recovery.reset()
    watch = WalkerWatch(walkers) if walkers is not None else None
    if slot_recovery is not None or watch is not None:
        own_map = slot_map(float(world.settings.sim.fov_deg), world.pose)
    seeker = None
    if detector is not None:
        from sparkd.models.seeker import Seeker

        fov = float(world.settings.sim.fov_deg)
        seeker = Seeker(spec.instruction, detector, world.pose, fov, room_net=room_net)
    frames: list[np.ndarray] = []
    hidden: list[np.ndarray] = []
    slots: np.ndarray | None = None
    cycle_t, t, next_start = -1e9, 0.0, 0.0
    agree: list[bool] = []
    tick = 0
    traj = None
    stop_at = math.inf
    while not world.done:
        if t >= stop_at - 1e-9:
            world.stop()
            break
        if seeker is not None and tick % PLAN_EVERY == 0:
            o = world.observe()
            seeker.step(world.pose, o.rgb, o.depth, t)
        if t >= next_start - 1e-9:  # new reasoner cycle on the newest frames
            obs = world.observe()
            frames = ([*frames, obs.rgb])[-reasoner.cfg.n_frames :]
            say = seeker.answer(world.pose) if seeker is not None else None
            steps = list(reasoner.generate(np.stack(frames), spec.instruction, say=say))
            hidden = [s.hidden for s in steps]
            text = " ".join(s.text for s in steps)
            cycle_t = t
            k_full = len(hidden)
            end, next_start = next_cycle(t, k_full, cycle_s, prefill_s, token_s)
            if on_cycle is not None:
                on_cycle(t, text, k_full)
            if vlm_stop and says_stop(text):
                stop_at = end
            if seeker is None:  # does the first quarter of the answer carry its heading?
                early = bridge(np.stack(hidden[: max(1, k_full // 4)]))
                full = bridge(np.stack(hidden))
                a = planner.plan(obs.rgb, obs.depth, SlotGoal(early), seed=tick).traj
                b = planner.plan(obs.rgb, obs.depth, SlotGoal(full), seed=tick).traj
                agree.append(abs(_heading(a) - _heading(b)) < math.radians(30))
        if tick % PLAN_EVERY == 0:
            k = int((t - cycle_t - prefill_s) / token_s) + 1
            if k >= 1:
                slots = bridge(np.stack(hidden[: min(k, len(hidden))]))
            if slots is not None:
                obs = world.observe()
                res = plan_in_motion(
                    planner,
                    obs,
                    SlotGoal(slots),
                    history,
                    t,
                    world.pose,
                    tick,
                    select,
                    critic_motion,
                )
                traj = res.traj
                turn = slot_turn.step(slots) if slot_turn is not None else None
                traj = traj if turn is None else turn
                if own_map is not None:
                    own_map.update(obs.depth, world.pose, t)
                if watch is not None and own_map is not None:
                    watch.update(own_map, world.pose[:2], t)
                    cands = retime(res.candidates, planner.slot_pace)
                    goal = slot_goal(res.traj)
                    scores = None if select == "random" else res.scores  # no critic at all
                    pick = watch.choose(res.traj, cands, scores, world.pose, t, goal, own_map)
                    traj = traj if pick is None or turn is not None else pick  # a turn goes first
                if slot_recovery is not None and own_map is not None:
                    off = slot_recovery.step(t, world.pose, own_map, traj)
                    traj = traj if off is None else off
        world.step(traj)
        tick += 1
        t += world.dt
    return _result(world), float(np.mean(agree)) if agree else float("nan")


def direction_check(
    specs: list[Any], reasoner: VlmReasoner, bridge: LatentBridge, planner: FlowPlanner
) -> dict[str, float]:
    """Same pose, two instructions naming visible-side targets in different directions: does τ*
    head toward the instructed one (closer in bearing to it than to the other)?"""
    from sparkd.sim.world import World

    hits, total = 0, 0
    for spec in specs:
        world = World(spec)
        pose = world.pose
        objs = [(o, _bearing(pose, o.center)) for o in world.scene.objects]
        left = [x for x in objs if math.radians(30) < x[1] < math.radians(100)]
        right = [x for x in objs if -math.radians(100) < x[1] < -math.radians(30)]
        if not left or not right:
            continue
        obs = world.observe()
        frames = np.repeat(obs.rgb[None], reasoner.cfg.n_frames, 0)
        for (obj, b_obj), (_, b_other) in ((left[0], right[0]), (right[0], left[0])):
            text = f"Walk towards the {obj.label} in the {obj.room}. Stop next to the {obj.label}."
            hidden = np.stack([s.hidden for s in reasoner.generate(frames, text)])
            traj = planner.plan(obs.rgb, obs.depth, SlotGoal(bridge(hidden)), seed=0).traj
            h = _heading(traj)
            hits += abs(_wrap(h - b_obj)) < abs(_wrap(h - b_other))
            total += 1
    return {"pairs_x2": total, "toward_target_pct": 100.0 * hits / max(1, total)}


def visible_direction_check(
    pairs: dict[str, np.ndarray], reasoner: VlmReasoner, bridge: LatentBridge, planner: FlowPlanner
) -> dict[str, float]:
    """Instruction sensitivity where it is observable: `pairs` from
    `sparkd.train.contrast.generate_pairs` (same pose, both objects in view, different labels,
    > 40° apart; rows 2p, 2p+1 name one each). τ* counts as right when its heading is closer to
    the named object's bearing than to the other's. (`direction_check` also uses objects out of
    view, where no egocentric model can know the side.)"""
    n = len(pairs["t"]) // 2
    hits = 0
    for m in range(2 * n):
        other = m + 1 if m % 2 == 0 else m - 1
        frames = np.repeat(pairs["rgb"][m][None], reasoner.cfg.n_frames, 0)
        hidden = np.stack(
            [s.hidden for s in reasoner.generate(frames, str(pairs["instruction"][m]))]
        )
        depth = pairs["depth"][m].astype(np.float32)
        h = _heading(planner.plan(pairs["rgb"][m], depth, SlotGoal(bridge(hidden)), seed=0).traj)
        b_own, b_other = float(pairs["bearing"][m]), float(pairs["bearing"][other])
        hits += abs(_wrap(h - b_own)) < abs(_wrap(h - b_other))
    return {"pairs": n, "toward_target_pct": 100.0 * hits / max(1, 2 * n)}


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _bearing(pose: np.ndarray, xy: np.ndarray) -> float:
    return _wrap(math.atan2(float(xy[1] - pose[1]), float(xy[0] - pose[0])) - float(pose[2]))


def _heading(traj: np.ndarray) -> float:
    p = traj[min(7, len(traj) - 1), :2]
    return math.atan2(float(p[1]), float(p[0]))


def summarize(rows: list[EpisodeResult]) -> dict[str, float]:
    return {
        "episodes": len(rows),
        "SR": 100.0 * float(np.mean([r.success for r in rows])),
        "Col": 100.0 * float(np.mean([r.collision for r in rows])),
        "NE": float(np.mean([r.geodesic_end for r in rows])),
    }


def episode_line(index: int, r: EpisodeResult) -> str:
    """One episode as the recipes print it: index, success, collision, NE, end reason, stuck s."""
    return (
        f"{index} {int(r.success)} {int(r.collision)} {round(r.geodesic_end, 2)} "
        f"{r.end_reason} {round(r.stuck_s, 1)}"
    )


def save_rows(path: str, rows: list[EpisodeResult], **meta: Any) -> dict[str, Any]:
    """Write `summarize(rows)` + `meta` + per-episode [success, collision, NE, end_reason,
    stuck_s] as JSON (the recipes' per-episode files); returns it without the per-episode rows."""
    import json

    res: dict[str, Any] = {**summarize(rows), **meta}
    res["per_ep"] = [
        [int(r.success), int(r.collision), round(r.geodesic_end, 3), r.end_reason, r.stuck_s]
        for r in rows
    ]
    with open(path, "w") as f:
        json.dump(res, f, indent=1)
    return {k: v for k, v in res.items() if k != "per_ep"}


def main(argv: list[str] | None = None) -> int:
    """python -m sparkd.train.evaluate {pointnav,vln} [--episodes N] [--json PATH] (VAL split)."""
    import argparse
    import json
    import logging

    import torch

    from sparkd.sim.episodes import make_episodes

    ap = argparse.ArgumentParser(description="closed-loop self-check on the val split")
    ap.add_argument("task", choices=("pointnav", "vln"))
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--seed-offset", type=int, default=0)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO)
    torch.set_num_threads(1)
    specs = make_episodes(args.task, "val", args.episodes, seed_offset=args.seed_offset)
    planner = FlowPlanner.load()
    out: dict[str, Any] = {"split": "val", "task": args.task, "episodes": args.episodes}
    if args.task == "pointnav":
        for name, kw in {
            "s1": {"select": "critic"},
            "s1_random": {"select": "random"},
            "pathfollower": {"controller": "pathfollower"},
        }.items():
            rows = [run_pointnav(s, planner, **kw) for s in specs]  # type: ignore[arg-type]
            out[name] = summarize(rows)
            logging.info("%s: %s", name, out[name])
    else:
        reasoner, bridge = VlmReasoner.load(), LatentBridge.load()
        rows, agree = [], []
        for s in specs:
            r, a = run_vln(s, reasoner, bridge, planner)
            rows.append(r)
            agree.append(a)
            logging.info("vln %s: %s agree=%.2f", s.episode_id, r, a)
        out["stream"] = summarize(rows)
        out["stream"]["early_vs_full_agree"] = 100.0 * float(np.nanmean(agree))
        more = make_episodes("vln", "val", 3 * args.episodes, seed_offset=args.seed_offset)
        out["direction"] = direction_check(more, reasoner, bridge, planner)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=2)
    logging.info("%s", out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
