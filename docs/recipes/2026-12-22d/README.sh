#!/usr/bin/env bash
# Session of 2026-12-22 08:26 UTC: a learned room recogniser for the seek front-end (val only).
# Run from the repository root with the project's venv (`make venv`). Two cores; times as measured.
set -euo pipefail
R=docs/recipes/2026-12-22d
D=docs/results/f3_val/2026-12-22d
P=.venv/bin/python
mkdir -p /tmp/rn "$D"
# frames with privileged per-block room labels, TRAIN split only (2 + 7 min)
$P $R/room_net.py gen train 400 60 0 /tmp/rn/train.npz
$P $R/room_net.py gen train 600 60 400 /tmp/rn/train2.npz
# held-out frames for calibration: VAL episodes 9600..9659's scenes (used before by diagnostics)
$P $R/room_net.py gen val 60 40 9600 /tmp/rn/val.npz
# net A: RGB-D, 24 000 frames, 4000 steps (16 min); net B: + height channel, 60 000 frames, 6000 steps (33 min)
$P $R/room_net.py train /tmp/rn/train.npz /tmp/rn/room_net.pt 4000
HEIGHT=1 $P $R/room_net.py train /tmp/rn/train.npz,/tmp/rn/train2.npz /tmp/rn/room_net_h.pt 6000
$P $R/room_net.py eval /tmp/rn/room_net.pt /tmp/rn/val.npz      # -> $D/room_net_eval_val9600.log
$P $R/room_net.py eval /tmp/rn/room_net_h.pt /tmp/rn/val.npz    # -> $D/room_net_h_eval_val9600.log
# closed loop, paired with the shipped seek front-end on the same val episodes
for o in 1000 1060; do $P $R/room_seek.py /tmp/rn/room_net.pt 60 $o $D/vln_seek_roomnet_$o.json > $D/vln_seek_roomnet_$o.log; done
for o in 1120 1180; do $P docs/recipes/2026-12-22c/vln_eval.py seek 60 $o $D/vln_seek_$o.json > $D/vln_seek_$o.log; done
for o in 1120 1180; do $P $R/room_seek.py /tmp/rn/room_net_h.pt 60 $o $D/vln_seek_roomnet_h_$o.json > $D/vln_seek_roomnet_h_$o.log; done
cat $D/vln_seek_roomnet_1000.log $D/vln_seek_roomnet_1060.log > /tmp/rn/a.log
$P docs/recipes/2026-12-22/paired_logs.py docs/results/f3_val/2026-12-22c/vln_seek_1000.log /tmp/rn/a.log
cat $D/vln_seek_1120.log $D/vln_seek_1180.log > /tmp/rn/base.log
cat $D/vln_seek_roomnet_h_1120.log $D/vln_seek_roomnet_h_1180.log > /tmp/rn/b.log
$P docs/recipes/2026-12-22/paired_logs.py /tmp/rn/base.log /tmp/rn/b.log
for o in 1000 1060; do $P $R/room_seek.py /tmp/rn/room_net_h.pt 60 $o $D/vln_seek_roomnet_h_$o.json > $D/vln_seek_roomnet_h_$o.log; done  # net B on net A's episodes
