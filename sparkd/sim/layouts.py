"""Seeded procedural floor plans built from axis-aligned boxes.

A `Layout` is pure geometry and semantics: wall and furniture boxes (with heights, colours and
the object they belong to), rooms (labelled rectangles) and door gaps. `sparkd.sim.scenes` turns a
layout into grids. Rooms come from a binary space partition whose walls get door gaps (>= 1.0 m)
so every room is reachable; furniture is placed against walls or in the open with clearance for
the robot, and kept out of door zones.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

from sparkd.sim.furniture import PALETTE, ROOM_OBJECTS, place_room_objects

WALL_RGB: tuple[int, int, int] = (200, 200, 196)
OUTER_WALL = 0.15
INNER_WALL = 0.1


@dataclass(frozen=True)
class Box:
    """A solid axis-aligned box. `obj` indexes `Layout.objects` (-1 = wall / structure)."""

    xmin: float
    ymin: float
    xmax: float
    ymax: float
    zmin: float
    zmax: float
    rgb: tuple[int, int, int]
    obj: int = -1
    blocking: bool = True


@dataclass(frozen=True)
class Room:
    label: str
    xmin: float
    ymin: float
    xmax: float
    ymax: float

    def contains(self, x: float, y: float) -> bool:
        return self.xmin <= x <= self.xmax and self.ymin <= y <= self.ymax


@dataclass(frozen=True)
class Door:
    """A gap in a wall: `axis` 'x' for a wall running along x (at y = `at`), 'y' otherwise."""

    axis: str
    at: float
    lo: float
    hi: float

    @property
    def center(self) -> tuple[float, float]:
        mid = 0.5 * (self.lo + self.hi)
        return (mid, self.at) if self.axis == "x" else (self.at, mid)


@dataclass(frozen=True)
class LayoutObject:
    name: str
    color: str
    room: str
    center: tuple[float, float]
    size: tuple[float, float]
    height: float


@dataclass
class Layout:
    kind: str
    width: float
    height: float
    boxes: list[Box] = field(default_factory=list)
    objects: list[LayoutObject] = field(default_factory=list)
    rooms: list[Room] = field(default_factory=list)
    doors: list[Door] = field(default_factory=list)


# kind -> (width range, height range, room count range, room labels (first = largest), walls?)
KIND_SPECS: dict[
    str, tuple[tuple[float, float], tuple[float, float], tuple[int, int], tuple[str, ...], bool]
] = {
    "bedroom": (
        (11.0, 14.0),
        (9.0, 12.0),
        (3, 4),
        ("bedroom", "lounge", "hallway", "kitchen"),
        True,
    ),
    "office": (
        (14.0, 18.0),
        (10.0, 14.0),
        (3, 5),
        ("office area", "meeting room", "kitchen", "lounge", "storage room"),
        True,
    ),
    "hall": (
        (14.0, 20.0),
        (11.0, 15.0),
        (3, 4),
        ("lobby", "lounge", "dining area", "reading corner"),
        False,
    ),
    "multiroom": (
        (14.0, 19.0),
        (12.0, 16.0),
        (5, 6),
        ("lounge", "kitchen", "bedroom", "office area", "dining area", "hallway"),
        True,
    ),
}
CORRIDOR_ROOMS: tuple[str, ...] = (
    "office area",
    "kitchen",
    "lounge",
    "storage room",
    "meeting room",
    "bedroom",
    "classroom",
    "lab",
    "dining area",
    "reading corner",
)


def _q(v: float) -> float:
    """Snap to 5 cm so walls align with grid cells."""
    return round(v / 0.05) * 0.05


def _wall_boxes(
    axis: str, at: float, lo: float, hi: float, gaps: list[tuple[float, float]], t: float
) -> list[Box]:
    out: list[Box] = []
    cur = lo
    for g0, g1 in sorted([*gaps, (hi, hi)]):
        if g0 - cur > 1e-6:
            if axis == "x":
                out.append(Box(cur, at - t / 2, g0, at + t / 2, 0.0, 2.5, WALL_RGB))
            else:
                out.append(Box(at - t / 2, cur, at + t / 2, g0, 0.0, 2.5, WALL_RGB))
        cur = max(cur, g1)
    return out


def _bsp(
    rng: np.random.Generator, w: float, h: float, n_rooms: int, min_side: float
) -> tuple[
    list[tuple[float, float, float, float]], list[tuple[str, float, float, float]], list[Door]
]:
    """Split [0,w]x[0,h] into rooms; return rects, interior wall lines and their door gaps."""
    rects = [(0.0, 0.0, w, h)]
    walls: list[tuple[str, float, float, float]] = []
    doors: list[Door] = []
    for _ in range(200):
        if len(rects) >= n_rooms:
            break
        rects.sort(key=lambda r: (r[2] - r[0]) * (r[3] - r[1]))
        x0, y0, x1, y1 = rects[-1]
        horiz = (y1 - y0) > (x1 - x0)  # split the long side: wall runs along x
        lo, hi = (y0, y1) if horiz else (x0, x1)
        if hi - lo < 2 * min_side:
            break
        s = _q(lo + (hi - lo) * rng.uniform(0.35, 0.65))
        # keep the new wall's ends away from door gaps of the walls it meets
        blocked = any(
            d.axis == ("y" if horiz else "x")
            and abs(d.at - e) < 0.06
            and d.lo - 0.6 < s < d.hi + 0.6
            for d in doors
            for e in ((x0, x1) if horiz else (y0, y1))
        )
        if blocked:
            continue
        a0, a1 = (x0, x1) if horiz else (y0, y1)
        dw = _q(rng.uniform(1.0, 1.4))
        g0 = _q(rng.uniform(a0 + 0.4, a1 - 0.4 - dw))
        axis = "x" if horiz else "y"
        walls.append((axis, s, a0, a1))
        doors.append(Door(axis, s, g0, g0 + dw))
        rects.pop()
        if horiz:
            rects += [(x0, y0, x1, s), (x0, s, x1, y1)]
        else:
            rects += [(x0, y0, s, y1), (s, y0, x1, y1)]
    return rects, walls, doors


def _outer_walls(w: float, h: float) -> list[Box]:
    t = OUTER_WALL
    return [
        Box(0.0, 0.0, w, t, 0.0, 2.5, WALL_RGB),
        Box(0.0, h - t, w, h, 0.0, 2.5, WALL_RGB),
        Box(0.0, 0.0, t, h, 0.0, 2.5, WALL_RGB),
        Box(w - t, 0.0, w, h, 0.0, 2.5, WALL_RGB),
    ]


def _label_rooms(
    rng: np.random.Generator,
    rects: list[tuple[float, float, float, float]],
    labels: tuple[str, ...],
) -> list[Room]:
    """The largest room gets the kind's main label, the others a shuffled, distinct rest."""
    order = sorted(
        range(len(rects)), key=lambda i: -(rects[i][2] - rects[i][0]) * (rects[i][3] - rects[i][1])
    )
    rest = [str(v) for v in rng.permutation(np.array(labels[1:], dtype=object))]
    lab = [labels[0], *rest]
    return [Room(lab[rank % len(lab)], *rects[i]) for rank, i in enumerate(order)]


