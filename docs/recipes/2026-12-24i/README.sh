#!/usr/bin/env bash
# Session of 2026-12-24 23:39 UTC. Commands in the order they ran; each declaration or rule was
# written here, with the time `date` printed, before the run it governs.
set -euo pipefail
py=.venv/bin/python
V=docs/results/f3_val/2026-12-24i
mkdir -p $V

# Checked first, on USED val seeds (the 2026-12-24h block): acting_episodes.py lists the same 109
# of val 2280..2519 as 2026-12-24h found by running, and vln_list.py over [2287, 2292] prints
# lines identical to the 2026-12-24h logs in both arms (shipped and ROOM_EXTENTS=1).
$py docs/recipes/2026-12-24i/acting_episodes.py val 2280 2520 $V/acting_2280.txt   # 109 of 240
printf "2287\n2292\n" > /tmp/rx/smoke.txt
EPISODES=/tmp/rx/smoke.txt PLANNER=fast $py docs/recipes/2026-12-24i/vln_list.py seek /tmp/rx/smoke_a.json val
EPISODES=/tmp/rx/smoke.txt ROOM_EXTENTS=1 PLANNER=fast $py docs/recipes/2026-12-24i/vln_list.py seek /tmp/rx/smoke_b.json val

# 23:44 UTC, DECLARED before any run on these seeds. A CONFIRMATION of the room extents
# (`reasoner.seek_room_extents`, the daemon's default since 1f01420 on the 2026-12-24h val rule,
# +7.1 [+2.5, +11.7] SR over val 2280..2519; its one test shot showed +0.5 [-3.0, +4.5]).
# Block: FRESH val 2520..2999 (480 episodes, never used). Only the 215 of them whose instruction
# names a room in READ_KINDS are run (acting_episodes.py); on the other 265 both arms run the
# same code path, so their lines are equal by construction (131 of 131 were on 2026-12-24h) and
# they count as zero differences.
# Arm A = the shipped in-process stack without the extents (2026-12-24h arm A's command), arm B =
# ROOM_EXTENTS=1; both through vln_list.py at the commit that holds this declaration; the 215
# episodes dealt alternately to two processes per arm, all four started together.
# Rule (as every one since 2026-12-23): a block meets it iff dSR >= 0, dCol <= 0 and one of the
# two paired 95 % CIs excludes 0 in the better direction. The confirmation is MET iff this block
# (480 episodes, the 265 as zeros) meets it AND the pool of both blocks (2280..2519 and
# 2520..2999, 720 episodes) meets it. Met: the extents stay the default. Not met: the default
# goes back to off (`reasoner.seek_room_extents: false`), opt-in as before 1f01420. No test run
# follows either way (the one test shot was taken). Figures are also given over the acting
# episodes alone; nothing is read from either arm until both are complete.
$py docs/recipes/2026-12-24i/acting_episodes.py val 2520 3000 /tmp/rx/act_2520.txt   # 215 of 480
awk 'NR % 2 == 1' /tmp/rx/act_2520.txt > $V/episodes_0.txt
awk 'NR % 2 == 0' /tmp/rx/act_2520.txt > $V/episodes_1.txt
for k in 0 1; do
  EPISODES=$V/episodes_$k.txt PLANNER=fast $py docs/recipes/2026-12-24i/vln_list.py seek $V/val_shipped_$k.json val > $V/val_shipped_$k.log &
  EPISODES=$V/episodes_$k.txt ROOM_EXTENTS=1 PLANNER=fast $py docs/recipes/2026-12-24i/vln_list.py seek $V/val_extents_$k.json val > $V/val_extents_$k.log &
done
wait
$py docs/recipes/2026-12-24i/confirm_pair.py
# 00:42 UTC read (both arms complete, 215 acting episodes each; no line read before):
#   block 2520..2999 (480 paired, 265 zeros): dSR +1.7 [-0.6, +4.2], dCol +1.0 [-0.8, +3.1];
#     22 up, 14 down. Rule NOT met (dCol > 0, and neither CI excludes 0 the better way).
#   acting episodes alone (215): shipped SR 27.0 [21.4, 33.0], Col 17.2, ends stop/timeout/contact
#     111/67/37; extents SR 30.7 [24.7, 37.2], Col 19.5, 82/91/42.
#   the 2026-12-24h block (240, recomputed here): dSR +7.1 [+2.5, +11.7], dCol -0.8 [-3.8, +2.1].
#   pool 2280..2999 (720): dSR +3.5 [+1.4, +5.7], dCol +0.4 [-1.2, +2.1]; 46 up, 21 down. Rule NOT
#     met (dCol > 0). Acting alone (324): shipped 27.2 %, extents 34.9 %.
# CONFIRMATION NOT MET. As declared, `reasoner.seek_room_extents` goes back to false (opt-in).

