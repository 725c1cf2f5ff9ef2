"""[ROOM_EXTENTS=1] + the options of ../2026-12-24g/vln_eval.py \
    python docs/recipes/2026-12-24h/vln_eval.py FRONT_END N OFFSET OUT [SPLIT]

../2026-12-24g/vln_eval.py (VLN `stream` in process, the shipped models), with one more `Seeker`
option from the environment:

* ROOM_EXTENTS=1: `Seeker(room_extents=RoomRecogniser.load())` (`reasoner.seek_room_extents` in
  the daemon): for an instruction naming a room, the own map is split into rooms read whole by
  the shipped room recogniser; an estimate in a room read as another kind is refuted and that
  room's frontiers cost 5 m more (`sparkd.models.room_extents`). Each episode's vetoes and the
  number of its rooms read as another kind at the end are printed.
"""

import os
import runpy
import sys
from pathlib import Path

import sparkd.models.seeker as seeker_mod
import sparkd.train.evaluate as evaluate_mod

v = os.environ.get("ROOM_EXTENTS")
if v not in (None, "0", "1"):
    raise SystemExit(f"ROOM_EXTENTS must be 0 or 1, got {v!r}")
if v == "1":
    from sparkd.models.room_net import RoomRecogniser

    _rec = RoomRecogniser.load()
    _base = seeker_mod.Seeker
    _made: list = []

    class Seeker(_base):  # type: ignore[misc, valid-type]
        def __init__(self, *a, **k):  # type: ignore[no-untyped-def]
            super().__init__(*a, **({"room_extents": _rec} | k))
            _made.append(self)

    seeker_mod.Seeker = Seeker  # type: ignore[misc]
    _run = evaluate_mod.run_vln

    def run_vln(*a, **k):  # type: ignore[no-untyped-def]
        out = _run(*a, **k)
        s = _made[-1] if _made else None
        x = s.extents if s is not None else None
        if x is None:
            print(f"  episode {a[0].seed}: no room named or known", flush=True)
        else:
            other = sum(x.reads_other(r) for r in range(1, len(x.views)))
            print(f"  episode {a[0].seed}: {s.extent_vetoes} extent vetoes, {other} of {len(x.views) - 1} rooms read as another kind, {x.splits} splits", flush=True)
        return out

    evaluate_mod.run_vln = run_vln  # type: ignore[assignment]
print(f"room extents: {v == '1'}", flush=True)
sys.argv[0] = str(Path(__file__).parent.parent / "2026-12-24g" / "vln_eval.py")
runpy.run_path(sys.argv[0], run_name="__main__")
