"""Templated VLN instructions over scene semantics, with direction words true to the start pose.

An instruction names a target object (colour + name, and its room), optionally a landmark passed
on the way or an object next to the target, and a direction computed from the bearing of the
target seen from the start pose ("turn left" only when it is on the robot's left). The role
lexicons (action, direction, place, object) drive the vocabulary statistics.
"""

from __future__ import annotations

import math
import re
import string
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

ACTION_WORDS = frozenset(
    [
        "walk",
        "go",
        "head",
        "move",
        "turn",
        "stop",
        "approach",
        "proceed",
        "find",
        "navigate",
        "wait",
        "pass",
        "leave",
        "reach",
    ]
)
DIRECTION_WORDS = frozenset(
    [
        "left",
        "right",
        "ahead",
        "straight",
        "forward",
        "around",
        "behind",
        "past",
        "through",
        "towards",
    ]
)
OBJECT_WORDS = frozenset(
    [
        "desk",
        "couch",
        "bed",
        "table",
        "chair",
        "shelf",
        "plant",
        "tv",
        "cabinet",
        "counter",
        "fridge",
        "bench",
        "whiteboard",
        "door",
        "window",
        "pillar",
    ]
)
COLOR_WORDS = frozenset(
    [
        "red",
        "green",
        "blue",
        "yellow",
        "orange",
        "purple",
        "brown",
        "black",
        "pink",
        "teal",
        "white",
    ]
)
PLACE_WORDS = frozenset(
    [
        "office",
        "area",
        "kitchen",
        "bedroom",
        "hallway",
        "lounge",
        "meeting",
        "room",
        "storage",
        "lobby",
        "dining",
        "reading",
        "corner",
        "classroom",
        "lab",
    ]
)
ROLE_LEXICONS: dict[str, frozenset[str]] = {
    "action": ACTION_WORDS,
    "direction": DIRECTION_WORDS,
    "place": PLACE_WORDS,
    "object": OBJECT_WORDS | COLOR_WORDS,
}

# direction class -> (imperative turn, "the X is ..." phrase)
_TURN = {
    "ahead": "Go straight ahead",
    "left": "Turn left",
    "right": "Turn right",
    "behind": "Turn around",
}
_REL = {
    "ahead": "straight ahead of you",
    "left": "on your left",
    "right": "on your right",
    "behind": "behind you",
}

# name -> (template, slots it needs besides obj/room)
TEMPLATES: dict[str, tuple[str, frozenset[str]]] = {
    "towards_stop": ("Walk towards the {obj} in the {room}. Stop next to the {obj}.", frozenset()),
    "turn_go": ("{turn} and go to the {obj} in the {room}.", frozenset({"turn"})),
    "turn_walk": ("{turn}, then walk to the {obj}.", frozenset({"turn"})),
    "past_near": (
        "Go past the {landmark} and stop at the {obj} near the {near}.",
        frozenset({"landmark", "near"}),
    ),
    "room_front": ("Head to the {room} and stop in front of the {obj}.", frozenset()),
    "find_wait": ("Find the {obj} in the {room} and wait next to it.", frozenset()),
    "turn_approach": (
        "{turn} and approach the {obj}. Stop when you reach it.",
        frozenset({"turn"}),
    ),
    "navigate_near": ("Navigate to the {obj} near the {near}.", frozenset({"near"})),
    "move_pass": (
        "Move towards the {room}, pass the {landmark}, and stop by the {obj}.",
        frozenset({"landmark"}),
    ),
    "relative": ("The {obj} is {rel}. Walk over and stop beside it.", frozenset({"turn"})),
    "leave_room": (
        "Leave the {start_room} and go to the {obj} in the {room}.",
        frozenset({"start_room"}),
    ),
    "through_door": (
        "Go through the door and walk to the {obj} in the {room}.",
        frozenset({"door"}),
    ),
    "proceed_near": (
        "Proceed to the {room} and stop next to the {obj} by the {near}.",
        frozenset({"near"}),
    ),
    "reach_past": ("Walk past the {landmark} and reach the {obj}.", frozenset({"landmark"})),
}

SECTOR_DEG = 30.0  # |bearing| below: ahead; above 180 - SECTOR_DEG: behind
MARGIN_DEG = 8.0  # no direction word this close to a sector boundary


