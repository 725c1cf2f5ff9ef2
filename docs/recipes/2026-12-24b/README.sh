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

# 04:06 UTC. Built: EgoMapConfig.layout_block_p, the prior as obstacles (never-observed cells with
# p >= P block the route through both layers, then the kept one, before the searches without the
# prior). Smoke runs (not counted): pn_oracle_prior.py on 8066 and 8086, and pn_layout.py
# block=0.5 ckpt=prior_b on val 8660..8662 (so fresh PointNav val now starts at 8670).
# The learned priors' hard masks on the held-out val maps 9800..9819 (/tmp/pr.py, a report: the
# share of never-observed cells inside the building that p >= 0.5 blocks, and how many of those lie
# within 0.2 m of a true wall): prior A 29 % blocked, 21 % of them near a wall (interior wall
# recall 43 %); prior B 22 % blocked, 34 % near a wall (recall 51 %). At p >= 0.9: 6 % / 5 %
# blocked, 21 % / 31 % near a wall. Interior floor would be closed far more often than interior
# walls found: neither learned prior is a hard prior of the interior walls.
# Two diagnostics on the bound's block (val 8060..8179; nothing chosen): the perfect prior through
# the new mode, doors open (block 0.5, no cost: should repeat route-only give=unknown), and doors
# closed (every wall line known, not its door; the most a layout prior could know), block 0.5 with
# the cost 10 for the searches after the block (a wall line whose door is unseen is crossed at its
# cheapest point only when no way round it is known).
$py docs/recipes/2026-12-24/pn_oracle_prior.py 120 8060 $V/val_8060_oracle_block_open.json doors=open cost=0 block=0.5
$py docs/recipes/2026-12-24/pn_oracle_prior.py 120 8060 $V/val_8060_oracle_block_closed.json doors=closed cost=10 block=0.5
$py docs/recipes/2026-12-14/paired_test.py s1=docs/results/f3_val/2026-12-23c/val_8060_s1.json \
  unknown=$V/val_8060_route_unknown.json bopen=$V/val_8060_oracle_block_open.json \
  bclosed=$V/val_8060_oracle_block_closed.json \
  softclosed=docs/results/f3_val/2026-12-24/val_8060_oracle_doors_closed.json \
  --pairs bopen-s1 bopen-unknown bclosed-s1 bclosed-softclosed
# 04:19 UTC read: perfect prior, doors open, block mode 70.0 % (Col 20.0; ends 83/13/24), − s1
# +15.0 [+8.3, +22.5], − route-only give=unknown −1.7 [−4.2, +0.0] (the new mode repeats the
# bound). Doors closed (every wall line known, not its door), block + cost 10: 67.5 % (Col 21.7;
# 80/14/26), − s1 **+12.5 [+4.2, +21.7]**, − the same knowledge as a cost alone (63.3 %) +4.2
# [−2.5, +10.8]. So a prior that only knows where the wall lines run, not their doors, is worth
# most of the bound through the block mode. The floor plans are BSP cuts (`sparkd.sim.layouts`):
# every wall spans its parent rectangle, straight, 2.5 m high (furniture <= 1.8 m).
#
# 04:22 UTC. Built: EgoMapConfig.layout_source = "wall_lines", a rule in place of the learned
# net: the own map also keeps wall-high cells (seen reaching wall_top_m), and a straight run of
# them >= 1 m is taken to go on along its axis through never-observed cells up to wall_lines_m
# (8 m) or the first observed cell (p = 0.9 there). Sanity pictures on TRAIN episodes 1500..1503
# (/tmp/wl_img.py, not kept); route search 24–41 ms p50 with it.
#
# 04:22 UTC, the declared comparison, written before either arm runs. Fresh val PointNav
# 8670..8909 (240 paired; val then used through 8909): the shipped s1 against s1 with
# layout_source=wall_lines, layout_block_p=0.5, layout_cost=10 (the settings of the doors-closed
# bound above, fixed before this run). Rule: ΔSR >= 0, ΔCol <= 0, and the 95 % paired CI of ΔSR
# or of ΔCol excludes 0 in the better direction. Only then the new default and one test shot on
# 200000..200199 (paired with the shipped test file of 2026-12-23b), reported whatever it says.
for o in 8670 8790; do
  $py docs/recipes/2026-12-24/pn_layout.py 120 $o $V/val_${o}_base.json val
  $py docs/recipes/2026-12-24/pn_layout.py 120 $o $V/val_${o}_lines.json val layout=10 block=0.5 source=wall_lines
done
$py docs/recipes/2026-12-14/paired_test.py base=$V/val_8670_base.json,$V/val_8790_base.json \
  lines=$V/val_8670_lines.json,$V/val_8790_lines.json --pairs lines-base
