#!/usr/bin/env bash
# Session of 2026-12-24 06:39 UTC. Commands in the order they ran; each declaration or rule was
# written here, with the time `date` printed, before the run it governs. Val only unless said.
set -euo pipefail
py=.venv/bin/python
V=docs/results/f3_val/2026-12-24c
mkdir -p $V

# 06:44 UTC, smoke (used val 9660..9671, nothing chosen on it): the two new Seeker options run,
# and change picks and ends on some episodes (9660: identical; 9662: timeout -> success).
#   PLANNER=fast ROUTE_MEMORY=1 WALL_LINES=1 $py docs/recipes/2026-12-24c/vln_eval.py seek 10 9662 /tmp/v1.json val

# 06:50 UTC, DECLARED before either arm runs. VLN `stream` with the seek front-end (the shipped
# stack, fast planner). Arm B = route_memory + wall_lines together (the route to a target
# estimate starts on a copy of everything the explorer has mapped, instead of an empty map; the
# explorer's map predicts unseen stretches of seen straight walls: route block 0.5 + cost 10,
# frontiers facing only such cells dropped). Arm A = shipped. Fresh VLN val 1760..1959, 200
# paired. Rule (as s1's): met iff ΔSR >= 0, ΔCol <= 0, and one of the two paired 95 % CIs
# excludes 0 in the better direction. Met: both options become the default
# (reasoner.seek_route_memory / seek_wall_lines) and ONE test shot on 200000..200199. Not met:
# they stay opt-in, no test shot. The two options are not separated by this run.
for off in 1760 1860; do
  PLANNER=fast $py docs/recipes/2026-12-24c/vln_eval.py seek 100 $off $V/val_${off}_shipped.json val > $V/val_${off}_shipped.log &
  PLANNER=fast ROUTE_MEMORY=1 WALL_LINES=1 $py docs/recipes/2026-12-24c/vln_eval.py seek 100 $off $V/val_${off}_memlines.json val > $V/val_${off}_memlines.log &
done
wait
$py docs/recipes/2026-12-22/paired_logs.py <(cat $V/val_1760_shipped.log $V/val_1860_shipped.log) \
  <(cat $V/val_1760_memlines.log $V/val_1860_memlines.log)
# 08:02 UTC read: shipped 33.0 %, Col 17.0 (ends stop/timeout/contact 93/73/34); route_memory +
# wall_lines 32.0 %, Col 17.0 (94/72/34). ΔSR -1.0 [-5.0, +3.5], ΔCol +0.0 [-4.5, +4.5]; 9 up,
# 11 down; 114 of 200 episodes identical. NOT MET: both stay opt-in, no test shot. Unlike s1's
# (timeouts -30 %), the lines leave the VLN timeouts where they were (73 -> 72). The memlines
# arm ran ~45 % slower per episode (the explorer's wider map; the lines were then grown up to
# three times per update, since c54db91 once, same results on 1760..1761).

# 08:03 UTC, a diagnostic (nothing chosen on it) on the arm's first 20 episodes (now used):
# how often do the two options act?
$py docs/recipes/2026-12-24c/why_lines.py 20 1760 $V/why_lines_1760.json > $V/why_lines_1760.log
# 08:11 UTC read (ends identical to the arm's): the lines moved 3 of 1204 frontier picks (the
# explorer picks a frontier by its nearest known-free cell, and its routes run over seen cells:
# the lines have little to cut). route_memory: 980 steps followed an estimate's route, and on
# 239 of them (24 %) the copied map's waypoint was > 0.5 m from an empty map's.
# 08:13 UTC, one timeout traced (val 1764, used): the explorer re-picks the same frontier 0.9 m
# away on 493 of 507 calls while the robot stands at (13.4, 9.5) for ~35 s with the answer
# "head left ... turn left 30 degrees": the planner does not turn on the slots. A frontier ban
# (a frontier not approached over 80 steps is dropped) was tried on this one episode only: new
# frontiers were picked and the robot still stood; not kept, not run on a block. Over the 200
# shipped episodes, 17 of the 73 timeouts have >= 10 s stuck (8 >= 20 s): the standing stall
# is a quarter of the timeouts; the rest move without finding the target.
