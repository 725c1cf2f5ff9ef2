# Session of 2026-12-21 13:59 UTC: evidence over frames on the robot's own map, a block (where in
# the frame) head for the pixel detector, and detector hard negatives. VAL split only: closed loops
# on 8500..8579 (the 2026-12-21 episodes, to pair with its bound and detector runs) and fresh
# 8700..8779 / 8780..8859; frames from the scenes of train episodes 0..799 and val 9000..9059.
set -e
PY=.venv/bin/python
R=docs/results/f3_val
D=/tmp/md
M=docs/recipes/2026-12-18g/merge.py
mkdir -p $D
# 1. evidence over frames with the committed column-bin detector (stop rules "estimate", "near")
for o in 8500 8540; do $PY docs/recipes/2026-12-21b/evidence_seek.py 40 $o $D/ev_$o.json & done; wait
$PY docs/recipes/2026-12-21b/evidence_seek.py 40 8500 $D/near_8500.json val near
# 2. the block head: the same generator with the pixel masks kept, fine-tuned from the committed
#    detector; then the closed loop on the same 80 and on 80 fresh episodes
$PY docs/recipes/2026-12-21/pixel_detector.py gen train 500 100 $D/train.npz 0
$PY docs/recipes/2026-12-21/pixel_detector.py gen val 60 50 $D/held_val.npz 9000
$PY docs/recipes/2026-12-21b/mask_detector.py $D/train.npz $D/held_val.npz 1500 $D/mask_det.pt
for o in 8500 8540; do $PY docs/recipes/2026-12-21b/mask_seek.py $D/mask_det.pt 40 $o $D/ms_$o.json & done; wait
for o in 8700 8740; do $PY docs/recipes/2026-12-21b/mask_seek.py $D/mask_det.pt 40 $o $D/ms_$o.json & done; wait
$PY $M $D/ms_80.json $D/ms_8500.json $D/ms_8540.json
$PY $M $D/ms_fresh.json $D/ms_8700.json $D/ms_8740.json
# 3. hard negatives (a shown object's colour or name, not shown): fine-tuned on + 30 000 poses
$PY docs/recipes/2026-12-21/pixel_detector.py gen train 300 100 $D/train_hard.npz 500 hard
$PY docs/recipes/2026-12-21/pixel_detector.py gen val 60 50 $D/held_hard.npz 9000 hard
$PY docs/recipes/2026-12-21b/mask_detector.py $D/train.npz,$D/train_hard.npz $D/held_hard.npz 1000 $D/mask_det_hard.pt $D/mask_det.pt
$PY docs/recipes/2026-12-21b/fp_check.py $D/held_val.npz,$D/held_hard.npz $D/mask_det.pt $D/mask_det_hard.pt
for o in 8700 8740; do $PY docs/recipes/2026-12-21b/mask_seek.py $D/mask_det_hard.pt 40 $o $D/msh_$o.json & done; wait
$PY docs/recipes/2026-12-21b/paired.py $D/ms_8700.json,$D/ms_8740.json $D/msh_8700.json,$D/msh_8740.json
# what the frames at wrong stops show (item 3 of docs/models.md's 2026-12-21 13:59 section)
$PY docs/recipes/2026-12-21b/stop_frames.py $D/mask_det.pt 8702 8710 8713 8740 8700 8718 8526
# 4. DAgger for the detector: frames the closed loop itself visits on 50 train episodes
#    (driven by the block detector), labelled by pixels, with one near-miss query per frame
for o in 0 25; do $PY docs/recipes/2026-12-21b/onpolicy_frames.py $D/mask_det.pt 25 $o $D/op_$o.npz & done; wait
$PY docs/recipes/2026-12-21b/fp_check.py $D/op_0.npz,$D/op_25.npz $D/mask_det.pt
O=$D/op_0.npz,$D/op_25.npz
THREADS=2 $PY docs/recipes/2026-12-21b/mask_detector.py $D/train.npz,$O,$O,$O,$O,$O $D/held_val.npz 800 $D/mask_det_op.pt $D/mask_det.pt
for o in 8700 8740; do $PY docs/recipes/2026-12-21b/mask_seek.py $D/mask_det_op.pt 40 $o $D/mso_$o.json & done; wait
$PY docs/recipes/2026-12-21b/paired.py $D/ms_8700.json,$D/ms_8740.json $D/mso_8700.json,$D/mso_8740.json
