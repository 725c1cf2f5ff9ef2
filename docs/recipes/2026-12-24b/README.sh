#!/usr/bin/env bash
# Session of 2026-12-24 03:51 UTC. Commands in the order they ran; each declaration or rule was
# written here, with the time `date` printed, before the run it governs. Val only unless said.
set -euo pipefail
py=.venv/bin/python
V=docs/results/f3_val/2026-12-24b
mkdir -p $V

# 03:52 UTC, a diagnostic (a bound; nothing is chosen on it): which consumer of the own map turns
# the true walls into success? The hard-walls bound (2026-12-23c, walls in the kept layer, which
# the route, the replan trigger and the stall recovery all read) is +16.7 on val 8060..8179; a
# perfect SOFT prior through the route cost only +4..+8 (2026-12-24). Here the true walls go to
# the route search alone, hard: give=all (every true wall cell), give=unknown (only on cells
# never observed: a perfect hard prior). Same 120 episodes, paired with the shipped s1 there.
$py docs/recipes/2026-12-24b/pn_route_walls.py 120 8060 $V/val_8060_route_all.json give=all
$py docs/recipes/2026-12-24b/pn_route_walls.py 120 8060 $V/val_8060_route_unknown.json give=unknown
$py docs/recipes/2026-12-14/paired_test.py s1=docs/results/f3_val/2026-12-23c/val_8060_s1.json \
  all=$V/val_8060_route_all.json unknown=$V/val_8060_route_unknown.json \
  walls=docs/results/f3_val/2026-12-23c/val_8060_s1_walls_a.json,docs/results/f3_val/2026-12-23c/val_8060_s1_walls_b.json \
  soft50=docs/results/f3_val/2026-12-24/val_8060_oracle_doors_open_c50.json \
  --pairs all-s1 unknown-s1 unknown-walls unknown-soft50
# 04:04 UTC read: s1 55.0 %; route-only, all walls 71.7 % (Col 20.8); route-only, never-observed
# cells only 71.7 % (Col 20.0; ends stop/timeout/contact 85/11/24). unknown − s1 +16.7 [+9.2,
# +24.2], Col −7.5 [−13.3, −1.7]; unknown − walls-in-the-kept-layer +0.0 [−3.3, +3.3]; unknown −
# perfect soft prior at cost 50 +10.8 [+1.7, +20.0]. So the route alone carries the whole bound,
# and a perfect prior on the never-observed cells carries all of it when it is HARD. Why the soft
# cost loses it (trace of val 8066, picture soft_prior_route_8066.png): with a finite cost a route
# always exists, so when the own map closes the inside ways (a person or noise in the door) the
# route goes out through the predicted outside and round, instead of the people fallback (the
# kept layer alone) that the hard prior reaches. Next: the learned prior as obstacles, with the
# route searched without it when it leaves no way (EgoMapConfig.layout_block_p).
