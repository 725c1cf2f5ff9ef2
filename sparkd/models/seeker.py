"""The seek front-end: perception and search that say the reasoner's answer.

Per observation (at most every `STEP_S` of clock time) the `Seeker` folds the frame into the
robot's own map (`Explorer.map`) and into the target evidence (`TargetEvidence`, from the
`TargetDetector` queried with the target the instruction names), and decides where to go:

* while no cell's evidence reaches `GO`: the frontier search, biased to the instruction's stated
  direction (`Explorer`); cells that direction rules out never get evidence
  (`TargetEvidence.restrict_to_direction`);
* once one does: the own-map route to that estimate (the estimate itself within `DIRECT_M`); the
  estimate moves only `MOVE_M`, or for `MOVE_GAIN` more evidence;
* within `ARRIVE_M` of it: "stop" if the detector was sure within the last `RECENT_S`, else the
  estimate is refuted for the episode and the search goes on.

`answer()` says that state in the embedded VLM's grammar (`ReasoningLabels`): `head` toward the
waypoint (or "stop"), the target seen or not and on which side, the nearest person-high obstacle
of the robot's own depth, the distance to the estimate, the action. The reasoner teacher-forces
it through the VLM (`VlmReasoner.generate(..., say=answer)`), so the planner is steered by the
slots of the hidden states the VLM streams while saying it: no point goal crosses to the planner.

Opt-in (`room_check`, off: its vetoes refuse the true target too often with the shipped
detector, docs/models-journal.md 2026-12-21 21:34): an estimate beside an object the instruction's room
cannot hold (`RoomPrior`, counted on train scenes) is refuted.

`direct_los` (on by default since 2026-12-22 05:13 UTC: +0.8 [+0.0, +2.5] SR over 120 paired fresh
val episodes, 1 up, 0 down, the others unchanged): within `DIRECT_M` the waypoint is the estimate
itself only when the own map shows no wall or furniture on the line to it; else the route —
before, the robot could push for half a minute against a wall towards an estimate behind it.

`size_check` (on by default since 2026-12-22: +3.1 [+0.6, +6.2] SR over 160 paired fresh val
episodes, no true target refused): every frame in which the detector sees the target within
`MEASURE_M` measures the top of what it found (`sparkd.models.extent.measure`, from the robot's
own depth); at the stop, the measurements of the estimate's object must fit the target's name
(`SizePrior.check`, tops counted on train scenes), else the estimate is refuted and the search
goes on — a green plant (1.3 m) is not the green couch (0.85 m).

Opt-in `room_net` (`reasoner.seek_room_net`): for an instruction that names a room, the room
recogniser's blocks (`sparkd.models.room_net`) are folded into `RoomEvidence` every step; the
frontier search adds to each frontier's cost its distance to the nearest cell that reads as the
named room, and an estimate whose surroundings read as another room is refuted (counted in
`room_vetoes`). Off by default: +1.9 [−1.1, +5.0] SR over 360 paired val episodes, 20 up, 13
down, with +2.5 [+0.0, +5.0] contact; the veto decides nearly every flip, both ways
(docs/models-journal.md, sessions of 2026-12-22 08:26 and 11:14 UTC).

Opt-in `explore_gain` / `explore_hold_m` (`reasoner.seek_frontier_gain` / `_hold_m`): the
frontier search prefers wide frontiers and keeps its pick unless another is much cheaper
(`Explorer(gain=, hold_m=)`). Off by default: −2.2 [−6.6, +2.2] SR over 320 paired val
episodes, 22 up, 29 down (docs/models-journal.md, session of 2026-12-24 14:13 UTC).

`room_extents` (`reasoner.seek_room_extents`, opt-in; the daemon's default from 2026-12-24 21:13
UTC, +7.1 [+2.5, +11.7] SR over 240 paired fresh val episodes, until its declared confirmation on
480 more failed at 2026-12-25 00:42 UTC: +1.7 [−0.6, +4.2] SR, contacts +1.0 [−0.8, +3.1]; pooled
over 720, +3.5 [+1.4, +5.7] SR with contacts +0.4 [−1.2, +2.1]; `Seeker(room_extents=None)` and
`run_vln` in process leave it off unless given a recogniser): for an instruction that names a
room, the robot's own map is split into rooms and the room recogniser's blocks are pooled per
room (`sparkd.models.room_extents`; only for the kinds it reads whole, `READ_KINDS`); an estimate
in a room read whole as another kind is refuted (counted in `extent_vetoes`), and a frontier in
such a room costs `FRONTIER_M` more. With `extents_hold` (`reasoner.seek_extents_hold`, opt-in)
such an estimate is held instead: skipped while its room reads as another kind, its evidence
kept, released when the room reads right again (`extent_releases`) and, with every other held
place, when the frontier search runs out (after which the extents veto nothing). With the hold
the extents were the default again on 2026-12-25 from 06:36 to 07:20 UTC (+4.0 [+1.5, +6.7] SR
over 480 paired fresh val episodes), until their declared confirmation on 480 more failed:
+2.1 [−0.2, +4.4] SR, contacts +1.0 [−1.0, +3.1] (pooled over 960, +3.0 [+1.2, +4.8] SR with
contacts +0.1 [−1.4, +1.6]; on test +0.0 SR, contacts +4.5 [+1.0, +8.0]).

Nothing privileged: the instruction's text, the robot's own RGB-D and pose. Constants as fixed
before the first run of the 2026-12-21b/c recipes (`evidence_seek.py`, `seek_stream.py`); the
size check's in `sparkd.models.extent`, chosen on val views (docs/models-journal.md, 2026-12-22).
"""

