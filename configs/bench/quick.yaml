# quick: a smoke run of the whole protocol (both tasks, both modes), a few minutes on a laptop.
# Too few episodes for claims: its confidence intervals are wide on purpose; use `standard`.
# 2 tasks × (2 + 3 methods) × 2 modes × 2 episodes = 20 episode runs, target ≤ 3 min, 2 workers.
description: "smoke run: PointNav + VLN, idealized + realistic (vila8b_rtx4090), 2 paired episodes"
tasks:
  pointnav: [s1, pathfollower]
  vln: [stream, wta, single]
modes: [idealized, realistic]
latency: profile:vila8b_rtx4090
episodes: 2
split: test
seed_offset: 0
workers: 2
executor: local
budget_min: 3
