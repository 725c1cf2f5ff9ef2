#!/usr/bin/env bash
# Session of 2026-12-24 16:52 UTC. Commands in the order they ran; each declaration or rule was
# written here, with the time `date` printed, before the run it governs.
set -euo pipefail
py=.venv/bin/python
V=docs/results/f3_val/2026-12-24g
T=docs/results/f3_test/2026-12-24g
mkdir -p $V $T

# Why: s1's walker memory (2026-12-24e) cut PointNav contacts by a third (Col -5.6 [-9.2, -2.3]
# over 480 paired val episodes), but slot (VLN) goals do not use it, and the seek front-end's
# VLN episodes end in a contact in 13.4 % of val 1960..2279 (43 of 320). Built: the same memory
# for slot goals, with progress measured along tau*'s own way (`slot_goal`) in place of the
# point goal; `run_vln(..., walkers=memory_config())`, `planner.slot_walker_memory` (off).
# Smoke (used val 1960..1962, before the declaration; no outcome of the block was read beyond
# these three, which the arm below reruns unchanged): 1960 11 dangers / 6 re-picks, 1961 none
# (its episode line equals the shipped one), 1962 4 / 4.
#   SLOT_WALKERS=1 PLANNER=fast $py docs/recipes/2026-12-24g/vln_eval.py seek 3 1960 /tmp/sw/a.json val

# 16:56 UTC, DECLARED before the arm runs. VLN `stream` with the seek front-end (shipped stack,
# fast planner). Arm B = SLOT_WALKERS=1. Arm A = the shipped arms already committed on val
# 1960..2279 (320 episodes: 2026-12-24d val_1960_shipped, val_2060_shipped, val_2160_pace10,
# val_2220_pace10; the code reproduces them, checked 2026-12-24f at 14:37 UTC; arm B's code path
# with SLOT_WALKERS unset is unchanged). Those episodes served three earlier choices (slot
# recovery, slot pace, frontier gain/hold; none met, none kept), none of them this rule. Rule
# (as every one since 2026-12-23): met iff dSR >= 0, dCol <= 0, and one of the two paired 95 %
# CIs excludes 0 in the better direction. Met: `planner.slot_walker_memory` becomes the default
# and ONE test shot of arm B on VLN test 200000..200199, paired with the shipped test logs
# (2026-12-23b/c test_vln_seek_fast_{0,50,100,150}.log, 30.0 %). Not met: it stays opt-in, no
# test shot.
for off in 1960 2040 2120 2200; do
  SLOT_WALKERS=1 PLANNER=fast $py docs/recipes/2026-12-24g/vln_eval.py seek 80 $off $V/val_${off}_walkers.json val > $V/val_${off}_walkers.log &
done
wait
$py docs/recipes/2026-12-22/paired_logs.py \
  <(cat docs/results/f3_val/2026-12-24d/val_{1960,2060}_shipped.log docs/results/f3_val/2026-12-24d/val_{2160,2220}_pace10.log) \
  <(cat $V/val_{1960,2040,2120,2200}_walkers.log)
# 17:51 UTC read (320 paired): shipped SR 34.4, Col 13.4 (ends stop/timeout/contact 145/132/43);
# slot walker memory SR 36.2, Col 10.3 (160/127/33). dSR +1.9 [-2.8, +6.6], dCol -3.1 [-6.9,
# +0.6]; 31 up, 25 down. Both point the better way, neither CI excludes 0: NOT MET. The option
# stays opt-in (`planner.slot_walker_memory: false`), no test shot. The memory saw a danger in
# 290 of the 320 episodes (13502 dangers, 3647 re-picks).

# Cost, 17:52 UTC, idle host (nothing else running): the slot memory per plan, its own map's
# update included, beside the point route's (same 391 pathfollower-driven val PointNav plans).
$py benchmarks/models.py --only walkers --json runs/perf/walkers_2026-12-24g.json