def wrap_angle(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def bearing(start: tuple[float, float, float], target_xy: np.ndarray) -> float:
    """Angle (rad, > 0 left) of the target seen from the start pose."""
    return wrap_angle(math.atan2(target_xy[1] - start[1], target_xy[0] - start[0]) - start[2])


def direction_class(bearing_rad: float) -> str:
    b = math.degrees(bearing_rad)
    if abs(b) <= SECTOR_DEG:
        return "ahead"
    if abs(b) >= 180.0 - SECTOR_DEG:
        return "behind"
    return "left" if b > 0 else "right"


def outside_sector(bearing_rad: float, direction: str) -> float:
    """How far (rad, >= 0) a bearing lies outside the sector of the direction class
    `direction`; 0 inside it (the inverse of `direction_class`'s test)."""
    b = abs(math.degrees(bearing_rad))
    side = math.degrees(bearing_rad) > 0
    if direction == "ahead":
        out = max(0.0, b - SECTOR_DEG)
    elif direction == "behind":
        out = max(0.0, 180.0 - SECTOR_DEG - b)
    elif direction in ("left", "right"):
        if side != (direction == "left"):  # the other side: through ahead or behind
            out = min(b + SECTOR_DEG, 180.0 - b + SECTOR_DEG)
        else:
            out = max(0.0, SECTOR_DEG - b, b - (180.0 - SECTOR_DEG))
    else:
        raise ValueError(f"direction must be one of {sorted(_TURN)}, got {direction!r}")
    return math.radians(out)


def direction_is_clear(bearing_rad: float) -> bool:
    b = abs(math.degrees(bearing_rad))
    return abs(b - SECTOR_DEG) > MARGIN_DEG and abs(b - (180.0 - SECTOR_DEG)) > MARGIN_DEG


@dataclass(frozen=True)
class InstructionContext:
    obj: str  # "green couch"
    room: str
    bearing_rad: float
    landmark: str | None = None  # object passed on the way
    near: str | None = None  # object next to the target
    start_room: str | None = None  # set when it differs from the target's room
    door: bool = False  # the reference path goes through a door


def compose(ctx: InstructionContext, rng: np.random.Generator) -> tuple[str, str]:
    """(template name, instruction text) among the templates whose slots the context fills."""
    have = {"turn"} if direction_is_clear(ctx.bearing_rad) else set()
    have |= {k for k in ("landmark", "near", "start_room") if getattr(ctx, k)}
    if ctx.door:
        have.add("door")
    names = sorted(n for n, (_, need) in TEMPLATES.items() if need <= have)
    name = names[int(rng.integers(len(names)))]
    d = direction_class(ctx.bearing_rad)
    text = TEMPLATES[name][0].format(
        obj=ctx.obj,
        room=ctx.room,
        turn=_TURN[d],
        rel=_REL[d],
        landmark=ctx.landmark,
        near=ctx.near,
        start_room=ctx.start_room,
    )
    return name, text


def stated_direction(text: str) -> str | None:
    """The direction class an instruction asserts, if any (inverse of `compose`)."""
    for d, phrase in (*_TURN.items(), *_REL.items()):
        if phrase in text:
            return d
    return None


def words(text: str) -> list[str]:
    return re.findall(r"[a-z]+", text.lower())


def vocabulary(texts: Iterable[str]) -> dict[str, dict[str, int]]:
    """Word counts per semantic role over instructions."""
    out: dict[str, Counter[str]] = {r: Counter() for r in ROLE_LEXICONS}
    for t in texts:
        for w in words(t):
            for role, lex in ROLE_LEXICONS.items():
                if w in lex:
                    out[role][w] += 1
    return {r: dict(c.most_common()) for r, c in out.items()}


def _template_regex(template: str) -> re.Pattern[str]:
    """A template as a regex whose group `obj` is the target ("{obj}" again: the same words) and
    group `room` the target's room."""
    out, seen = "", False
    for lit, slot, _, _ in string.Formatter().parse(template):
        out += re.escape(lit)
        if slot == "obj":
            out += r"(?P=obj)" if seen else r"(?P<obj>[a-z]+(?: [a-z]+)?)"
            seen = True
        elif slot == "room":
            out += r"(?P<room>[a-z ]+?)"
        elif slot is not None:
            out += r"[A-Za-z ]+?"
    return re.compile(f"^{out}$")


_TEMPLATE_RES = tuple(_template_regex(t) for t, _ in TEMPLATES.values())


def target_phrase(text: str) -> str | None:
    """The target object ("green couch") an instruction names, if it reads as one of the
    benchmark's templates (inverse of `compose`'s {obj}); None for any other text."""
    t = " ".join(text.split())
    for rx in _TEMPLATE_RES:
        m = rx.match(t)
        if m is not None:
            return m.group("obj")
    return None


def target_room(text: str) -> str | None:
    """The room an instruction places the target in ("dining area"), if it reads as one of the
    benchmark's templates with a {room}; None otherwise (no room named, or other text)."""
    t = " ".join(text.split())
    for rx in _TEMPLATE_RES:
        m = rx.match(t)
        if m is not None:
            return m.groupdict().get("room")
    return None
