#!/usr/bin/env bash
# Session of 2026-12-22 13:39 UTC: the standard suite's VLN half with the seek front-end.
# Run from the repository root with the venv active (`make venv`); 2 cores.
set -euo pipefail

# 1. The meanpool twin of bridge_label (train split only; ~1 min of data, ~1.5 min of teacher-
#    forced hidden states, 1000 steps ~2 min). Shipped as sparkd/assets/bridge_meanpool_label.
python docs/recipes/2026-12-22f/meanpool_label.py runs/mpl

# 2. The standard suite's VLN cells (4 methods x 2 modes x 100 paired test episodes, 800 runs)
#    with the seek front-end; ~97 min wall on 2 workers. Resumes if interrupted.
sparkd bench --suite standard --task vln --front-end seek --out docs/results/standard_seek