from __future__ import annotations

import copy
import functools
import math
from collections.abc import Callable

import numpy as np

from sparkd.models.detector import Query, QueryError, TargetDetector
from sparkd.models.egomap import EgoMap, EgoMapConfig
from sparkd.models.evidence import TargetEvidence
from sparkd.models.explorer import Explorer
from sparkd.models.extent import Extent, SizePrior, measure
from sparkd.models.reasoning import ReasoningLabels
from sparkd.models.room_evidence import RoomEvidence
from sparkd.models.room_extents import READ_KINDS, RoomExtents
from sparkd.models.room_net import RoomRecogniser
from sparkd.models.rooms import RoomPrior
from sparkd.sim.instructions import stated_direction, target_phrase, target_room

STATED_RAD = {"ahead": 0.0, "left": math.pi / 2, "right": -math.pi / 2, "behind": math.pi}
STEP_S = 0.1  # the front-end's period (the planner's, 10 Hz)
GO = 3.0  # log-odds at which the best cell becomes the target estimate
MOVE_M, MOVE_GAIN = 1.0, 2.0  # the estimate moves this far only for this much more evidence
ARRIVE_M, RECENT_S = 1.5, 1.0  # the VLN success radius is 3 m
DIRECT_M = 2.5  # this near the estimate the waypoint is the estimate itself (no route)
FAR_M = 10.0  # the answer's goal distance while there is no estimate
CONTEXT_S = 0.5  # the room check's period: the objects the named room cannot hold
CONTEXT_M, OWN_M = 3.5, 1.0  # such an object this near an estimate (not this near: itself)
CONTEXT_GO = GO  # ... with this much evidence refutes it
MEASURE_M = 3.5  # the size check measures the target only this near (~11 cm a pixel)
SAME_M = 1.0  # a measurement this near the estimate is of the estimate's object
SHORT_M = 0.6  # `direct_los` checks the line to this short of the estimate (its own surface)


@functools.cache
def shipped_size_prior() -> SizePrior:
    return SizePrior.load()


@functools.cache
def shipped_room_prior() -> RoomPrior:
    return RoomPrior.load()


