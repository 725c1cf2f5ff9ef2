"""python docs/recipes/2026-12-24i/acting_episodes.py SPLIT LO HI OUT

The VLN episode indices LO..HI-1 of SPLIT whose instruction names a room in `READ_KINDS`: the
only episodes where `Seeker(room_extents=)` changes anything (elsewhere `Seeker` builds no
`RoomExtents`, and on val 2280..2519 all 131 such lines were identical in both arms). Written
one per line to OUT; on val 2280..2519 it lists the 109 episodes of the 2026-12-24h block.
"""

import sys
from pathlib import Path

from sparkd.models.room_extents import READ_KINDS
from sparkd.sim.episodes import make_episodes
from sparkd.sim.instructions import target_room

split, lo, hi, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), Path(sys.argv[4])
specs = make_episodes("vln", split, hi - lo, seed_offset=lo)
acting = [lo + i for i, s in enumerate(specs) if target_room(s.instruction) in READ_KINDS]
out.write_text("".join(f"{e}\n" for e in acting))
print(f"{len(acting)} of {hi - lo} episodes of {split} {lo}..{hi - 1} name a room in READ_KINDS")