# 00:45 UTC, a privileged judge on the episodes of this (now used) block that the extents won or
# lost: ../2026-12-24h/veto_check.py at N=1 on each of the 36 (every end equals arm B's line).
for e in $(cat /tmp/rx/judge.txt); do   # the 22 won and 14 lost, dealt to two processes
  $py docs/recipes/2026-12-24h/veto_check.py 1 $e $V/judge/veto_$e.json
done > $V/judge/judge.log
$py docs/recipes/2026-12-24i/judge_summary.py
#   won: 22 episodes, 78 distinct vetoes, 17 within 3 m of the target (8 episodes), 16 in a true
#     room of the named kind;
#   lost: 14 episodes, 65 distinct vetoes, 33 within 3 m of the target (9 episodes), 35 in a true
#     room of the named kind.
# So the losses are mostly the veto refusing the true target, the recogniser reading the target's
# own room as another kind, and the vetoes are permanent: 36 % of all (51 of 143) were in a room of
# the named kind.

# 00:54 UTC, DECLARED before it runs: arm A (the shipped stack, no extents) on the 235 acting
# episodes of FRESH val 3120..3599 (acting_3120.txt: the instruction names a room in READ_KINDS),
# as the baseline of a LATER declared rule for a variant of the extents' use (the next step the
# judge above names: a veto that is not permanent). Nothing is read from it until that variant's
# arm B on the same episodes is complete; that rule is declared before the variant is built. If the
# shipped code path changes before then, arm A is checked by rerunning some of its episodes.
awk 'NR % 2 == 1' $V/acting_3120.txt > $V/episodes_3120_0.txt
awk 'NR % 2 == 0' $V/acting_3120.txt > $V/episodes_3120_1.txt
for k in 0 1; do
  EPISODES=$V/episodes_3120_$k.txt PLANNER=fast $py docs/recipes/2026-12-24i/vln_list.py seek $V/val_3120_shipped_$k.json val > $V/val_3120_shipped_$k.log &
done
wait

# 00:55 UTC, DECLARED before the variant is built (arm A of 00:54 is running, unread). The variant:
# the room extents with a veto that can be undone (`Seeker(room_extents=, extents_hold=True)`):
# an estimate in a room read as another kind is HELD, not refuted (its evidence is kept, it is
# only skipped while held); a held place is released as soon as its room no longer reads as
# another kind, and all are released (the extents then veto nothing) once the frontier search
# has no frontier left. The frontier cost is unchanged. Built and smoke-run on USED val seeds only
# (the judged episodes of this block, 2520..2999).
# Arm B = ROOM_EXTENTS=1 EXTENTS_HOLD=1 through the recipe committed when arm B starts, on the
# same 235 acting episodes of fresh val 3120..3599, paired with arm A (the other 245 episodes:
# zeros, by construction, as above).
# Rule: the usual one (dSR >= 0, dCol <= 0, one paired 95 % CI excluding 0 the better way) over
# the 480 episodes. Met: the variant becomes the seek default (`reasoner.seek_room_extents` with
# the hold) and ONE test shot runs on VLN test 200000..200199, paired with today's shipped test
# logs (2026-12-24h test_vln_shipped_now_* on the 87 acting episodes, test_vln_extents_* lines on
# the other 113, as test_pair.py). Not met: it stays opt-in, no test run.
# Built after the 00:55 declaration (commit 1e9bd3f): `Seeker(extents_hold=)`,
# `TargetEvidence.best(skip=)`, `reasoner.seek_extents_hold` (opt-in), vln_list.py EXTENTS_HOLD=1.
# Looked at before arm B, on USED val seeds only (2530 and 2717 of the judged block):
# ROOM_EXTENTS=1 without the hold prints lines identical to arm B's of the 23:44 block (the code
# path without holds is unchanged), and with the hold 2530 is lost (the held place is released
# and it stops at it, 6.05 m) and 2717 won (1.69 m). Nothing was tuned.
printf "2530\n2717\n" > /tmp/rx/smoke2.txt
EPISODES=/tmp/rx/smoke2.txt ROOM_EXTENTS=1 PLANNER=fast $py docs/recipes/2026-12-24i/vln_list.py seek /tmp/rx/s2_b.json val
EPISODES=/tmp/rx/smoke2.txt ROOM_EXTENTS=1 EXTENTS_HOLD=1 PLANNER=fast $py docs/recipes/2026-12-24i/vln_list.py seek /tmp/rx/s2_h.json val