# 04:55 UTC read: base 66.7 % [60.4, 72.5], Col 17.1; wall lines 69.2 % [63.3, 75.0], Col 19.6;
# ΔSR +2.5 [−2.9, +7.9], ΔCol +2.5 [−2.5, +7.1] (8670: 63.3 → 66.7, 8790: 70.0 → 71.7). Ends
# (stop/timeout/contact) 158/41/41 → 164/29/47. The rule is NOT met (ΔCol > 0, neither CI excludes
# 0): not the default, no test shot on it. Flips: 15 timeouts become successes and 9 contacts; 9
# successes become timeouts; successes and contacts swap 11 each way. The lines do what the bound
# said (timeouts 41 → 29), and about a third of the freed episodes end in a contact.
#
# 04:55 UTC, a replication declared before it runs, for the size of the effect only: the decision
# above stands (not met, not the default, no test shot) whatever this says. The same two arms on
# fresh val 8910..9149 (240; val then used through 9149), reported alone and pooled with
# 8670..8909 (480).
for o in 8910 9030; do
  $py docs/recipes/2026-12-24/pn_layout.py 120 $o $V/val_${o}_base.json val
  $py docs/recipes/2026-12-24/pn_layout.py 120 $o $V/val_${o}_lines.json val layout=10 block=0.5 source=wall_lines
done
$py docs/recipes/2026-12-14/paired_test.py base=$V/val_8910_base.json,$V/val_9030_base.json \
  lines=$V/val_8910_lines.json,$V/val_9030_lines.json --pairs lines-base
$py docs/recipes/2026-12-14/paired_test.py \
  base=$V/val_8670_base.json,$V/val_8790_base.json,$V/val_8910_base.json,$V/val_9030_base.json \
  lines=$V/val_8670_lines.json,$V/val_8790_lines.json,$V/val_8910_lines.json,$V/val_9030_lines.json \
  --pairs lines-base
# 05:40 UTC read, the replication (decides nothing, as declared): 8910..9149 base 59.2 % [52.9,
# 65.4], Col 21.2; lines 66.7 % [60.8, 72.5], Col 20.8; ΔSR +7.5 [+1.7, +13.8], ΔCol −0.4 [−5.4,
# +4.6] (8910: 61.7 → 65.8, 9030: 56.7 → 67.5; ends 141/48/51 → 159/31/50). Pooled 480: base
# 62.9 % [58.5, 67.1], lines 67.9 % [63.8, 72.1]; ΔSR +5.0 [+0.8, +9.2], ΔCol +1.0 [−2.5, +4.6].
# Timeouts 89 → 60 over the 480. The declared decision stands: the rule was not met on
# 8670..8909, so the lines are not the default and get no test shot on this evidence.
#
# 05:41 UTC, a CONFIRMATION declared before it runs, and the decision it carries: the same two
# arms, the same settings, on fresh val 9150..9389 (240 paired; PointNav val then used through
# 9389), judged alone by the same rule (ΔSR >= 0, ΔCol <= 0, the paired CI of ΔSR or ΔCol
# excluding 0 in the better direction). Met: the next step is the lines as the default and one
# test shot on 200000..200199 paired with docs/results/f3_test/2026-12-23b/test_s1_fast.json,
# reported whatever it says (not in this session: no time for the shot and a CI after it). Not
# met: the lines stay opt-in and this line of work stops on val. Three looks at the same arm,
# reported together: this is the third.
for o in 9150 9270; do
  $py docs/recipes/2026-12-24/pn_layout.py 120 $o $V/val_${o}_base.json val
  $py docs/recipes/2026-12-24/pn_layout.py 120 $o $V/val_${o}_lines.json val layout=10 block=0.5 source=wall_lines
done
$py docs/recipes/2026-12-14/paired_test.py base=$V/val_9150_base.json,$V/val_9270_base.json \
  lines=$V/val_9150_lines.json,$V/val_9270_lines.json --pairs lines-base
# 06:27 UTC read, the confirmation: base 65.0 % [59.2, 70.8], Col 18.3; lines 66.2 % [60.4, 72.1],
# Col 22.5; ΔSR +1.2 [−4.6, +7.1], ΔCol +4.2 [−0.8, +8.8] (9150: 66.7 → 66.7, 9270: 63.3 → 65.8;
# ends 155/41/44 → 156/30/54). NOT met: the lines stay opt-in, no test shot, and this line of
# work stops on val, as declared. All three looks pooled (720 paired, a report): ΔSR +3.8 [+0.4,
# +7.2], ΔCol +2.1 [−0.7, +5.0]; timeouts 130 → 90, contacts 126 → 151. PointNav val is now used
# through 9389 (fresh from 9390; 9800..9819 hold the layout prior's val maps).
