#!/usr/bin/env bash
# 2026-12-15b: more instruction-contrastive pairs for the VLM and bridges (train split for data,
# val split for every choice, the test split once after it). One torch thread per process, two
# processes at a time on the two cores. Outputs in data/vln3/ (git-ignored).
set -euo pipefail
PY=.venv/bin/python
export OMP_NUM_THREADS=1
mkdir -p data/vln3
# 1. data: VLN train episodes 0..249 in the current world (8 576 samples; the PointNav file it also
#    writes is not used), the 3 200 contrast pairs of 2026-12-13 (specs 20000..) regenerated, and
#    3 200 new ones from specs 40000.. (≈ 500 s each)
.venv/bin/sparkd train data --episodes 250 --workers 1 --data-dir data/vln3/d
$PY -m sparkd.train.contrast --pairs 3200 --poses-per-spec 30 --out data/vln3/contrast.npz
$PY -m sparkd.train.contrast --pairs 3200 --poses-per-spec 30 --seed-offset 40000 --out data/vln3/contrast2.npz
C="data/vln3/contrast.npz data/vln3/contrast2.npz"
# 2. VLM: two fine-tuning runs of the shipped VLM (3000 steps x 16 each, run side by side)
$PY docs/recipes/2026-12-15b/train_vlm.py --init "" --steps 3000 --lr 5e-4 --head-w 5 --frac 0.8 --contrast $C --out data/vln3/vlm_a
$PY docs/recipes/2026-12-15b/train_vlm.py --init "" --steps 3000 --lr 1e-3 --head-w 5 --frac 0.7 --contrast $C --out data/vln3/vlm_b
# 3. val check of the shipped trio (150 val pairs, both objects in view)
$PY docs/recipes/2026-12-15b/vis_val.py "" "" data/vln3/vis_shipped.json 150