# 01:04 UTC, arm B of the 00:55 rule starts, code at 1e9bd3f; arm A still running and unread.
for k in 0 1; do
  EPISODES=$V/episodes_3120_$k.txt ROOM_EXTENTS=1 EXTENTS_HOLD=1 PLANNER=fast $py docs/recipes/2026-12-24i/vln_list.py seek $V/val_3120_hold_$k.json val > $V/val_3120_hold_$k.log &
done
wait

# 2026-12-25 05:32 UTC (started then: .venv had to be made first), a new session: the machine of the last one was shut down mid-run, so the
# arms above stopped short (arm A: 224 of 235 lines, arm B: 106 of 235; no line was read beyond
# the tails that show where each stopped). Each episode is seeded by its own index, so only the
# missing ones run, code unchanged (HEAD differs from 1e9bd3f only in recipes and a docstring),
# into new logs beside the old; hold_pair.py reads val_3120_{arm}_{k}*.log.
for f in $V/val_3120_{shipped,hold}_{0,1}.log; do grep -oE '^[0-9]+ [01] [01] ' $f | awk '{print $1}'; done  # what is done
# rest_3120_{shipped_0a,hold_0a,hold_0b,hold_1a,hold_1b}.txt: the missing indices of each list
EPISODES=$V/rest_3120_shipped_0a.txt PLANNER=fast $py docs/recipes/2026-12-24i/vln_list.py seek $V/val_3120_shipped_0a.json val > $V/val_3120_shipped_0a.log &
for r in 0a 0b 1a 1b; do
  EPISODES=$V/rest_3120_hold_$r.txt ROOM_EXTENTS=1 EXTENTS_HOLD=1 PLANNER=fast $py docs/recipes/2026-12-24i/vln_list.py seek $V/val_3120_hold_$r.json val > $V/val_3120_hold_$r.log &
done
wait

# 05:54 UTC, both arms complete (arm A 235, arm B 235 lines), read together for the first time:
$py docs/recipes/2026-12-24i/hold_pair.py
# block 3120..3599, hold (480 paired): dSR +4.0 [+1.5, +6.7]  dCol -0.8 [-2.9, +1.2]  29 up, 10 down  rule MET
#   acting shipped: SR 25.5 [20.0, 31.1] Col 18.3 over 235 {'stop': 114, 'timeout': 78, 'collision': 43}
#   acting extents: SR 33.6 [27.7, 40.0] Col 16.6 over 235 {'stop': 105, 'timeout': 91, 'collision': 39}
# ("acting extents" is arm B, the extents with the hold.) The rule is MET: as declared at 00:55,
# the variant becomes the seek default (reasoner.seek_room_extents and reasoner.seek_extents_hold
# true) and ONE test shot follows on VLN test 200000..200199, paired as test_pair.py.

# 05:55 UTC, the ONE test shot of the 00:55 rule: arm B (ROOM_EXTENTS=1 EXTENTS_HOLD=1, code at
# 0af5f57, the same path as arm B on val) on the 87 acting episodes of VLN test 200000..200199
# (acting_episodes.py lists exactly 2026-12-24h's extents_used_episodes.txt), dealt to 4
# processes. Paired by test_pair.py here: shipped = 2026-12-24h test_vln_shipped_now_* on these
# 87; the other 113 are zero differences by construction (as on val).
T=docs/results/f3_test/2026-12-24i
$py docs/recipes/2026-12-24i/acting_episodes.py test 0 200 /tmp/rx/acting_test.txt
awk '{print > ("'$T'/test_acting_" ((NR-1)%4) ".txt")}' /tmp/rx/acting_test.txt
for k in 0 1 2 3; do
  EPISODES=$T/test_acting_$k.txt ROOM_EXTENTS=1 EXTENTS_HOLD=1 PLANNER=fast $py docs/recipes/2026-12-24i/vln_list.py seek $T/test_vln_hold_$k.json test > $T/test_vln_hold_$k.log &
done
wait

