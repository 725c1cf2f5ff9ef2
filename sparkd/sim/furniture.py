"""Furniture catalogue and placement inside one room of a layout.

Every object is a named, coloured box with a height (and a floor clearance for wall-mounted
things such as a tv or a window). Placement is rejection sampling: against a wall or in the open,
never inside a door's keep-out zone, and with a free margin around it wide enough for the robot,
so rooms stay traversable.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from sparkd.sim.layouts import Layout, Room

PALETTE: dict[str, tuple[int, int, int]] = {
    "red": (200, 40, 40),
    "green": (40, 160, 60),
    "blue": (40, 80, 210),
    "yellow": (230, 205, 40),
    "orange": (240, 130, 30),
    "purple": (130, 60, 170),
    "brown": (120, 80, 40),
    "black": (35, 35, 40),
    "pink": (240, 120, 175),
    "teal": (30, 150, 150),
    "white": (245, 245, 240),
}

# name -> (width range, depth range, height, floor clearance, placement, colours)
CATALOGUE: dict[
    str, tuple[tuple[float, float], tuple[float, float], float, float, str, tuple[str, ...]]
] = {
    "desk": ((1.2, 1.6), (0.6, 0.8), 0.75, 0.0, "wall", ("brown", "white", "black", "teal")),
    "couch": (
        (1.8, 2.4),
        (0.8, 1.0),
        0.85,
        0.0,
        "wall",
        ("green", "blue", "red", "purple", "orange"),
    ),
    "bed": ((1.4, 1.8), (2.0, 2.1), 0.6, 0.0, "wall", ("blue", "white", "pink", "purple")),
    "table": ((1.0, 1.6), (0.8, 1.0), 0.75, 0.0, "open", ("brown", "white", "black", "yellow")),
    "chair": (
        (0.45, 0.5),
        (0.45, 0.5),
        0.9,
        0.0,
        "open",
        ("red", "black", "orange", "blue", "green"),
    ),
    "shelf": ((0.9, 1.4), (0.35, 0.45), 1.8, 0.0, "wall", ("brown", "white", "yellow")),
    "plant": ((0.45, 0.6), (0.45, 0.6), 1.3, 0.0, "corner", ("green",)),
    "tv": ((1.0, 1.4), (0.08, 0.1), 0.7, 0.9, "wall", ("black",)),
    "cabinet": ((0.8, 1.2), (0.45, 0.6), 1.1, 0.0, "wall", ("white", "brown", "teal", "orange")),
    "counter": ((1.6, 2.4), (0.6, 0.7), 0.9, 0.0, "wall", ("white", "black", "teal")),
    "fridge": ((0.7, 0.8), (0.7, 0.75), 1.8, 0.0, "wall", ("white", "black")),
    "bench": ((1.2, 1.6), (0.4, 0.5), 0.45, 0.0, "wall", ("brown", "orange", "red")),
    "whiteboard": ((1.4, 2.0), (0.05, 0.06), 1.1, 0.8, "wall", ("white",)),
}

ROOM_OBJECTS: dict[str, tuple[tuple[str, int, int], ...]] = {
    "bedroom": (("bed", 1, 1), ("cabinet", 1, 1), ("plant", 0, 1), ("desk", 0, 1), ("shelf", 0, 1)),
    "lounge": (("couch", 1, 1), ("tv", 1, 1), ("table", 1, 1), ("plant", 1, 1), ("shelf", 0, 1)),
    "hallway": (("plant", 1, 1), ("bench", 0, 1), ("shelf", 0, 1)),
    "kitchen": (
        ("counter", 1, 1),
        ("fridge", 1, 1),
        ("table", 1, 1),
        ("chair", 1, 2),
        ("plant", 0, 1),
    ),
    "office area": (("desk", 2, 3), ("shelf", 1, 1), ("plant", 1, 1), ("cabinet", 0, 1)),
    "meeting room": (("table", 1, 1), ("chair", 2, 3), ("whiteboard", 1, 1), ("plant", 0, 1)),
    "storage room": (("shelf", 2, 3), ("cabinet", 1, 1)),
    "lobby": (("desk", 1, 1), ("couch", 1, 1), ("plant", 2, 2), ("table", 0, 1)),
    "dining area": (("table", 1, 2), ("chair", 2, 3), ("cabinet", 0, 1), ("plant", 0, 1)),
    "reading corner": (("shelf", 1, 2), ("couch", 1, 1), ("plant", 1, 1)),
    "classroom": (("desk", 2, 3), ("whiteboard", 1, 1), ("shelf", 0, 1)),
    "lab": (("table", 1, 2), ("cabinet", 1, 2), ("fridge", 0, 1)),
}

CLEARANCE = 0.65  # free margin around an object (robot diameter plus slack)
DOOR_KEEPOUT = 1.1  # no furniture this far in front of / behind a door gap


def _overlaps(
    a: tuple[float, float, float, float], b: tuple[float, float, float, float], m: float
) -> bool:
    return a[0] - m < b[2] and b[0] - m < a[2] and a[1] - m < b[3] and b[1] - m < a[3]


def _door_zones(lay: Layout) -> list[tuple[float, float, float, float]]:
    z = []
    for d in lay.doors:
        if d.axis == "x":
            z.append((d.lo - 0.3, d.at - DOOR_KEEPOUT, d.hi + 0.3, d.at + DOOR_KEEPOUT))
        else:
            z.append((d.at - DOOR_KEEPOUT, d.lo - 0.3, d.at + DOOR_KEEPOUT, d.hi + 0.3))
    return z


def _candidate(
    rng: np.random.Generator, room: Room, w: float, d: float, placement: str
) -> tuple[float, float, float, float]:
    m = 0.1  # half a wall plus a gap
    x0, y0, x1, y1 = room.xmin + m, room.ymin + m, room.xmax - m, room.ymax - m
    if placement == "open":
        lo_x, hi_x = x0 + 1.0, x1 - 1.0 - w
        lo_y, hi_y = y0 + 1.0, y1 - 1.0 - d
        if hi_x <= lo_x or hi_y <= lo_y:
            lo_x, hi_x, lo_y, hi_y = x0, x1 - w, y0, y1 - d
        ax, ay = rng.uniform(lo_x, max(lo_x, hi_x)), rng.uniform(lo_y, max(lo_y, hi_y))
        return (ax, ay, ax + w, ay + d)
    side = int(rng.integers(4))
    if side in (1, 3):  # against a vertical wall: the object's depth runs along x
        w, d = d, w
    if placement == "corner":
        ax = x0 if rng.random() < 0.5 else x1 - w
        ay = y0 if rng.random() < 0.5 else y1 - d
        return (ax, ay, ax + w, ay + d)
    if side == 0:
        ax = rng.uniform(x0, max(x0, x1 - w))
        return (ax, y0, ax + w, y0 + d)
    if side == 2:
        ax = rng.uniform(x0, max(x0, x1 - w))
        return (ax, y1 - d, ax + w, y1)
    ay = rng.uniform(y0, max(y0, y1 - d))
    return (x0, ay, x0 + w, ay + d) if side == 1 else (x1 - w, ay, x1, ay + d)


def place_room_objects(
    lay: Layout,
    room: Room,
    wanted: tuple[tuple[str, int, int], ...],
    rng: np.random.Generator,
    used_colors: dict[str, set[str]],
) -> None:
    """Append the room's furniture to `lay` (boxes and named objects); gives up on crowded rooms."""
    from sparkd.sim.layouts import Box, LayoutObject

    zones = _door_zones(lay)
    taken = [
        (b.xmin, b.ymin, b.xmax, b.ymax)
        for b in lay.boxes
        if b.obj >= 0
        and _overlaps(
            (b.xmin, b.ymin, b.xmax, b.ymax), (room.xmin, room.ymin, room.xmax, room.ymax), 0.0
        )
    ]
    for name, n0, n1 in wanted:
        (w0, w1), (d0, d1), height, zmin, placement, colors = CATALOGUE[name]
        for _ in range(int(rng.integers(n0, n1 + 1))):
            w, d = float(rng.uniform(w0, w1)), float(rng.uniform(d0, d1))
            for _try in range(25):
                r = _candidate(rng, room, w, d, placement)
                thin = zmin > 0.0  # wall-mounted: may sit above furniture, never blocks doors
                if not thin and any(_overlaps(r, z, 0.0) for z in zones):
                    continue
                if any(_overlaps(r, t, 0.05 if thin else CLEARANCE) for t in taken):
                    continue
                break
            else:
                continue
            free = [c for c in colors if c not in used_colors.get(name, set())]
            color = str(rng.choice(free)) if free else str(rng.choice(colors))
            used_colors.setdefault(name, set()).add(color)
            k = len(lay.objects)
            cx, cy = 0.5 * (r[0] + r[2]), 0.5 * (r[1] + r[3])
            lay.objects.append(
                LayoutObject(name, color, room.label, (cx, cy), (r[2] - r[0], r[3] - r[1]), height)
            )
            lay.boxes.append(Box(*r, zmin, zmin + height, PALETTE[color], k, blocking=not thin))
            taken.append(r)
