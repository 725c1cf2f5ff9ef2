# full: five times standard, for tight CIs (±~4 SR points at 500 episodes). 7000 episode runs;
# meant for a many-core box or a ray cluster: `sparkd bench --suite full --executor ray`.
description: "all methods, 500 paired test episodes per cell, idealized + realistic (vila8b_rtx4090)"
tasks:
  pointnav: [s1, pathfollower, orca]
  vln: [stream, wta, meanpool, single]
modes: [idealized, realistic]
latency: profile:vila8b_rtx4090
episodes: 500
split: test
seed_offset: 0
workers: 16
executor: local
budget_min: 240
