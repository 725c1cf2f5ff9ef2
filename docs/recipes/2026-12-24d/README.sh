#!/usr/bin/env bash
# Session of 2026-12-24 08:43 UTC. Commands in the order they ran; each declaration or rule was
# written here, with the time `date` printed, before the run it governs. Val only unless said.
set -euo pipefail
py=.venv/bin/python
V=docs/results/f3_val/2026-12-24d
T=docs/results/f3_test/2026-12-24d
mkdir -p $V $T

# 08:46 UTC, a trace (used val 1764, the timeout traced last session; nothing chosen on it):
# the robot stands at (13.43, 9.52) from t = 14 s to the end (315 s) while the answer says "head
# left" and τ* is often 1.4-1.7 m long. The world's ESDF there is 0.255 m, the robot's radius
# 0.25: it is pressed against a blue chair 44 degrees to its left, every τ* starts into the chair,
# and a unicycle cannot slide along it. s1 has a stall recovery for this (2026-12-15); the slot
# goals had none. Built: `SlotRecovery` (sparkd/models/recovery.py), the same stall test and
# step-off rule with s1's constants (RecoveryConfig: 3 s / 0.3 m, a seen obstacle within 0.45 m,
# a 0.375 m step, hold 2 s), on a map of the planner's own (the robot's depth and pose).
# 08:48 UTC, smoke on used val episodes: 1764 timeout -> success; 9660..9667 run.
#   PLANNER=fast SLOT_RECOVERY=1 $py docs/recipes/2026-12-24d/vln_eval.py seek 1 1764 /tmp/v.json val

# 08:50 UTC, DECLARED before either arm runs. VLN `stream` with the seek front-end (the shipped
# stack, fast planner). Arm B = planner.slot_recovery (SlotRecovery with the constants above);
# arm A = shipped. Fresh VLN val 1960..2159, 200 paired (no session has used them). Rule (as
# every one since 2026-12-23): met iff ΔSR >= 0, ΔCol <= 0, and one of the two paired 95 % CIs
# excludes 0 in the better direction. Met: planner.slot_recovery becomes the default and ONE
# test shot of arm B on 200000..200199, paired with the shipped arm's test logs of 2026-12-23
# (docs/results/f3_test/2026-12-23c/test_vln_seek_fast_*.log, 30.0 %). Not met: it stays
# opt-in, no test shot.
for off in 1960 2060; do
  PLANNER=fast $py docs/recipes/2026-12-24d/vln_eval.py seek 100 $off $V/val_${off}_shipped.json val > $V/val_${off}_shipped.log &
  PLANNER=fast SLOT_RECOVERY=1 $py docs/recipes/2026-12-24d/vln_eval.py seek 100 $off $V/val_${off}_recovery.json val > $V/val_${off}_recovery.log &
done
wait
$py docs/recipes/2026-12-22/paired_logs.py <(cat $V/val_1960_shipped.log $V/val_2060_shipped.log) \
  <(cat $V/val_1960_recovery.log $V/val_2060_recovery.log)
# 10:02 UTC read: shipped 37.0 %, Col 11.5 (ends stop/timeout/contact 94/83/23); slot_recovery
# 37.0 %, Col 13.0 (97/77/26). ΔSR +0.0 [-3.5, +3.5], ΔCol +1.5 [+0.0, +3.5]; 6 up, 6 down.
# NOT MET: planner.slot_recovery stays opt-in, no test shot. The recovery stepped the robot off
# 116 times in 64 episodes (153 more stalls were not pressed). Of those 64, 52 were shipped
# timeouts: 42 still time out, 7 end in a stop, 3 in a contact; the other 136 episodes are
# identical in both arms. Freed from the furniture, the robot still does not find the target in
# its time budget.

# 10:05 UTC, DECLARED before either arm runs. Timeouts are the largest share of the failures
# (83 of 200 above), and freed robots still time out, so: does a faster slot-goal pace (1.3, as
# s1's point_pace; 2026-12-21 with the wide planner +2.1 [-4.2, +8.3] over 240, not adopted)
# help with the fast planner? Arm B = SLOT_PACE=1.3, arm A = shipped (1.0). Fresh VLN val
# 2160..2279, 120 paired. Rule as above (ΔSR >= 0, ΔCol <= 0, one CI excluding 0 in the better
# direction). Met: the pace is proposed as the default, to be confirmed with one test shot in
# the next session (this session has no time left for it). Not met: stays 1.0.
for off in 2160 2220; do
  PLANNER=fast $py docs/recipes/2026-12-24d/vln_eval.py seek 60 $off $V/val_${off}_pace10.json val > $V/val_${off}_pace10.log &
  PLANNER=fast SLOT_PACE=1.3 $py docs/recipes/2026-12-24d/vln_pace.py seek 60 $off $V/val_${off}_pace13.json val > $V/val_${off}_pace13.log &
done
wait
$py docs/recipes/2026-12-22/paired_logs.py <(cat $V/val_2160_pace10.log $V/val_2220_pace10.log) \
  <(cat $V/val_2160_pace13.log $V/val_2220_pace13.log)
# 10:58 UTC read: pace 1.0 30.0 %, Col 16.7 (ends stop/timeout/contact 51/49/20); pace 1.3
# 27.5 %, Col 19.2 (53/44/23). ΔSR -2.5 [-10.8, +5.8], ΔCol +2.5 [-6.7, +12.5]; 11 up, 14 down.
# NOT MET: the slot pace stays 1.0. As with the recovery, fewer timeouts (49 -> 44) but as many
# more stops and contacts as successes lost: reaching more ground faster does not find the
# target more often.
