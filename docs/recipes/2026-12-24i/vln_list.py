"""EPISODES=FILE [EXTENTS_HOLD=1] [options of ../2026-12-24h/vln_eval.py] \
    python docs/recipes/2026-12-24i/vln_list.py FRONT_END OUT [SPLIT]

../2026-12-24h/vln_eval.py (VLN `stream` in process, the shipped models, ROOM_EXTENTS and the
older options from the environment) over a list of episode indices (FILE, one per line) in one
process, instead of N consecutive ones: the models load once. Each printed `episode_line` and
each key of OUT's rows is the episode's own index, as with N=1 runs at OFFSET=index.

EXTENTS_HOLD=1 (with ROOM_EXTENTS=1; added after 00:55 UTC, the variant of that declaration):
`Seeker(extents_hold=True)` (`reasoner.seek_extents_hold`): the extents hold an estimate instead
of refuting it, release it when its room reads as the named kind, and veto nothing more once the
search runs out while a place is held. Each episode's releases and whether the hold was lifted
are printed.
"""

import json
import os
import runpy
import sys
from pathlib import Path

import sparkd.sim.episodes as episodes_mod
import sparkd.train.evaluate as evaluate_mod

if not os.environ.get("EPISODES"):
    raise SystemExit("EPISODES must name a file of episode indices, one per line")
index = [int(x) for x in Path(os.environ["EPISODES"]).read_text().split()]
if not index or len(set(index)) != len(index):
    raise SystemExit(f"{os.environ['EPISODES']}: no indices, or one listed twice")
if len(sys.argv) not in (3, 4):
    raise SystemExit(__doc__)
front_end, out = sys.argv[1], sys.argv[2]
split = sys.argv[3] if len(sys.argv) > 3 else "val"
_make = episodes_mod.make_episodes


def make_episodes(task, split, n, seed_offset=0, settings=None):  # type: ignore[no-untyped-def]
    if (n, seed_offset) != (len(index), 0):
        raise AssertionError("vln_list.py expects the loop over its own list")
    return [_make(task, split, 1, seed_offset=e, settings=settings)[0] for e in index]


hold = os.environ.get("EXTENTS_HOLD")
if hold not in (None, "0", "1") or (hold == "1" and os.environ.get("ROOM_EXTENTS") != "1"):
    raise SystemExit(f"EXTENTS_HOLD must be 0 or 1, and 1 needs ROOM_EXTENTS=1; got {hold!r}")
if hold == "1":
    import sparkd.models.seeker as seeker_mod

    _base = seeker_mod.Seeker
    _made: list = []

    class Seeker(_base):  # type: ignore[misc, valid-type]
        def __init__(self, *a, **k):  # type: ignore[no-untyped-def]
            super().__init__(*a, **({"extents_hold": True} | k))
            _made.append(self)

    seeker_mod.Seeker = Seeker  # type: ignore[misc]
    _run = evaluate_mod.run_vln

    def run_vln(*a, **k):  # type: ignore[no-untyped-def]
        out = _run(*a, **k)
        s = _made[-1] if _made else None
        if s is not None and s.extents is not None:
            print(f"  episode {a[0].seed}: {s.extent_releases} released, {len(s.held)} still held, lifted {s.extents_lifted}", flush=True)
        return out

    evaluate_mod.run_vln = run_vln  # type: ignore[assignment]
print(f"extents hold: {hold == '1'}", flush=True)
_line = evaluate_mod.episode_line
episodes_mod.make_episodes = make_episodes  # type: ignore[assignment]
evaluate_mod.episode_line = lambda i, r: _line(index[i], r)  # type: ignore[assignment]
sys.argv = [str(Path(__file__).parent.parent / "2026-12-24h" / "vln_eval.py"), front_end, str(len(index)), "0", out, split]
try:
    runpy.run_path(sys.argv[0], run_name="__main__")
finally:
    p = Path(out)
    if p.exists():  # the rows were keyed by position in the list: key them by episode index
        d = json.loads(p.read_text())
        d["rows"] = {str(index[int(k)]): v for k, v in d["rows"].items()}
        d["episodes"] = index
        p.write_text(json.dumps(d))
