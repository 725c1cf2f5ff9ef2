# The fast planner (`planner.variant: fast`, sparkd/assets/planner_fast): a width-64 vector
# field distilled from the shipped planner. Train split only; all choices on val.
set -e
PY=.venv/bin/python
mkdir -p data/distill
# 1. data (train split): expert + DART noise, and the teacher's own rollouts (DAgger-style)
$PY - <<'PYEOF'
from sparkd.train.data import DataSettings, generate
generate("pointnav", "train", 250, "data/distill/pn_expert.npz", workers=1, settings=DataSettings(seed=7))
generate("vln", "train", 250, "data/distill/vln_expert.npz", workers=1, settings=DataSettings(seed=7))
generate("pointnav", "train", 100, "data/distill/pn_onpolicy.npz", seed_offset=5300, workers=1,
         settings=DataSettings(policy="", beta=0.2, seed=7))
PYEOF
# 2. distil 3000 steps (held-out agreement -> data/distill/w64/agreement.json), then resume to 6000
$PY docs/recipes/2026-12-18f/distill.py data/distill/w64 --width 64 --steps 3000
cp -r data/distill/w64/planner data/distill/w64_3k/
$PY docs/recipes/2026-12-18f/distill.py data/distill/w64 --width 64 --steps 6000 --resume
# 3. val, closed loop: s1 PointNav, 120 paired episodes (val seeds 106400..106519)
.venv/bin/sparkd bench --task pointnav --methods s1 --split val --seed-offset 6400 --episodes 120 \
  --workers 1 --out runs/val_teacher_pn --no-figures
SPARKD_PLANNER__CHECKPOINT=data/distill/w64/planner .venv/bin/sparkd bench --task pointnav \
  --methods s1 --split val --seed-offset 6400 --episodes 120 --workers 1 --out runs/val_w64_pn --no-figures
# 4. val, instruction sensitivity with both objects in view, paired (100 pairs from val 7000..)
$PY docs/recipes/2026-12-18f/vis_val_fast.py runs/vis_w64.json 100 7000 data/distill/w64/planner
# 5. speed, the two planners in alternating blocks
$PY benchmarks/models.py --repeats 100 --json runs/models_fast.json