def _finish(lay: Layout, rng: np.random.Generator) -> Layout:
    """Door frames (two posts and one named "door" object per gap) and furniture per room."""
    for d in lay.doors:
        cx, cy = d.center
        room = min(lay.rooms, key=lambda r: _rect_dist(r, cx, cy)).label
        k = len(lay.objects)
        along = d.hi - d.lo
        size = (along, 0.16) if d.axis == "x" else (0.16, along)
        lay.objects.append(LayoutObject("door", "brown", room, (cx, cy), size, 2.1))
        for p in (d.lo - 0.06, d.hi):
            if d.axis == "x":
                lay.boxes.append(
                    Box(p, d.at - 0.08, p + 0.06, d.at + 0.08, 0.0, 2.1, PALETTE["brown"], k)
                )
            else:
                lay.boxes.append(
                    Box(d.at - 0.08, p, d.at + 0.08, p + 0.06, 0.0, 2.1, PALETTE["brown"], k)
                )
    used_colors: dict[str, set[str]] = {}
    for room in lay.rooms:
        place_room_objects(
            lay, room, ROOM_OBJECTS.get(room.label, ROOM_OBJECTS["lounge"]), rng, used_colors
        )
    return lay


def _rect_dist(r: Room, x: float, y: float) -> float:
    dx = max(r.xmin - x, 0.0, x - r.xmax)
    dy = max(r.ymin - y, 0.0, y - r.ymax)
    return float(np.hypot(dx, dy))


