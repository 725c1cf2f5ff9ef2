"""[SELECT=critic|random] [CRITIC_MOTION=1|0] + the options of ../2026-12-24h/vln_eval.py \
    python docs/recipes/2026-12-25b/vln_eval.py FRONT_END N OFFSET OUT [SPLIT]

../2026-12-24h/vln_eval.py (VLN `stream` in process, the shipped models; PLANNER=fast for the
shipped planner), with two more `run_vln` options from the environment:

* SELECT=random: τ* a random candidate of the flow's 16 instead of the critic's pick (the
  critic's ablation, as `s1_random` for PointNav); default critic.
* CRITIC_MOTION=0: the critic gets no depth frame 0.5 s ago and no odometry, what `run_vln` gave
  it before 2026-12-25 (the logs of earlier sessions reproduce so); default 1, as the daemon's
  planner process gives it for every goal.
"""

import os
import runpy
import sys
from pathlib import Path

import sparkd.train.evaluate as evaluate_mod

select = os.environ.get("SELECT", "critic")
motion = os.environ.get("CRITIC_MOTION", "1")
if select not in ("critic", "random") or motion not in ("0", "1"):
    raise SystemExit(f"SELECT must be critic or random and CRITIC_MOTION 0 or 1; got {select!r}, {motion!r}")
_base = evaluate_mod.run_vln


def run_vln(*a, **k):  # type: ignore[no-untyped-def]
    return _base(*a, **({"select": select, "critic_motion": motion == "1"} | k))


evaluate_mod.run_vln = run_vln  # type: ignore[assignment]
print(f"select: {select}, critic motion: {motion == '1'}", flush=True)
sys.argv[0] = str(Path(__file__).parent.parent / "2026-12-24h" / "vln_eval.py")
runpy.run_path(sys.argv[0], run_name="__main__")
