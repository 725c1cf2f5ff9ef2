# standard: the numbers docs/benchmark.md reports. Every method of a task sees the same 100 test
# episodes in both modes, so paired differences (stream − wta, stream − meanpool, idealized −
# realistic) get paired bootstrap CIs. 1400 episode runs; target ≤ 90 min with 2 workers.
description: "all methods, 100 paired test episodes per cell, idealized + realistic (vila8b_rtx4090)"
tasks:
  pointnav: [s1, pathfollower, orca]
  vln: [stream, wta, meanpool, single]
modes: [idealized, realistic]
latency: profile:vila8b_rtx4090
episodes: 100
split: test
seed_offset: 0
workers: 2
executor: local
budget_min: 90
