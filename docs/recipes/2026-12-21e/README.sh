#!/usr/bin/env bash
# Session of 2026-12-21 21:34 UTC (docs/models.md): what the seek front-end's failures are, the
# stated direction as a constraint on the target evidence (shipped, default), a room check (not
# enabled), a height-channel detector and a faster slot pace (neither kept). Val only.
set -euo pipefail
cd "$(dirname "$0")/../../.."
PY=.venv/bin/python
R=docs/results/f3_val
D=docs/recipes/2026-12-21e

# 1. What the shipped seek front-end (commit a800dd1) stops at, 80 val episodes 9290..9369.
$PY $D/stop_diag.py 40 9290 /tmp/diag_a.json & $PY $D/stop_diag.py 40 9330 /tmp/diag_b.json; wait

# 2. The stated direction (this commit) against a800dd1, fresh val 9370..9449 and 9450..9529:
#    git worktree add /tmp/base a800dd1; there: PYTHONPATH=/tmp/base $PY docs/recipes/2026-12-21d/vln_eval.py seek 80 9370 ...
$PY $D/vln_eval.py seek 80 9370 $R/seek_direction_9370_2026-12-21e.json
$PY $D/vln_eval.py seek 80 9450 $R/seek_direction_9450_2026-12-21e.json
$PY $D/paired.py $R/seek_shipped_9370_2026-12-21e.json $R/seek_direction_9370_2026-12-21e.json

# 3. The planner's slot pace 1.3 (paired with step 2)
SLOT_PACE=1.3 $PY $D/vln_eval.py seek 80 9370 $R/seek_direction_pace13_9370_2026-12-21e.json
SLOT_PACE=1.3 $PY $D/vln_eval.py seek 80 9450 $R/seek_direction_pace13_9450_2026-12-21e.json
$PY $D/vln_eval.py seek 80 9530 $R/seek_direction_9530_2026-12-21e.json
SLOT_PACE=1.3 $PY $D/vln_eval.py seek 80 9530 $R/seek_direction_pace13_9530_2026-12-21e.json

# 4. The room check's vetoes (the script turns Seeker(room_check=True) on; 19 episodes were run)
$PY $D/room_veto_diag.py 40 9290 $R/room_veto_diag_9290_2026-12-21e.json

# 5. The height-channel detector: near-miss train frames, fine-tune, name confusions, closed loop
$PY -c "from sparkd.train.detector import *; save_detector_data('/tmp/train_hard50k.npz', gen_detector_data('train', 500, 100, seed=23, hard=0.4))"
$PY -c "from sparkd.train.detector import *; save_detector_data('/tmp/val_hard.npz', gen_detector_data('val', 60, 50, seed_offset=9600, hard=0.5))"
$PY $D/height_detector.py /tmp/train_hard50k.npz /tmp/val_hard.npz 2500 /tmp/det_h
$PY $D/confusion.py 60 9600 $R/detector_confusion_shipped_2026-12-21e.json
$PY $D/confusion.py 60 9600 $R/detector_confusion_height_2026-12-21e.json /tmp/det_h
DETECTOR=/tmp/det_h $PY $D/vln_eval.py seek 80 9450 $R/seek_direction_heightdet_9450_2026-12-21e.json
