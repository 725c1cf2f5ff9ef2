#!/usr/bin/env bash
# Session of 2026-12-24 19:46 UTC. Commands in the order they ran; each declaration or rule was
# written here, with the time `date` printed, before the run it governs.
set -euo pipefail
py=.venv/bin/python
V=docs/results/f3_val/2026-12-24h
mkdir -p $V

# 19:47 UTC, DECLARED before any run of this session. The next VLN step named since 2026-12-22 is
# the room extents' use: the robot's own map split into rooms (walls and their straight lines,
# door gaps closed), the room recogniser's blocks pooled per room, and (1) a veto of target
# estimates in a room read confidently as another kind, (2) a frontier cost for frontiers in
# rooms read as another kind. It is built after this declaration, on used val seeds only
# (1960..1985 and the recogniser's calibration scenes, whose diagnostics 2026-12-24g fixed its
# premises), and made opt-in (`reasoner.seek_room_extents`, off).
# Arm A = the shipped stack (VLN `stream`, seek front-end, fast planner), on FRESH val
# 2280..2519 (240 episodes, never used). It starts now, before arm B exists, so that both arms
# fit this session; its logs are not read (no line of them looked at) until arm B's are complete.
# Arm B = ROOM_EXTENTS=1 through docs/recipes/2026-12-24h/vln_eval.py as committed when arm B
# starts (that commit is named below when it runs), same 240 episodes.
# Rule (as every one since 2026-12-23): met iff dSR >= 0, dCol <= 0, and one of the two paired
# 95 % CIs excludes 0 in the better direction. Met: the option becomes the default and ONE test
# shot of arm B on VLN test 200000..200199, paired with the shipped test logs (2026-12-23b/c
# test_vln_seek_fast_{0,50,100,150}.log, 30.0 %). Not met: it stays opt-in, no test shot.
# Arm A also serves later as the fresh-val baseline for any other option's confirmation.
for off in 2280 2400; do
  PLANNER=fast $py docs/recipes/2026-12-24g/vln_eval.py seek 120 $off $V/val_${off}_shipped.json val > $V/val_${off}_shipped.log &
done
wait
# (The first start of arm A, at 19:47 UTC, failed at once: this checkout had no .venv. `make venv`
# ran, and arm A started again at 19:49 UTC, unchanged; the two empty error logs were removed.)

# Built after the declaration (commit ea744b2): `sparkd.models.room_extents`, `Seeker(room_extents=)`,
# `reasoner.seek_room_extents` (off). Looked at before arm B, on USED val seeds only:
# * smoke, ROOM_EXTENTS=1 on val 1960..1962 (vln_eval.py, below): 1962 refused its target twice;
# * what the veto refuses (privileged judge, val 1960..1985, the first version without READ_KINDS):
#   48 vetoes in 8 of 26 episodes, 13 within 3 m of the target, most of those where the named kind
#   is one the pooled recogniser reads badly (the reading corner, 1962; the dining area, 1982).
#   So the use is limited to the named kinds the recogniser's pooled reading got right in >= 75 %
#   of >= 10 calibration rooms (room_pool_9600.json of 2026-12-24g, used val 9600..):
#   `READ_KINDS` = bedroom, hallway, kitchen, lobby, lounge, office area. Nothing else was tuned.
$py docs/recipes/2026-12-24h/veto_check.py 26 1960 /tmp/rx/veto_1960.json > /tmp/rx/veto_1960.log
#   (log: docs/results/f3_val/2026-12-24h/veto_check_1960.log)

# 20:07 UTC, arm B of the 19:47 rule starts, code at ea744b2 (READ_KINDS in); arm A still running
# and unread. Same 240 fresh val episodes.
for off in 2280 2400; do
  ROOM_EXTENTS=1 PLANNER=fast $py docs/recipes/2026-12-24h/vln_eval.py seek 120 $off $V/val_${off}_extents.json val > $V/val_${off}_extents.log &
