"""EPISODES=FILE PLANNER=fast [options of ../2026-12-24i/vln_list.py] \
    python docs/recipes/2026-12-25/budget_diag.py FRONT_END OUT.json [SPLIT]

A diagnostic (no choice attached): would the VLN timeouts succeed with more time? Each episode
of FILE runs as ../2026-12-24i/vln_list.py runs it, but with twice its time budget
(`spec.max_steps` × 2). From the one run, its outcome under budgets × 1, 1.25, 1.5 and 2 is read
off the trace: an episode that ended by a budget's step ended the same way; one still running
then is a timeout there, a success iff the geodesic from the robot's place at that step is within
the success radius (the world's own rule). Nothing in the world depends on the budget before it
runs out, so the × 1 outcome must equal the shipped arm's logged outcome: the check of this
reading (pass the shipped log as LOG=FILE to have it compared line by line).

OUT.json: per episode, {"budget": original steps, "end_step", "end_reason", and per multiplier
[success, collision, end_reason, geodesic to the goal m]}; a summary table is printed.
"""

import dataclasses
import json
import os
import re
import runpy
import sys
from pathlib import Path

import sparkd.sim.episodes as episodes_mod
import sparkd.train.evaluate as evaluate_mod

MULTS = (1.0, 1.25, 1.5, 2.0)
if len(sys.argv) not in (3, 4):
    raise SystemExit(__doc__)
out = Path(sys.argv[2])
_make = episodes_mod.make_episodes
budget: dict[str, int] = {}  # episode_id -> its own max_steps
index_of: dict[str, int] = {}  # episode_id -> its episode index (the logs' first column)


def make_episodes(task, split, n, seed_offset=0, settings=None):  # type: ignore[no-untyped-def]
    specs = _make(task, split, n, seed_offset=seed_offset, settings=settings)
    for i, s in enumerate(specs):
        budget[str(s.episode_id)] = int(s.max_steps)
        index_of[str(s.episode_id)] = seed_offset + i
    return [dataclasses.replace(s, max_steps=2 * int(s.max_steps)) for s in specs]


episodes_mod.make_episodes = make_episodes  # type: ignore[assignment]
_result = evaluate_mod._result
rows: dict[str, dict] = {}


def result(world):  # type: ignore[no-untyped-def]
    r = _result(world)
    tr = world.trace()
    eid = str(world.spec.episode_id)
    n0 = budget[eid]
    end_step = len(tr.robot_xy) - 1  # one recorded pose per step after the start's
    row = {"budget": n0, "end_step": end_step, "end_reason": tr.end_reason, "index": index_of[eid]}
    for m in MULTS:
        k = round(m * n0)
        if end_step <= k:
            row[str(m)] = [bool(r.success), bool(r.collision), tr.end_reason, round(r.geodesic_end, 2)]
        else:
            geo = float(world.geodesic_from(tr.robot_xy[k]))
            row[str(m)] = [geo <= tr.success_radius, False, "timeout", round(geo, 2)]
    rows[eid] = row
    return r


evaluate_mod._result = result  # type: ignore[assignment]
sys.argv = [str(Path(__file__).parent.parent / "2026-12-24i" / "vln_list.py"), *sys.argv[1:]]
try:
    runpy.run_path(sys.argv[0], run_name="__main__")
finally:
    out.write_text(json.dumps(rows))
    print(f"{len(rows)} episodes")
    for m in MULTS:
        sr = sum(r[str(m)][0] for r in rows.values())
        to = sum(r[str(m)][2] == "timeout" and not r[str(m)][0] for r in rows.values())
        print(f"budget x{m}: SR {100 * sr / max(len(rows), 1):.1f} % ({sr}), failed timeouts {to}")
    log = os.environ.get("LOG")
    if log:  # the x1 reading against the shipped arm's lines "SEED S C NE END ..."
        want = {}
        for line in Path(log).read_text().splitlines():
            if m_ := re.match(r"^(\d+) (\d) (\d) ([\d.]+) (\w+)", line):
                want[int(m_[1])] = (bool(int(m_[2])), bool(int(m_[3])), m_[5], float(m_[4]))
        got = {r["index"]: tuple(r["1.0"]) for r in rows.values()}
        same = [s for s in got if s in want and got[s] == want[s]]
        diff = [s for s in got if s in want and got[s] != want[s]]
        print(f"x1 against {log}: {len(same)} equal, {len(diff)} differ {diff[:10]}")
