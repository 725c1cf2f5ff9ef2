"""The reasoning answer grammar of the embedded VLM, built from privileged labels.

An answer is a sequence of clauses ordered coarse to fine, so that an early prefix of the token
stream already carries the intent (what the streaming planner acts on first):

    head <dir> . target <name> visible <side> . person <side> <near|far> . goal <near|mid|far> .
    the next action is <action>

<dir> in {sharp left, left, ahead, right, sharp right, back, stop}; <side> in {left, ahead, right};
"target <name> not visible" / "no person near" when absent; the final clause is one discrete
action: "move forward 25|50|75 cm", "turn left|right 15|30|45 degrees" or "stop", parsed by
`sparkd.sim.world.parse_action` for the `single` (reason-then-act) method.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

HEADINGS = ("sharp left", "left", "ahead", "right", "sharp right", "back", "stop")
SIDES = ("left", "ahead", "right")
DISTS = ("near", "mid", "far")
FORWARD_CM = (25, 50, 75)
TURN_DEG = (15, 30, 45)


def heading_word(bearing_rad: float, at_goal: bool) -> str:
    """Direction of the path ahead (robot frame, + = left) -> a heading phrase."""
    if at_goal:
        return "stop"
    deg = math.degrees(bearing_rad)
    if abs(deg) > 120:
        return "back"
    if deg > 50:
        return "sharp left"
    if deg > 15:
        return "left"
    if deg < -50:
        return "sharp right"
    if deg < -15:
        return "right"
    return "ahead"


def side_word(bearing_rad: float) -> str:
    deg = math.degrees(bearing_rad)
    return "left" if deg > 15 else "right" if deg < -15 else "ahead"


def dist_word(dist_m: float) -> str:
    return "near" if dist_m < 2.0 else "mid" if dist_m < 5.0 else "far"


def action_phrase(bearing_rad: float, free_m: float, at_goal: bool) -> str:
    """The discrete action that best follows the path direction."""
    if at_goal:
        return "stop"
    deg = math.degrees(bearing_rad)
    if abs(deg) > 22.5:
        step = min(TURN_DEG, key=lambda a: abs(a - min(abs(deg), 45.0)))
        return f"turn {'left' if deg > 0 else 'right'} {step} degrees"
    cm = max([c for c in FORWARD_CM if c / 100.0 <= max(free_m, 0.25)], default=25)
    return f"move forward {cm} cm"


@dataclass(frozen=True)
class ReasoningLabels:
    path_bearing: float  # rad, robot frame, direction of the reference path ~1.5 m ahead
    at_goal: bool
    target: str | None  # object name from the instruction
    target_bearing: float | None  # rad if the target is in view, else None
    person_bearing: float | None  # nearest visible pedestrian, rad
    person_dist: float | None  # m
    goal_dist: float  # m, geodesic
    free_m: float  # free distance ahead along the path, m

    def answer(self) -> str:
        parts = [f"head {heading_word(self.path_bearing, self.at_goal)}"]
        if self.target:
            if self.target_bearing is None:
                parts.append(f"target {self.target} not visible")
            else:
                parts.append(f"target {self.target} visible {side_word(self.target_bearing)}")
        if self.person_bearing is None or self.person_dist is None or self.person_dist > 4.0:
            parts.append("no person near")
        else:
            near = "near" if self.person_dist < 2.0 else "far"
            parts.append(f"person {side_word(self.person_bearing)} {near}")
        parts.append(f"goal {dist_word(self.goal_dist)}")
        parts.append(
            f"the next action is {action_phrase(self.path_bearing, self.free_m, self.at_goal)}"
        )
        return " . ".join(parts)


def answer_vocabulary() -> list[str]:
    """Every text the grammar can produce, minus object names (those come from instructions)."""
    texts = [
        "head target visible not no person near goal the next action is . mid far",
        " ".join(HEADINGS),
        "move forward cm turn left right degrees stop",
        " ".join(str(c) for c in FORWARD_CM + TURN_DEG),
    ]
    return texts