done
wait
$py docs/recipes/2026-12-22/paired_logs.py <(cat $V/val_{2280,2400}_shipped.log) <(cat $V/val_{2280,2400}_extents.log)
# 21:13 UTC read (240 paired, fresh val 2280..2519): shipped SR 32.9, Col 15.4 (ends stop/timeout/
# contact 115/88/37); room extents SR 40.0, Col 14.6 (111/94/35). dSR +7.1 [+2.5, +11.7], dCol
# -0.8 [-4.2, +2.1]; 24 up, 7 down. dSR >= 0, dCol <= 0 and the SR CI excludes 0: MET.
# So `reasoner.seek_room_extents` becomes the default, and the ONE test shot runs now.

# 21:14 UTC, the test shot declared by the 19:47 rule: arm B on VLN test 200000..200199, paired with
# the shipped test logs (2026-12-23b/c test_vln_seek_fast_{0,50,100,150}.log, 30.0 %). Reported as
# it comes out; nothing is changed on it.
T=docs/results/f3_test/2026-12-24h
mkdir -p $T
for off in 0 50 100 150; do
  ROOM_EXTENTS=1 PLANNER=fast $py docs/recipes/2026-12-24h/vln_eval.py seek 50 $off $T/test_vln_extents_${off}.json test > $T/test_vln_extents_${off}.log &
done
wait
$py docs/recipes/2026-12-22/paired_logs.py \
  <(cat docs/results/f3_test/2026-12-23b/test_vln_seek_fast_{0,50}.log docs/results/f3_test/2026-12-23c/test_vln_seek_fast_{100,150}.log) \
  <(cat $T/test_vln_extents_{0,50,100,150}.log)
# 21:51 UTC read (200 paired with the 2026-12-23 shipped test logs): shipped SR 30.0, Col 14.0
# (110/62/28); room extents SR 29.0, Col 16.5 (88/79/33). dSR -1.0 [-5.5, +3.5], dCol +2.5
# [-1.0, +6.5]; 9 up, 11 down.
# BUT that pairing is not clean: of the 113 test episodes whose instruction names no room in
# READ_KINDS (where arm B runs the shipped code path unchanged; on val all 131 such lines were
# identical to arm A's), 48 differ from the 2026-12-23 logs. The code changed in between on the
# slot path, so those logs are not today's shipped stack.

# 21:52 UTC, DECLARED before it runs: a MEASUREMENT with no choice attached (the choice was made
# on val, above, and stands whatever this says). Today's shipped stack (arm A's command) on the 87
# test episodes of 200000..200199 where arm B used the extents (the other 113 are arm B's lines by
# construction, as on val), so that the test shot is paired against today's code. Both pairings
# are reported.
for k in 0 1 2 3; do
  ( for e in $(cat /tmp/rx/test_used_$k.txt); do   # the 87 indices, dealt to 4 processes
      PLANNER=fast $py docs/recipes/2026-12-24g/vln_eval.py seek 1 $e /tmp/rx/t_$e.json test
    done > $T/test_vln_shipped_now_$k.log ) &
done
wait
$py docs/recipes/2026-12-24h/test_pair.py
# 22:06 UTC read. Against today's shipped stack (200 paired: the 87 reruns, arm B's own lines on
# the other 113): shipped SR 28.5 [22.5, 34.5], Col 13.5 (106/67/27); room extents SR 29.0 [23.0,
# 35.5], Col 16.5 (88/79/33). dSR +0.5 [-3.0, +4.5], dCol +3.0 [-0.5, +6.5]; 8 up, 7 down.
# The val gain (+7.1) does not show on test. Nothing is changed on it: the default was chosen on
# val by the declared rule and stays; a confirmation on fresh val is what could overturn it.

# 22:05 UTC, idle host: the cost per frame (the recogniser + its own map + a split every second).
$py benchmarks/models.py --only seek --json runs/perf/seek_2026-12-24h.json