class Seeker:
    """One episode's front-end: `step` per observation, `answer` per reasoner cycle."""

    def __init__(
        self,
        instruction: str,
        detector: TargetDetector,
        start_pose: np.ndarray,
        fov_deg: float,
        *,
        direction_filter: bool = True,
        room_check: bool = False,
        room_prior: RoomPrior | None = None,
        size_check: bool = True,
        size_prior: SizePrior | None = None,
        direct_los: bool = True,
        turn_clamp_deg: float | None = None,
        explore_turn_weight_m: float = 0.0,
        explore_away_weight: float = 0.0,
        room_net: RoomRecogniser | None = None,
        route_memory: bool = False,
        wall_lines: bool = False,
        explore_gain: float = 0.0,
        explore_hold_m: float = 0.0,
        room_extents: RoomRecogniser | None = None,
        extents_hold: bool = False,
    ) -> None:
        """`direction_filter`: no target where the instruction's stated direction says it is
        not; `room_check`: refuse an estimate beside an object the named room cannot hold
        (`room_prior`, default the shipped `RoomPrior`); `size_check`: refuse to stop at an
        object whose measured top does not fit the target's name (`size_prior`, default the
        shipped `SizePrior`); `direct_los`: head straight for a near estimate only when the own
        map shows no wall or furniture on the way (else follow the route); `turn_clamp_deg`: the
        answer never names a heading further off the robot's than this (the waypoint is seen at
        most this far to the side; None: as it lies); `explore_turn_weight_m`: the frontier search's
        cost of a frontier off the robot's heading, metres per radian; `explore_away_weight`: its
        bonus per metre from the start (`Explorer`); `room_net`: search toward, and refuse
        estimates outside, the room the instruction names as this recogniser reads it (an
        instruction naming no room, or one the recogniser does not know: no effect);
        `route_memory`: the route to an estimate starts from a copy of the explorer's map (all
        that was seen so far) instead of an empty map; `wall_lines`: the explorer's map (and so
        that copy) predicts unseen stretches of seen straight walls (`Explorer(wall_lines=)`);
        `explore_gain`: the frontier search's bonus, metres per metre of a frontier's length;
        `explore_hold_m`: how much cheaper another frontier must be to replace the current one
        at a re-pick (`Explorer(gain=, hold_m=)`); `room_extents`: split the own map into rooms
        read whole by this recogniser, refuse estimates in a room read as another kind than the
        named one and make its frontiers dearer (`RoomExtents`; no room named, or one not in
        `READ_KINDS`: no effect); `extents_hold`: the extents hold such an estimate instead of
        refuting it (its evidence is kept; it is skipped while its room reads as another kind),
        and release every held place for good, vetoing nothing more, when the frontier search
        finds no frontier while a place is held."""
        if turn_clamp_deg is not None and not 0.0 < turn_clamp_deg <= 180.0:
            raise ValueError(f"turn_clamp_deg must be in (0, 180], got {turn_clamp_deg}")
        phrase = target_phrase(instruction)
        if phrase is None:
            raise QueryError(f"no target object found in the instruction {instruction!r}")
        self.query = detector.query(phrase)
        self.phrase = phrase
        self.det = detector
        self.fov_deg = fov_deg
        pose = np.asarray(start_pose, np.float64)
        self.room = target_room(instruction)
        self.room_net = room_net
        self.rooms: RoomEvidence | None = None  # what the recogniser has read of the room kinds
        if room_net is not None and self.room in room_net.cfg.labels:
            kinds = len(room_net.cfg.labels)
            self.rooms = RoomEvidence(pose[:2], fov_deg, kinds, room_net.label_index(self.room))
        self.extent_net = room_extents
        self.extents: RoomExtents | None = None  # the own map's rooms, read whole
        if room_extents is not None and self.room in READ_KINDS:
            kinds = len(room_extents.cfg.labels)
            named = room_extents.label_index(self.room)
            self.extents = RoomExtents(pose[:2], fov_deg, kinds, named)
        self.explorer = Explorer(
            fov_deg,
            explore_turn_weight_m,
            explore_away_weight,
            frontier_cost=self._frontier_cost(),
            wall_lines=wall_lines,
            gain=explore_gain,
            hold_m=explore_hold_m,
        )
        self.route_memory = route_memory
        self.explorer.reset(pose[:2])
        self.evidence = TargetEvidence(pose[:2], fov_deg, detector.cfg.pos_weight)
        d = stated_direction(instruction)
        self.head = float(pose[2]) + STATED_RAD[d] if d is not None else None
        if d is not None and direction_filter:
            self.evidence.restrict_to_direction(pose, d)
        self.context: list[Query] = []  # queries of the objects the named room cannot hold
        if self.room is not None and room_check:
            room_prior = room_prior or shipped_room_prior()
            for name in room_prior.excluded(self.room):
                colors = [c for c in room_prior.colors(name) if c in detector.cfg.colors]
                if name in detector.cfg.names and name != self.query.name and colors:
                    self.context += [detector.query(f"{c} {name}") for c in colors]
        self.context_ev = TargetEvidence(pose[:2], fov_deg, detector.cfg.pos_weight)
        self.last_context = -math.inf
        self.room_vetoes = 0
        self.room_net_vetoes = 0  # of those, by the room recogniser's readings
        self.extent_vetoes = 0  # of those, by a room of the own map read whole
        self.extents_hold = extents_hold
        self.held: list[np.ndarray] = []  # estimates the extents hold (extents_hold)
        self.extent_releases = 0  # held places released, their room read again as the named kind
        self.extents_lifted = False  # the search ran out while a place was held: no more vetoes
        self.sizes = (size_prior or shipped_size_prior()) if size_check else None
        self.measured: list[tuple[np.ndarray, Extent]] = []  # (world xy, extent) of the target
        self.size_vetoes = 0
        self.direct_los = direct_los
        self.turn_clamp = math.radians(turn_clamp_deg) if turn_clamp_deg is not None else None
        self.est: np.ndarray | None = None
        self.route: EgoMap | None = None
        self.last_sure = -math.inf
        self.last_step = -math.inf
        self.seen = (0.0, np.zeros((detector.cfg.grid, detector.cfg.grid)))  # the last detection
        self.color_score: dict[str, float] = {}  # summed P(visible) per colour (bare names)
        self.pose = pose
        self.wp = pose[:2].copy()
        self.stop = False
        self.steps = 0
        self.refuted = 0

    def step(self, pose: np.ndarray, rgb: np.ndarray, depth: np.ndarray, t: float) -> bool:
        """Fold one observation in (clock time `t`); False (nothing done) within STEP_S of the
        last one or after the stop."""
        if self.stop or t < self.last_step + STEP_S - 1e-6:
            return False
        self.last_step, self.steps = t, self.steps + 1
        pose = self.pose = np.asarray(pose, np.float64)
        depth = np.asarray(depth, np.float32)
        probs = None
        if self.rooms is not None and self.room_net is not None:
            probs = self.room_net.probs(rgb, depth)
            self.rooms.update(pose, depth, probs)
        if self.extents is not None and self.extent_net is not None:
            if probs is None or self.extent_net is not self.room_net:
                probs = self.extent_net.probs(rgb, depth)
            self.extents.update(pose, depth, probs, t)
        self.explorer.map.update(depth, pose, t)
        det = self.det.detect(rgb, depth, self.query)
        self.seen = (det.visible, det.blocks)
        self.color_score[det.color] = self.color_score.get(det.color, 0.0) + det.visible
        if self.evidence.update(pose, depth, det.visible, det.blocks):
            self.last_sure = t
        if self.sizes is not None and det.visible > 0.5:
            self._measure(pose, depth, det.blocks)
        if self.context and t >= self.last_context + CONTEXT_S - 1e-6:
            self.last_context = t
            other = self.det.detect_any(rgb, depth, self.context)
            self.context_ev.update(pose, depth, other.visible, other.blocks)
        self._decide(pose, depth, t)
        return True

    def _frontier_cost(self) -> Callable[[np.ndarray], float] | None:
        """The frontier search's hook: the room evidence's cost, the room extents', or both
        summed."""
        rooms, extents = self.rooms, self.extents
        if rooms is None or extents is None:
            return (rooms.distance_to_named if rooms is not None else None) or (
                extents.frontier_cost if extents is not None else None
            )
        return lambda xy: rooms.distance_to_named(xy) + extents.frontier_cost(xy)

    def _measure(self, pose: np.ndarray, depth: np.ndarray, blocks: np.ndarray) -> None:
        e = measure(depth, blocks, self.fov_deg)
        if e is None or e.depth_m > MEASURE_M:
            return
        c, s = math.cos(pose[2]), math.sin(pose[2])
        xy = pose[:2] + np.array([c * e.depth_m - s * e.lateral_m, s * e.depth_m + c * e.lateral_m])
        self.measured.append((xy, e))

    def size_fits(self, xy: np.ndarray) -> bool | None:
        """Do the measurements of the object at `xy` fit the target's name (None: no check, too
        few measurements, or a name not judged)?"""
        if self.sizes is None:
            return None
        near = [e for p, e in self.measured if float(np.hypot(*(p - xy))) <= SAME_M]
        return self.sizes.check(self.query.name, near)

    def other_room(self, xy: np.ndarray) -> bool:
        """Do the room recogniser's readings around `xy` say another room than the named one,
        does the own map's room holding `xy` read whole as another kind, or does an object the named room cannot hold stand within CONTEXT_M of `xy` (not
        within OWN_M: the estimate's own surface)?"""
        return self._room_veto(xy) is not None

    def _room_veto(self, xy: np.ndarray) -> str | None:
        """Which check of `other_room` refuses `xy` ("room_net", "extents", "context"; counted),
        or None."""
        if self.rooms is not None and self.rooms.refutes(xy):
            self.room_net_vetoes += 1
            return "room_net"
        if self.extents is not None and not self.extents_lifted and self.extents.other_kind(xy):
            self.extent_vetoes += 1
            return "extents"
        if not self.context:
            return None
        ce = self.context_ev
        d = np.hypot(*(ce.centres() - xy).transpose(2, 0, 1))
        ring = (d <= CONTEXT_M) & (d > OWN_M)
        near = bool(ring.any()) and float(ce.L[ring].max()) >= CONTEXT_GO
        return "context" if near else None

    def _veto(self, xy: np.ndarray, by: str) -> None:
        """Refute `xy` for the episode, or hold it when the extents vetoed it (`extents_hold`)."""
        self.room_vetoes += 1
        if by == "extents" and self.extents_hold:
            self.held.append(np.asarray(xy, np.float64).copy())
        else:
            self.evidence.refute(xy)

    def _release(self) -> None:
        """Let go of the held places whose room no longer reads as another kind."""
        assert self.extents is not None
        keep = [xy for xy in self.held if self.extents.other_kind(xy)]
        self.extent_releases += len(self.held) - len(keep)
        self.held = keep

    def _decide(self, pose: np.ndarray, depth: np.ndarray, t: float) -> None:
        ev = self.evidence
        if self.held:
            self._release()
        if self.est is not None and (by := self._room_veto(self.est)) is not None:
            self._veto(self.est, by)
            self.est = self.route = None
        xy, score = ev.best(self.held)
        if score >= GO and (by := self._room_veto(xy)) is not None:
            self._veto(xy, by)
            xy, score = ev.best(self.held)
        est = self.est
        if (
            est is not None
            and ev.at(est) >= GO
            and (float(np.hypot(*(xy - est))) <= MOVE_M or score < ev.at(est) + MOVE_GAIN)
        ):
            xy, score = est, ev.at(est)  # keep the estimate
        if score >= GO:
            if self.route is None:
                self.route = self._route_map(pose, xy)
            elif est is not None and float(np.hypot(*(xy - est))) > 1e-6:
                self.route.set_goal(xy)
            self.est = est = xy
        elif self.route is not None:  # the estimate fell below GO (seen again without it)
            self.est = est = self.route = None
        if self.route is not None and est is not None:
            self.route.update(depth, pose, t)
            if float(np.hypot(*(pose[:2] - est))) < ARRIVE_M:
                sure = t - self.last_sure <= RECENT_S
                if sure and self.size_fits(est) is not False:
                    self.stop = True
                    return
                ev.refute(est)
                if sure:
                    self.size_vetoes += 1
                else:
                    self.refuted += 1
                self.est = est = self.route = None
        if self.route is None or est is None:
            wp = self.explorer.waypoint(pose, self.head)
            if self.held and self.explorer.frontier is None:  # the search ran out
                self.extent_releases += len(self.held)
                self.held, self.extents_lifted = [], True
        elif float(np.hypot(*(pose[:2] - est))) < DIRECT_M and self._direct_ok(pose[:2], est):
            wp = est
        else:
            wp = self.route.waypoint(pose)
        self.wp = np.asarray(wp, np.float64)

    def _route_map(self, pose: np.ndarray, goal: np.ndarray) -> EgoMap:
        """The map the route to the estimate `goal` is searched on: a copy of the explorer's
        (`route_memory`, when `goal` lies on it) or a new one that has seen nothing yet."""
        m = self.explorer.map
        if self.route_memory and m.contains(goal):
            route = copy.deepcopy(m)
            route.set_goal(goal)
            return route
        route = EgoMap(EgoMapConfig())
        route.reset(pose[:2], goal)
        return route

    def _direct_ok(self, xy: np.ndarray, est: np.ndarray) -> bool:
        if not self.direct_los:
            return True
        v = est - xy
        d = float(np.hypot(*v))
        end = xy + v * (max(d - SHORT_M, 0.0) / d) if d > 1e-6 else xy
        return self.explorer.map.clear_line(xy, end)

    def target_label(self) -> str:
        """The target as the VLM's grammar names it: colour and name (a bare name gets the colour
        the detector has seen most)."""
        if len(self.phrase.split()) == 2:
            return self.phrase
        color = max(self.color_score, key=self.color_score.__getitem__, default=None)
        color = color or self.det.cfg.colors[self.query.colors[0]]
        return f"{color} {self.phrase}"

    def answer(self, pose: np.ndarray | None = None) -> str:
        """The front-end's state as an answer of the VLM, seen from `pose` (default: the pose of
        the last step; a cycle may start between two steps)."""
        pose = self.pose if pose is None else np.asarray(pose, np.float64)
        v = self.wp - pose[:2]
        bearing = math.atan2(v[1], v[0]) - float(pose[2])
        bearing = (bearing + math.pi) % (2 * math.pi) - math.pi
        if self.turn_clamp is not None and abs(bearing) > self.turn_clamp:
            bearing = math.copysign(self.turn_clamp, bearing)
        p_vis, prob = self.seen
        grid = prob.shape[0]
        target_bearing = None
        if p_vis > 0.5 and (prob > 0.5).any():
            cols = np.nonzero((prob > 0.5).any(axis=0))[0]
            u = (grid / 2 - (cols.mean() + 0.5)) / (grid / 2)  # tan(angle) at a 90° fov
            target_bearing = math.atan(u)
        m = self.explorer.map
        person_b = person_d = None
        w = len(m.column_depth)
        if len(m.people_xy):
            d = np.hypot(*(m.people_xy - pose[:2]).T)
            j = int(np.argmin(d))
            person_b = math.atan((w / 2 - (m.people_cols[j] + 0.5)) / (w / 2))
            person_d = float(d[j])
        centre = m.column_depth[w // 2 - w // 8 : w // 2 + w // 8] if w else np.array([np.inf])
        near = float(np.min(centre)) if len(centre) else math.inf
        free = min(near - 0.3, 1.0) if math.isfinite(near) else 1.0
        goal = float(np.hypot(*(self.est - pose[:2]))) if self.est is not None else FAR_M
        return ReasoningLabels(
            path_bearing=bearing,
            at_goal=self.stop,
            target=self.target_label(),
            target_bearing=target_bearing,
            person_bearing=person_b,
            person_dist=person_d,
            goal_dist=goal,
            free_m=max(free, 0.0),
        ).answer()