# 17:52 UTC, DECLARED before the arms run: a MEASUREMENT with no choice attached. The F3 item
# "tau* by the critic lowers collisions against a random candidate" rests on 400 test episodes
# (200000..200399: critic - random Col -4.0 [-8.2, +0.2]). Both arms of the shipped s1 (critic,
# and select=random) run on 200 test episodes never used, 200400..200599, and are reported
# alone and pooled with the first 400 (600 paired). This is the last extension of that
# measurement (the third look at it): the pooled 600 figure is the final one, whatever it
# says, and it is reported with the 95 % CI and, for the three looks, a 98.3 % CI (0.05 / 3).
# Nothing is changed on it.
for off in 400 500; do
  $py docs/recipes/2026-12-24e/pn_memory.py 100 $off $T/test_s1_mem_${off}.json test lines=1 memory=1 > $T/test_s1_mem_${off}.log &
  $py docs/recipes/2026-12-24e/pn_memory.py 100 $off $T/test_s1_mem_random_${off}.json test lines=1 memory=1 select=random > $T/test_s1_mem_random_${off}.log &
done
wait

# 17:53 UTC, a diagnostic (used val seeds 9600.., the recogniser's calibration scenes; nothing
# chosen on it): what pooling the room recogniser's blocks per room would give with perfect
# room extents (the blocks' true room kinds), from m frames that show the room.
$py docs/recipes/2026-12-24g/room_pool.py $V/room_pool_9600.json
# read 17:56 UTC: block accuracy 54.6 %; pooled room accuracy m=1 44.3 % (325 rooms), m=3
# 65.4 % (306), m=10 84.8 % (145). At m=10 the named kind's pooled share is >= 0.24 for 90 %
# of rooms of that kind, and <= 0.13 for 90 % of (room, other kind) pairs. Reading corner
# 1 of 9, dining area 10 of 17 at m=10; hallway, lounge and office area all right.

# 17:58 UTC, the other half (used val 1960..1965, a first look; nothing chosen on it): does the
# own map split into the true rooms? A passive wall-lines map of the seeker's frames, door gaps
# closed by 1.6 m, segmented every 10 s against the scene's room boxes.
$py docs/recipes/2026-12-24g/room_extents.py 6 1960 $V/room_extents_1960_close16.json
# read 18:06 UTC: 12 snapshots, cell-weighted purity 0.94 (p10 0.74); 1964 merged 3 rooms into
# one component (purity 0.66), 1965 split its 2 rooms right.
# 18:35 UTC read. New 200 (200400..200599): s1 SR 69.5 %, Col 14.5 %; random arm Col 16.0 %;
# critic - random Col -1.5 [-7.5, +4.5]. Pooled 600 (200000..200599, the final figure, as
# declared): s1 SR 70.7 % [67.0, 74.2], Col 14.2 % [11.5, 17.0]; critic - random Col -3.2
# [-6.5, +0.2] (95 %), [-7.2, +1.0] (98.3 %): not significant. No further extension.
#   docs/recipes/2026-12-24e/pair.py RANDOM_JSONS CRITIC_JSONS (2026-12-24e, -f, -g files)

# 18:35 UTC, the extents diagnostic on 20 more used val episodes (1966..1985), door closing
# 2.4 m; and at 1.6 m with POOL=1 (added 18:38 UTC: the recogniser's blocks pooled per
# component, the end-to-end reading; the segmentation figures are the same code path), which
# replaced a plain 1.6 m run stopped after 3 episodes.
$py docs/recipes/2026-12-24g/room_extents.py 20 1966 $V/room_extents_1966_close24.json 2.4 > $V/room_extents_1966_close24.log &
POOL=1 $py docs/recipes/2026-12-24g/room_extents.py 20 1966 $V/room_extents_1966_close16_pool.json 1.6 > $V/room_extents_1966_close16_pool.log &
wait
# read 18:47 UTC (20 episodes, 44 snapshots): cell-weighted purity 0.984 at 1.6 m (0.985 at
# 2.4 m); components per room 1.02 (1.06); rooms found / seen 0.96 (0.91). Two snapshots merge
# rooms (1984 0.75, 1985 0.60), both at 10 s. Pooled reading (POOL=1): 70 of 88 component reads
# right (79.5 %); 63 of 73 (86.3 %) with >= 5000 block views. Wrong big ones: bedroom, storage
# room, classroom and a merged kitchen read as office area; a reading corner as lounge.