def make_layout(kind: str, rng: np.random.Generator) -> Layout:
    """The floor plan of one scene kind; `rng` fixes every choice."""
    if kind == "corridor":
        return _corridor(rng)
    if kind not in KIND_SPECS:
        raise ValueError(
            f"unknown scene kind {kind!r}; expected one of {(*KIND_SPECS, 'corridor')}"
        )
    (w0, w1), (h0, h1), (n0, n1), labels, with_walls = KIND_SPECS[kind]
    w, h = _q(rng.uniform(w0, w1)), _q(rng.uniform(h0, h1))
    lay = Layout(kind, w, h, boxes=_outer_walls(w, h))
    rects, walls, doors = _bsp(rng, w, h, int(rng.integers(n0, n1 + 1)), 3.0)
    if with_walls:
        for (axis, at, lo, hi), d in zip(walls, doors, strict=True):
            lay.boxes += _wall_boxes(axis, at, lo, hi, [(d.lo, d.hi)], INNER_WALL)
        lay.doors = doors
    else:
        _add_pillars(lay, rng)
    lay.rooms = _label_rooms(rng, rects, labels)
    return _finish(lay, rng)


def _add_pillars(lay: Layout, rng: np.random.Generator) -> None:
    nx, ny = int(rng.integers(2, 4)), 2
    for i in range(nx):
        for j in range(ny):
            x = _q(lay.width * (i + 1) / (nx + 1))
            y = _q(lay.height * (j + 1) / (ny + 1))
            lay.boxes.append(Box(x - 0.2, y - 0.2, x + 0.2, y + 0.2, 0.0, 2.5, (185, 180, 170)))


def _corridor(rng: np.random.Generator) -> Layout:
    """A long corridor with rooms on both sides, one door each onto the corridor."""
    w, h = _q(rng.uniform(18.0, 24.0)), _q(rng.uniform(9.0, 11.0))
    cw = _q(rng.uniform(2.2, 3.0))
    c0 = _q(rng.uniform(0.35, 0.5) * (h - cw))
    c1 = c0 + cw
    lay = Layout("corridor", w, h, boxes=_outer_walls(w, h))
    rects: list[tuple[float, float, float, float]] = [(0.0, c0, w, c1)]
    for y0, y1, wall_y in ((0.0, c0, c0), (c1, h, c1)):
        xs = [0.0]
        while w - xs[-1] > 8.0:
            xs.append(_q(xs[-1] + min(rng.uniform(5.0, 7.0), w - xs[-1] - 4.0)))
        xs.append(w)
        gaps = []
        for a, b in itertools.pairwise(xs):
            dw = _q(rng.uniform(1.0, 1.3))
            g0 = _q(rng.uniform(a + 0.4, b - 0.4 - dw))
            gaps.append((g0, g0 + dw))
            lay.doors.append(Door("x", wall_y, g0, g0 + dw))
            rects.append((a, y0, b, y1))
        lay.boxes += _wall_boxes("x", wall_y, 0.0, w, gaps, INNER_WALL)
        for x in xs[1:-1]:
            lay.boxes += _wall_boxes("y", x, y0, y1, [], INNER_WALL)
    lay.rooms = [Room("hallway", *rects[0]), *_label_rooms(rng, rects[1:], CORRIDOR_ROOMS)]
    return _finish(lay, rng)
