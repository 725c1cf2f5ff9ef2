# Session of 2026-12-21 11:22 UTC: what the camera shows vs the labels' geometric "visible", a
# pixel-supervised target detector, and a VLM relabelled by pixels. VAL split only (fresh seeds
# 8500..8579 for closed loops; scenes of val episodes 9000..9059 and 9100..9129 for frames).
set -e
PY=.venv/bin/python
R=docs/results/f3_val
D=/tmp/p
mkdir -p $D data/pix
# 1. the seek_hint bound with the labels' geometric perception vs the camera's pixels (>= 6 px)
for m in px geo; do $PY docs/recipes/2026-12-21/pixel_seek.py $m 40 8500 $D/${m}_8500.json & done; wait
$PY docs/recipes/2026-12-21/pixel_seek.py px 40 8540 $D/px_8540.json &
$PY docs/recipes/2026-12-21/pixel_seek.py geo 40 8540 $D/geo_8540.json
wait
$PY docs/recipes/2026-12-21/pixel_seek.py px 40 8600 $D/px_8600.json
M=docs/recipes/2026-12-18g/merge.py
$PY $M $D/px_80.json $D/px_8500.json $D/px_8540.json
$PY $M $D/geo_80.json $D/geo_8500.json $D/geo_8540.json
$PY $M $D/px_120.json $D/px_8500.json $D/px_8540.json $D/px_8600.json
$PY docs/recipes/2026-12-21/sr_ci.py $D/px_120.json $D/px_80.json $D/geo_80.json $D/px_8600.json
$PY docs/recipes/2026-12-21/label_agreement.py $D/px_8500.json
$PY docs/recipes/2026-12-21/label_agreement.py $D/geo_8500.json
$PY docs/recipes/2026-12-21/label_agreement.py $D/px_8540.json
$PY docs/recipes/2026-12-21/label_agreement.py $D/px_8600.json
$PY docs/recipes/2026-12-18g/paired.py $D/geo_8500.json $D/px_8500.json
$PY docs/recipes/2026-12-18g/paired.py $D/geo_80.json $D/px_80.json
# 2. a detector supervised by pixels (random poses; train: scenes of 500 train episodes,
#    held out: scenes of val episodes 9000..9059), its per-frame FP rate, and the closed loop
$PY docs/recipes/2026-12-21/pixel_detector.py gen val 60 50 $D/held_val.npz 9000
$PY docs/recipes/2026-12-21/pixel_detector.py gen train 500 100 $D/train.npz 0
$PY docs/recipes/2026-12-21/pixel_detector.py train $D/train.npz $D/held_val.npz 3000 $D/det.pt
$PY docs/recipes/2026-12-21/det_threshold.py $D/det.pt $D/held_val.npz
for o in 8500 8540; do
  $PY docs/recipes/2026-12-21/pixel_seek_detect.py $D/det.pt 40 $o $D/sd98_$o.json val 2 0.98 &
done
wait
$PY $M $D/sd98_80.json $D/sd98_8500.json $D/sd98_8540.json
# the shipped stream on the same 80 episodes
for o in 8500 8540; do $PY docs/recipes/2026-12-18g/vln_reasoner_bound.py vlm 40 $o $D/vlm_$o.json & done
wait
$PY $M $D/vlm_80.json $D/vlm_8500.json $D/vlm_8540.json
P=docs/recipes/2026-12-18g/paired.py
$PY $P $D/vlm_80.json $D/sd98_80.json
$PY $P $D/px_80.json $D/sd98_80.json
# approach on a weak detection (0.5), stop on a sure one (0.98): rule fixed before, fresh seeds
$PY docs/recipes/2026-12-21/pixel_seek_detect.py $D/det.pt 40 8600 $D/sdh_8600.json val 2 0.5 0.98
$PY $P $D/px_8600.json $D/sdh_8600.json
$PY docs/recipes/2026-12-21/sr_ci.py $D/sd98_80.json $D/vlm_80.json $D/sdh_8600.json
# 3. the shipped VLM's 250 train episodes relabelled by pixels, a fine-tune, and both VLMs'
#    "visible" on 30 val episodes (the same rollouts labelled both ways)
$PY -c "
from sparkd.train.data import generate, DataSettings
generate('vln', 'train', 250, 'data/pix/vln_px.npz', workers=1, settings=DataSettings(seed=0, visibility='pixels'))
for v in ('pixels', 'geometric'):
    generate('vln', 'val', 30, f'data/pix/val_{v}.npz', seed_offset=9100, workers=1, settings=DataSettings(seed=0, visibility=v))
"
$PY docs/recipes/2026-12-21/vlm_pixels.py data/pix/vln_px.npz $D/vlm_px 1500 5e-4
$PY docs/recipes/2026-12-21/vlm_perception.py "" data/pix/val_pixels.npz 100000 data/pix/val_geometric.npz $D/perc_shipped.json
$PY docs/recipes/2026-12-21/vlm_perception.py $D/vlm_px data/pix/val_pixels.npz 100000 data/pix/val_geometric.npz $D/perc_px.json
$PY docs/recipes/2026-12-21/perception_paired.py $D/perc_shipped.json $D/perc_px.json
# 4. its bridge (the shipped recipe: own greedy answers, frozen shipped planner, from the shipped
#    bridge), and `stream` with both on the 80 fresh val episodes of 1-2
C=docs/results/candidates_2026-12-21
$PY docs/recipes/2026-12-21/bridge_px.py $C/vlm_px data/pix/vln_px.npz $D/bpx 700
for o in 8500 8540; do
  $PY docs/recipes/2026-12-18g/vln_reasoner_bound.py vlm 40 $o $D/vpx_$o.json $D/bpx/bridge $C/vlm_px &
done
wait
$PY $M $D/vpx_80.json $D/vpx_8500.json $D/vpx_8540.json
$PY $P $D/vlm_80.json $D/vpx_80.json
