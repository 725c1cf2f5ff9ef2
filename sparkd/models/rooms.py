"""What a room of a kind can hold: object names per room kind and colours per name, counted on
the train split's scenes (the seek front-end's prior for an instruction's room phrase).

A front-end told "the green plant in the dining area" may refuse a plant whose surroundings show
an object no dining area of the train scenes ever held (a bed, a couch, a fridge ...): the
`RoomPrior` says which names those are (`excluded`) and in which colours to look for them
(`colors`). Counted by `RoomPrior.count` (`sparkd train rooms`), shipped as
`sparkd/assets/room_prior.json`; the counts, not the scene generator's tables, are the prior.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sparkd.models.checkpoint import ASSETS

ASSET = "room_prior.json"
ALLOWED_SPLITS = ("train",)
STRUCTURE = frozenset({"door", "window", "pillar"})  # parts of the building, not furniture


def train_scenes(episodes: int, progress: Callable[[int], None] | None = None) -> Iterator[Any]:
    """The distinct scenes of the first `episodes` VLN episodes of the train split, each once
    (`progress(1)` per episode): what the priors here and in `sparkd.models.extent` count."""
    from sparkd.sim.config import SimSettings
    from sparkd.sim.episodes import make_episodes
    from sparkd.sim.scenes import make_scene

    sim = SimSettings()
    seen: set[tuple[str, int]] = set()
    for spec in make_episodes("vln", "train", episodes):
        key = (spec.scene_kind, spec.scene_seed)
        if key not in seen:
            seen.add(key)
            yield make_scene(spec.scene_kind, spec.scene_seed, sim)
        if progress is not None:
            progress(1)


@dataclass(frozen=True)
class RoomPrior:
    rooms: dict[str, frozenset[str]]  # room kind -> object names seen in one
    names: dict[str, tuple[str, ...]]  # object name -> its colours seen
    scenes: int  # how many scenes were counted

    @classmethod
    def count(
        cls,
        split: str = "train",
        episodes: int = 600,
        progress: Callable[[int], None] | None = None,
    ) -> RoomPrior:
        """Count the distinct scenes of the first `episodes` VLN episodes of `split` (train
        only)."""
        if split not in ALLOWED_SPLITS:
            raise ValueError(f"the room prior is counted on {ALLOWED_SPLITS} only, not {split!r}")
        objects: list[tuple[str, str, str]] = []  # (room, name, colour)
        n = 0
        for scene in train_scenes(episodes, progress):  # one at a time: scenes are large
            n += 1
            objects += [(o.room, o.name, o.color) for o in scene.objects]
        return cls.from_objects(objects, n)

    @classmethod
    def from_objects(cls, objects: Iterable[tuple[str, str, str]], scenes: int) -> RoomPrior:
        rooms: dict[str, set[str]] = {}
        names: dict[str, set[str]] = {}
        for room, name, color in objects:
            if name in STRUCTURE:
                continue
            rooms.setdefault(room, set()).add(name)
            names.setdefault(name, set()).add(color)
        return cls(
            {r: frozenset(v) for r, v in sorted(rooms.items())},
            {n: tuple(sorted(v)) for n, v in sorted(names.items())},
            scenes,
        )

    def excluded(self, room: str) -> tuple[str, ...]:
        """The names no room of kind `room` held (sorted); () for a room kind never seen."""
        if room not in self.rooms:
            return ()
        return tuple(sorted(set(self.names) - self.rooms[room]))

    def colors(self, name: str) -> tuple[str, ...]:
        return self.names.get(name, ())

    def to_json(self) -> dict[str, object]:
        return {
            "scenes": self.scenes,
            "rooms": {r: sorted(v) for r, v in self.rooms.items()},
            "names": {n: list(v) for n, v in self.names.items()},
        }

    def save(self, path: str | Path) -> Path:
        p = Path(path)
        p.write_text(json.dumps(self.to_json(), indent=1, sort_keys=True) + "\n")
        return p

    @classmethod
    def load(cls, path: str | Path | None = None) -> RoomPrior:
        p = Path(path) if path is not None else ASSETS / ASSET
        try:
            d = json.loads(p.read_text())
            return cls(
                {str(r): frozenset(map(str, v)) for r, v in d["rooms"].items()},
                {str(n): tuple(map(str, v)) for n, v in d["names"].items()},
                int(d["scenes"]),
            )
        except (OSError, ValueError, KeyError, TypeError) as e:
            raise ValueError(f"cannot read the room prior {p}: {e}") from e


__all__ = ["RoomPrior"]