# 06:00 UTC, DECLARED before any run on these seeds: a confirmation of the new default (the
# extents with the hold), as the 23:44 one was of the extents alone. Fresh val 3600..4079 (480;
# no session has used 3600..4999); both arms only on its 217 acting episodes (the other 263 are
# zero differences by construction). Arm A: the seek front-end as shipped before today
# (vln_list.py without ROOM_EXTENTS); arm B: ROOM_EXTENTS=1 EXTENTS_HOLD=1. Code as at this
# commit; nothing is read from either arm until both are complete.
# Rule: MET iff this block meets the usual rule (dSR >= 0, dCol <= 0, one paired 95 % CI
# excluding 0 the better way) over its 480, AND so does its pool with the 3120..3599 block (960).
# Met: the hold stays the default. Not met: reasoner.seek_room_extents and seek_extents_hold go
# back to false. No test run follows either way (the one test shot of the 00:55 rule is running).
$py docs/recipes/2026-12-24i/acting_episodes.py val 3600 4080 $V/acting_3600.txt  # 217 of 480
awk 'NR % 2 == 1' $V/acting_3600.txt > $V/episodes_3600_0.txt
awk 'NR % 2 == 0' $V/acting_3600.txt > $V/episodes_3600_1.txt
for k in 0 1; do
  EPISODES=$V/episodes_3600_$k.txt PLANNER=fast $py docs/recipes/2026-12-24i/vln_list.py seek $V/val_3600_shipped_$k.json val > $V/val_3600_shipped_$k.log &
  EPISODES=$V/episodes_3600_$k.txt ROOM_EXTENTS=1 EXTENTS_HOLD=1 PLANNER=fast $py docs/recipes/2026-12-24i/vln_list.py seek $V/val_3600_hold_$k.json val > $V/val_3600_hold_$k.log &
done
wait
$py docs/recipes/2026-12-24i/hold_confirm_pair.py
# 06:20 UTC, the test shot complete (87 lines), read:
$py docs/recipes/2026-12-24i/hold_test_pair.py
# test 200000..200199, hold vs shipped (200 paired): dSR +0.0 [-3.5, +3.5]  dCol +4.5 [+1.0, +8.0]  7 up, 7 down  rule not met
#   the 87 only, hold vs shipped (87 paired): dSR +0.0 [-8.0, +8.0]  dCol +10.3 [+3.4, +18.4]  7 up, 7 down  rule not met
#   the 87 only, hold vs extents without it (87 paired): dSR -1.1 [-9.2, +5.7]  dCol +3.4 [-2.3, +9.2]  5 up, 6 down  rule not met
#   acting shipped: SR 25.3 [16.1, 34.5] Col 12.6 over 87 {'stop': 44, 'timeout': 32, 'collision': 11}
#   acting extents: SR 25.3 [16.1, 34.5] Col 23.0 over 87 {'stop': 33, 'timeout': 34, 'collision': 20}
# shipped over 200: SR 28.5 [22.5, 35.0] Col 13.5
# hold over 200: SR 28.5 [22.0, 35.0] Col 18.0
# The val gain does not reach test, and contacts rise there (11 -> 20 on the 87). Nothing is
# chosen on test: the default follows the val rules (the 06:00 confirmation decides whether it
# stays).

# 07:19 UTC, both arms of the 06:00 confirmation complete (217 lines each), read together:
$py docs/recipes/2026-12-24i/hold_confirm_pair.py
# block 3600..4079 (480 paired): dSR +2.1 [-0.2, +4.4]  dCol +1.0 [-1.0, +3.1]  22 up, 12 down  rule not met
#   acting 3600 shipped: SR 29.5 [23.5, 35.5] Col 17.5 over 217 {'stop': 97, 'timeout': 82, 'collision': 38}
#   acting 3600 extents: SR 34.1 [27.6, 40.6] Col 19.8 over 217 {'stop': 94, 'timeout': 80, 'collision': 43}
# block 3120..3599 (480 paired): dSR +4.0 [+1.5, +6.7]  dCol -0.8 [-2.9, +1.2]  29 up, 10 down  rule MET
# pool 3120..4079 (960 paired): dSR +3.0 [+1.2, +4.8]  dCol +0.1 [-1.4, +1.6]  51 up, 22 down  rule not met
#   acting pool shipped: SR 27.4 [23.2, 31.6] Col 17.9 over 452 {'stop': 211, 'timeout': 160, 'collision': 81}
#   acting pool extents: SR 33.8 [29.4, 38.3] Col 18.1 over 452 {'stop': 199, 'timeout': 171, 'collision': 82}
# rule NOT met
$py docs/recipes/2026-12-24i/hold_flips.py 3600
# won 22: vetoed 10, released 6, lifted 1; ends A [4, 12, 6] B [21, 1, 0]
# lost 12: vetoed 6, released 2, lifted 0; ends A [8, 4, 0] B [0, 10, 2]
# same 183: vetoed 86, released 41, lifted 11; ends A [85, 66, 32] B [73, 69, 41]
# NOT met (the block's dCol > 0, its SR CI includes 0; the pool's dCol +0.1 > 0): as declared,
# reasoner.seek_room_extents and reasoner.seek_extents_hold go back to false. No test run.
