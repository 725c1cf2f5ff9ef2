"""Model performance: planner cycle (the default and the fast planner), VLM prefill/decode,
streaming overhead, bridge vs prefix, the s1 own-map route (EgoMap update + waypoint per plan,
replayed over a real val episode), the stall recovery's rescue trajectory, the walker memory per
plan, the seek front-end's step per observation and the slot turn's intent probe per plan.

    python benchmarks/models.py [--json PATH] [--repeats N] [--only all|seek|walkers]

Runs on ONE core (torch.set_num_threads(1)) with the shipped checkpoints (random init if none).
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
import torch


def timeit(fn: Callable[[], object], repeats: int, warmup: int = 3) -> dict[str, float]:
    for _ in range(warmup):
        fn()
    ts = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    a = np.asarray(ts) * 1e3
    return {
        "p50_ms": float(np.percentile(a, 50)),
        "p99_ms": float(np.percentile(a, 99)),
        "mean_ms": float(a.mean()),
    }


def interleaved(
    fns: dict[str, Callable[[], object]], repeats: int, block: int = 10, warmup: int = 3
) -> dict[str, dict[str, float]]:
    """`timeit` for several functions in alternating blocks of `block` calls, so that a host
    whose speed drifts (shared cloud cores) slows them all alike; adds each one's ratio to the
    first one's p50."""
    for fn in fns.values():
        for _ in range(warmup):
            fn()
    ts: dict[str, list[float]] = {name: [] for name in fns}
    for _ in range(max(1, repeats // block)):
        for name, fn in fns.items():
            for _ in range(block):
                t = time.perf_counter()
                fn()
                ts[name].append(time.perf_counter() - t)
    out = {}
    first = float(np.percentile(ts[next(iter(fns))], 50))
    for name, v in ts.items():
        a = np.asarray(v) * 1e3
        out[name] = {
            "p50_ms": float(np.percentile(a, 50)),
            "p99_ms": float(np.percentile(a, 99)),
            "mean_ms": float(a.mean()),
            "vs_first_p50": float(np.percentile(a, 50)) / (first * 1e3),
        }
    return out


def seek_benchmark(min_steps: int = 300) -> dict[str, dict[str, float]]:
    """The seek front-end's cost per observation (`Seeker.step`: detector, evidence, own map,
    search / approach decisions) on the frames of val VLN episodes driven by the pathfollower
    (a step every 0.1 s), for instructions that name the target's colour (one query) and bare
    names (every colour in one batch); `Seeker.answer`; the size check's `measure` on the
    frames in which the detector sees the target; and the opt-in room recogniser's cost per frame
    (`RoomRecogniser.probs` + `RoomEvidence.update`, `reasoner.seek_room_net`; `+
    RoomExtents.update`, its own map and a split every second included,
    `reasoner.seek_room_extents`)."""
    from sparkd.models.detector import TargetDetector
    from sparkd.models.extent import measure
    from sparkd.models.room_evidence import RoomEvidence
    from sparkd.models.room_extents import RoomExtents
    from sparkd.models.room_net import RoomRecogniser
    from sparkd.models.seeker import Seeker
    from sparkd.sim.controllers import make_controller
    from sparkd.sim.episodes import make_episodes
    from sparkd.sim.instructions import target_phrase
    from sparkd.sim.world import World

    det = TargetDetector.load()
    rec = RoomRecogniser.load()
    rooms_t: list[float] = []
    extents_t: list[float] = []
    ts: dict[str, list[float]] = {"colour": [], "bare": []}
    answers: list[float] = []
    sizes: list[float] = []
    for spec in make_episodes("vln", "val", 40):
        kind = "colour" if target_phrase(spec.instruction) == spec.target_object else "bare"
        if len(ts[kind]) >= min_steps:
            continue
        world = World(spec)
        ctrl = make_controller("pathfollower", world)
        seeker = Seeker(spec.instruction, det, world.pose, float(world.settings.sim.fov_deg))
        rooms = RoomEvidence(world.pose[:2], float(world.settings.sim.fov_deg), 12, 0)
        extents = RoomExtents(world.pose[:2], float(world.settings.sim.fov_deg), 12, 0)
        traj = None
        for tick in range(400):
            if world.done:
                break
            if tick % 2 == 0:
                obs = world.observe()
                t0 = time.perf_counter()
                if not seeker.step(world.pose, obs.rgb, obs.depth, world.time):
                    break  # it said "stop"
                ts[kind].append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                seeker.answer(world.pose)
                answers.append(time.perf_counter() - t0)
                visible, blocks = seeker.seen
                if visible > 0.5:
                    t0 = time.perf_counter()
                    measure(obs.depth, blocks)
                    sizes.append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                rooms.update(np.asarray(world.pose), obs.depth, rec.probs(obs.rgb, obs.depth))
                rooms_t.append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                probs = rec.probs(obs.rgb, obs.depth)
                extents.update(np.asarray(world.pose), obs.depth, probs, world.time)
                extents_t.append(time.perf_counter() - t0)
                traj = ctrl.plan(world)
            world.step(traj)
        if all(len(v) >= min_steps for v in ts.values()):
            break
    out = {}
    named = {f"seek front-end step ({k})": v for k, v in ts.items()}
    named |= {"seek front-end answer": answers, "seek size check: measure one frame": sizes}
    named |= {"seek room recogniser: probs + evidence, one frame": rooms_t}
    named |= {"seek room extents: probs + map + split, one frame": extents_t}
    for name, v in named.items():
        a = np.asarray(v) * 1e3
        out[name] = {
            "p50_ms": float(np.percentile(a, 50)),
            "p99_ms": float(np.percentile(a, 99)),
            "mean_ms": float(a.mean()),
            "n": float(len(a)),
        }
    return out


def _driven_plans(min_plans: int) -> Iterator[tuple[Any, Any, int]]:
    """(world, observation, tick) at every plan (0.1 s) of val PointNav episodes, the robot
    driven by the pathfollower among the episode's people, episode after episode until
    `min_plans` plans were given and that episode has ended."""
    from sparkd.sim.controllers import make_controller
    from sparkd.sim.episodes import make_episodes
    from sparkd.sim.world import World

    given = 0
    for spec in make_episodes("pointnav", "val", 20):
        world = World(spec)
        ctrl = make_controller("pathfollower", world)
        traj = None
        for tick in range(600):
            if world.done:
                break
            if tick % 2 == 0:
                obs = world.observe()
                yield world, obs, tick
                given += 1
                traj = ctrl.plan(world)
            world.step(traj)
        if given >= min_plans:
            return


def _per_plan(ts: list[float], **extra: float) -> dict[str, float]:
    a = np.asarray(ts) * 1e3
    out = {
        "p50_ms": float(np.percentile(a, 50)),
        "p99_ms": float(np.percentile(a, 99)),
        "mean_ms": float(a.mean()),
        "plans": float(len(a)),
    }
    return out | {k: float(v) for k, v in extra.items()}


def route_benchmark(min_plans: int = 300) -> dict[str, dict[str, float]]:
    """EgoMap cost per plan on the frames of val PointNav episodes (pathfollower-driven, a plan
    every 0.1 s, until `min_plans` plans): the mean includes the route searches (every 5th plan,
    when off the route or when blocked)."""
    from sparkd.models.egomap import EgoMap
    from sparkd.models.recovery import StallRecovery

    ts: list[float] = []
    searches, episodes = 0, 0
    start_pose, egomap, world = np.zeros(3), EgoMap(), None
    for w, obs, _ in _driven_plans(min_plans):
        if w is not world:  # a new episode
            searches += egomap.replans if world is not None else 0
            world, egomap, episodes = w, EgoMap(), episodes + 1
            egomap.reset(w.pose[:2], w.goal)
            start_pose = w.pose.copy()
        t0 = time.perf_counter()
        egomap.update(obs.depth, w.pose, w.time)
        egomap.waypoint(w.pose)
        ts.append(time.perf_counter() - t0)
    assert world is not None
    searches += egomap.replans
    search_pose = world.pose.copy()  # where the last episode ended
    per_plan = _per_plan(ts, route_searches=searches, episodes=episodes)
    egomap.waypoint(start_pose)  # the whole route of the last episode, on its finished map
    rec = StallRecovery()

    def rescue() -> None:
        rec._until = np.inf  # inside a recovery: every call builds the rescue trajectory
        assert rec.step(0.0, start_pose, egomap) is not None

    return {
        "s1 route: map update + waypoint per plan": per_plan,
        "s1 route: one route search": timeit(lambda: egomap.route(search_pose[:2]), 20),
        "s1 stall recovery: one rescue trajectory": timeit(rescue, 50),
    }


def walker_benchmark(min_plans: int = 300) -> dict[str, dict[str, float]]:
    """The point route's walker memory per plan (`WalkerWatch.update` + `choose`, the planner
    process's work beside the flow's cycle), and the slot goals' (the same on a map of its own,
    whose update it pays for, with `slot_goal`) on the frames of val PointNav episodes: the robot is
    driven by the pathfollower among the episode's people, the map and the shipped fast planner
    (untimed) give the watch what the planner process gives it."""
    from sparkd.models.egomap import EgoMap
    from sparkd.models.planner import FlowPlanner, PointGoal, retime
    from sparkd.models.recovery import slot_map
    from sparkd.models.walkers import WalkerWatch, memory_config, slot_goal
    from sparkd.sim.robot import world_to_robot

    planner = FlowPlanner.load(variant="fast")
    ts: list[float] = []
    ts_slot: list[float] = []  # the slot goals' memory: its own map's update too
    dangers, slot_dangers, episodes = 0, 0, 0
    egomap, watch, world = EgoMap(), WalkerWatch(memory_config(2.0)), None
    own, slot_watch = EgoMap(), WalkerWatch(memory_config(2.0))
    for w, obs, tick in _driven_plans(min_plans):
        if w is not world:  # a new episode
            if world is not None:
                dangers, slot_dangers = dangers + watch.dangers, slot_dangers + slot_watch.dangers
            world, egomap, episodes = w, EgoMap(), episodes + 1
            egomap.reset(w.pose[:2], w.goal)
            watch = WalkerWatch(memory_config(2.0))
            own, slot_watch = slot_map(90.0, w.pose), WalkerWatch(memory_config(2.0))
        pose = w.pose
        egomap.update(obs.depth, pose, w.time)
        goal = world_to_robot(pose, egomap.waypoint(pose)[None])[0]
        res = planner.plan(obs.rgb, obs.depth, PointGoal(goal), seed=tick)
        cands = retime(res.candidates, planner.point_pace)
        t0 = time.perf_counter()
        watch.update(egomap, pose[:2], w.time)
        watch.choose(res.traj, cands, res.scores, pose, w.time, goal, egomap)
        ts.append(time.perf_counter() - t0)
        # the same plan as a slot plan's: the planner process's work for `slot_walker_memory`
        cands = retime(res.candidates, planner.slot_pace)
        t0 = time.perf_counter()
        own.update(obs.depth, pose, w.time)
        slot_watch.update(own, pose[:2], w.time)
        slot_watch.choose(res.traj, cands, res.scores, pose, w.time, slot_goal(res.traj), own)
        ts_slot.append(time.perf_counter() - t0)
    dangers, slot_dangers = dangers + watch.dangers, slot_dangers + slot_watch.dangers
    return {
        "s1 walker memory: update + choose per plan": _per_plan(
            ts, dangers=dangers, episodes=episodes
        ),
        "slot walker memory: own map + update + choose per plan": _per_plan(
            ts_slot, dangers=slot_dangers, episodes=episodes
        ),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", default=None, help="write the results here")
    ap.add_argument("--repeats", type=int, default=50)
    ap.add_argument(
        "--only",
        choices=("all", "seek", "walkers"),
        default="all",
        help="seek: the seek front-end alone; walkers: the walker memories (point route, slots)",
    )
    args = ap.parse_args()
    torch.set_num_threads(1)
    if args.only == "seek":
        _report(seek_benchmark(), args.json)
        return 0
    if args.only == "walkers":
        _report(walker_benchmark(), args.json)
        return 0

    from sparkd.models.bridge import LatentBridge
    from sparkd.models.planner import FlowPlanner, PointGoal, SlotGoal
    from sparkd.models.vlm import VlmReasoner

    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 255, (64, 64, 3), dtype=np.uint8)
    depth = rng.uniform(0.2, 5.0, (64, 64)).astype(np.float32)
    planner = FlowPlanner.load()
    bridge = LatentBridge.load()
    vlm = VlmReasoner.load()
    slots = np.zeros(planner.slot_shape, np.float32)
    res: dict[str, dict[str, float]] = {}
    point = PointGoal(np.array([3.0, 1.0]))
    planners = {", wide": planner}  # the daemon's default is the fast one (planner.variant)
    try:
        planners[", fast"] = FlowPlanner.load(variant="fast")
    except FileNotFoundError:
        print("no shipped fast planner (sparkd train distill): timing the wide one only")
    cycles: dict[str, Callable[[], object]] = {}
    for tag, p in planners.items():
        cycles[f"planner cycle point (Nc=16, J=5, critic{tag})"] = lambda p=p: p.plan(
            rgb, depth, point, n_candidates=16, steps=5
        )
        cycles[f"planner cycle slots (Nc=16, J=5, critic{tag})"] = lambda p=p: p.plan(
            rgb, depth, SlotGoal(slots), n_candidates=16, steps=5
        )
    res.update(interleaved(cycles, args.repeats))
    frames = rng.integers(0, 255, (8, 64, 64, 3), dtype=np.uint8)
    instr = "Walk towards the brown desk in the office area. Stop next to the desk."
    k_gen = 24

    def first_token() -> None:
        next(iter(vlm.generate(frames, instr, max_tokens=1)))

    def decode(streaming: bool) -> Callable[[], None]:
        def f() -> None:
            vlm.streaming = streaming
            for _ in vlm.generate(frames, instr, max_tokens=k_gen):
                pass

        return f

    # prefill, on and off in alternating blocks: timed one after the other, a drifting shared
    # host made the ratio swing by ±0.1 between runs (0.88 and 1.00 at 15:59 on 2026-12-21)
    timed = interleaved(
        {"prefill": first_token, "on": decode(True), "off": decode(False)},
        max(30, args.repeats),
        block=5,
    )
    for r in timed.values():
        del r["vs_first_p50"]
    res["vlm prefill (+1st token)"] = timed.pop("prefill")
    for tag, r in timed.items():
        per_tok = (r["p50_ms"] - res["vlm prefill (+1st token)"]["p50_ms"]) / (k_gen - 1)
        r["per_token_ms"] = per_tok
        r["tokens_per_s"] = 1e3 / max(per_tok, 1e-6)
        res[f"vlm decode {k_gen} tok, streaming {tag}"] = r
    vlm.streaming = True
    on = res[f"vlm decode {k_gen} tok, streaming on"]["tokens_per_s"]
    off = res[f"vlm decode {k_gen} tok, streaming off"]["tokens_per_s"]
    res["decode throughput on/off"] = {"ratio": on / off}
    n_l, d = len(vlm.stream_layers), vlm.hidden_dim
    for k in (1, 4, 8, 16, 32):
        h = rng.normal(size=(k, n_l, d)).astype(np.float32)
        res[f"bridge xattn k={k}"] = timeit(lambda h=h: bridge(h), args.repeats)
    res.update(route_benchmark())
    res.update(walker_benchmark())
    res.update(seek_benchmark())
    try:  # the planner's turn in place for slot goals: the intent probe on one slot set
        from sparkd.models.checkpoint import asset_dir
        from sparkd.models.intent import IntentProbe, SlotTurn

        shim = SlotTurn(IntentProbe.load(asset_dir("intent_label")))
        s = rng.normal(size=planner.slot_shape).astype(np.float32)
        res["slot turn: intent probe + shim, one plan"] = timeit(lambda: shim.step(s), args.repeats)
    except FileNotFoundError:
        print("no shipped intent probe (python -m sparkd.train.intent): slot turn not timed")
    _report(res, args.json)
    return 0


def _report(res: dict[str, dict[str, float]], path: str | None) -> None:
    print(f"{'benchmark':48s} {'p50 ms':>9s} {'p99 ms':>9s}  extra")
    for name, r in res.items():
        extra = {k: round(v, 3) for k, v in r.items() if k not in ("p50_ms", "p99_ms", "mean_ms")}
        p50 = f"{r['p50_ms']:9.3f}" if "p50_ms" in r else " " * 9
        p99 = f"{r['p99_ms']:9.3f}" if "p99_ms" in r else " " * 9
        print(f"{name:48s} {p50} {p99}  {extra if extra else ''}")
    if path:
        with open(path, "w") as f:
            json.dump({"threads": 1, "results": res}, f, indent=2)


if __name__ == "__main__":
    raise SystemExit(main())
