#!/usr/bin/env bash
# Session of 2026-12-22 11:14 UTC: the room recogniser in sparkd (opt-in `reasoner.seek_room_net`),
# its check on a fresh val block, and a confusion-aware veto (val only). From the repository root
# with the project's venv (`make venv`). Two processes on the 2 cores: ~48 min per pair of arms.
set -euo pipefail
R=docs/recipes/2026-12-22e
D=docs/results/f3_val/2026-12-22e
P=.venv/bin/python
# the shipped recogniser = ../2026-12-22d's net B rounded to fp16 (sparkd/assets/room_net); the
# recipe arm below ran with those rounded weights stored as fp32 (bit-identical once loaded)
$P -c "
from safetensors.torch import load_file, save_file
s = load_file('docs/results/f3_val/2026-12-22d/room_net_h.safetensors')
save_file({k: v.half().float().contiguous() for k, v in s.items()}, '/tmp/room_net_h16.safetensors')"
cp docs/results/f3_val/2026-12-22d/room_net_h.safetensors.json /tmp/room_net_h16.safetensors.json
# fresh val 1240..1359: the shipped seek front-end and net B (the recipe's room_seek.py)
$P docs/recipes/2026-12-22c/vln_eval.py seek 120 1240 $D/vln_seek_1240.json > $D/vln_seek_1240.log &
$P docs/recipes/2026-12-22d/room_seek.py /tmp/room_net_h16.safetensors 120 1240 $D/vln_seek_roomnet_h16_1240.json > $D/vln_seek_roomnet_h16_1240.log
wait
# the port (`Seeker(room_net=RoomRecogniser.load())`) replays the recipe's episode lines
ROOM_NET=1 $P $R/vln_room.py 4 1240 $D/vln_room_port_1240.json > $D/vln_room_port_1240.log
$P docs/recipes/2026-12-22/paired_logs.py $D/vln_seek_1240.log $D/vln_seek_roomnet_h16_1240.log > $D/paired_roomnet_h16_1240.txt
# pooled with ../2026-12-22d's two blocks (360 paired)
V=docs/results/f3_val/2026-12-22d
cat docs/results/f3_val/2026-12-22c/vln_seek_1000.log $V/vln_seek_1120.log $V/vln_seek_1180.log $D/vln_seek_1240.log > /tmp/base360.log
cat $V/vln_seek_roomnet_h_1000.log $V/vln_seek_roomnet_h_1060.log $V/vln_seek_roomnet_h_1120.log $V/vln_seek_roomnet_h_1180.log $D/vln_seek_roomnet_h16_1240.log > /tmp/rn360.log
$P docs/recipes/2026-12-22/paired_logs.py /tmp/base360.log /tmp/rn360.log > $D/paired_roomnet_h_pooled360.txt
# the recogniser's confusion on held-out val frames (the recipe's calibration set), then a veto
# that counts the kinds read >= 0.1 of the time on the named kind's blocks as the named kind's
$P $R/room_confusion.py $D/room_net_confusion_val9600.npy > $D/room_confusion_val9600.log
$P $R/vln_room.py 120 1360 $D/vln_seek_1360.json > $D/vln_seek_1360.log &
CONFUSERS=0.1 ROOM_NET=1 $P $R/vln_room.py 120 1360 $D/vln_room_confusers_1360.json > $D/vln_room_confusers_1360.log
wait
$P docs/recipes/2026-12-22/paired_logs.py $D/vln_seek_1360.log $D/vln_room_confusers_1360.log > $D/paired_confusers_1360.txt
# a second fresh block for the confusion-aware veto (for evidence only: no default change this session)
$P $R/vln_room.py 120 1480 $D/vln_seek_1480.json > $D/vln_seek_1480.log &
CONFUSERS=0.1 ROOM_NET=1 $P $R/vln_room.py 120 1480 $D/vln_room_confusers_1480.json > $D/vln_room_confusers_1480.log
wait
$P docs/recipes/2026-12-22/paired_logs.py $D/vln_seek_1480.log $D/vln_room_confusers_1480.log > $D/paired_confusers_1480.txt
cat $D/vln_seek_1360.log $D/vln_seek_1480.log > /tmp/b240.log
cat $D/vln_room_confusers_1360.log $D/vln_room_confusers_1480.log > /tmp/c240.log
$P docs/recipes/2026-12-22/paired_logs.py /tmp/b240.log /tmp/c240.log > $D/paired_confusers_pooled240.txt
# the seek front-end's cost per frame, the recogniser's included
$P benchmarks/models.py --only seek --json $D/seek_benchmark.json
