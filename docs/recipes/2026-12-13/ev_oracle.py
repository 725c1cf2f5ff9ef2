"""Diagnostic (VAL only): τ* = argmax of the PRIVILEGED safety value (the critic's target) among the
planner's own candidates, or the mode rule with it. Tells whether the value itself is aligned
with closed-loop success, independent of how well the critic learned it."""
import sys, json, time, torch, numpy as np
torch.set_num_threads(1)
from sparkd.models.planner import FlowPlanner, PointGoal
from sparkd.models.critic import safety_value
from sparkd.sim.episodes import make_episodes
from sparkd.sim.robot import world_to_robot, robot_to_world
from sparkd.sim.world import World
from sparkd.train.evaluate import _result, summarize, STOP_RADIUS, PLAN_EVERY
planner_p, rule, n, off, out = sys.argv[1:6]
pl = FlowPlanner.load(planner_p)
specs = make_episodes("pointnav", "val", int(n), seed_offset=int(off))
rows=[]; t0=time.monotonic()
for i, spec in enumerate(specs):
    world = World(spec); tick = 0; traj = None
    while not world.done:
        if tick % PLAN_EVERY == 0:
            g = world_to_robot(world.pose, world.goal)
            if float(np.linalg.norm(g)) < STOP_RADIUS:
                world.stop(); break
            obs = world.observe()
            res = pl.plan(obs.rgb, obs.depth, PointGoal(g), seed=tick, select="random")
            tw = robot_to_world(world.pose, res.candidates)
            v = safety_value(tw, world.esdf(tw[..., :2]), world.pedestrian_states(), world.pose[:2],
                             ped_radius=float(world.crowd.settings.radius), robot_radius=float(world.robot.settings.radius))
            if rule == "argmax":
                k = int(np.argmax(v))
            else:  # mode:f
                f = float(rule.split(":")[1]); c = torch.as_tensor(res.candidates)
                flat = c[..., :2].reshape(c.shape[0], -1); dist = torch.cdist(flat, flat).mean(1)
                near = torch.topk(-dist, max(1, round(f * len(v)))).indices.numpy()
                k = int(near[np.argmax(v[near])])
            traj = res.candidates[k]
        world.step(traj); tick += 1
    r = _result(world); rows.append(r)
    print(i, int(r.success), int(r.collision), round(r.geodesic_end, 2), flush=True)
res = summarize(rows); res["eval_s"] = round(time.monotonic()-t0, 1)
res["per_ep"] = [[int(r.success), int(r.collision)] for r in rows]; res.update(planner=planner_p, rule=rule, oracle=True)
json.dump(res, open(out, "w"), indent=1); print(json.dumps({k: v for k, v in res.items() if k != "per_ep"}), flush=True)
