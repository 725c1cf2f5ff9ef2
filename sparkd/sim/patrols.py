"""Pedestrian patrols placed against an episode's reference path.

Encounter patterns (DESIGN §6): `frontal` walks the reference path backwards towards the robot;
`intersection` crosses the path 2-5 m along it, started so it reaches the crossing when the robot
does (at the nominal speed); `following` walks the path ahead of the robot, slower; `corner`
comes through a door near the path from the side the robot cannot see. `background` patrols join
distant free points. Every patrol is extended along geodesic paths until it is long (12-20 m), and
is walked ping-pong from its first waypoint.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sparkd.sim.config import SimSettings
from sparkd.sim.geodesic import polyline_length, resample
from sparkd.sim.scenes import Scene

PATTERNS: tuple[str, ...] = ("frontal", "intersection", "following", "corner", "background")
ENCOUNTERS: tuple[str, ...] = PATTERNS[:4]
WAYPOINT_SPACING = 0.5


class _Unreachable(ValueError):
    """Two patrol points lie in different walkable components."""


@dataclass(frozen=True, eq=False)
class PatrolSpec:
    waypoints: np.ndarray  # (M, 2) world x, y; the pedestrian starts at waypoints[0]
    speed: float  # preferred speed (m/s)
    pattern: str

    @property
    def length_m(self) -> float:
        return polyline_length(self.waypoints)

    def to_dict(self) -> dict[str, object]:
        return {"waypoints": self.waypoints.tolist(), "speed": self.speed, "pattern": self.pattern}

    @classmethod
    def from_dict(cls, d: dict[str, object]) -> PatrolSpec:
        if d.get("pattern") not in PATTERNS:
            raise ValueError(f"unknown patrol pattern {d.get('pattern')!r}")
        wps = np.asarray(d["waypoints"], dtype=np.float64).reshape(-1, 2)
        return cls(wps, float(d["speed"]), str(d["pattern"]))  # type: ignore[arg-type]


def _arc(path: np.ndarray) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(path, axis=0).T))])


def _cut(path: np.ndarray, s0: float, s1: float | None = None) -> np.ndarray:
    s = _arc(path)
    s1 = s[-1] if s1 is None else s1
    q = np.concatenate([[s0], s[(s > s0) & (s < s1)], [s1]])
    return np.stack([np.interp(q, s, path[:, 0]), np.interp(q, s, path[:, 1])], axis=1)


def _join(*parts: np.ndarray) -> np.ndarray:
    return np.vstack([parts[0], *[p[1:] for p in parts[1:]]])


class PatrolBuilder:
    """Builds patrols for one episode (scene, reference path, robot start)."""

    def __init__(
        self, scene: Scene, ref: np.ndarray, rng: np.random.Generator, s: SimSettings
    ) -> None:
        self.scene, self.ref, self.rng, self.s = scene, ref, rng, s
        self.ref_s = _arc(ref)
        ok = scene.traversable & (scene.esdf > s.ped_radius + 0.15)
        self.cells = scene.cell_to_world(np.argwhere(ok))  # (N, 2) candidate points
        self.starts: list[np.ndarray] = [ref[0]]

    # --- helpers -----------------------------------------------------------------------------
    def _pick(self, mask: np.ndarray) -> np.ndarray | None:
        idx = np.flatnonzero(mask)
        return None if len(idx) == 0 else self.cells[int(self.rng.choice(idx))]

    def _far_from(self, p: np.ndarray, dmin: float, dmax: float) -> np.ndarray | None:
        """A candidate point whose straight-line distance from p is in [dmin, dmax]."""
        d = np.hypot(*(self.cells - p).T)
        return self._pick((d >= dmin) & (d <= dmax))

    def _path(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Walkable path a → b; raises `_Unreachable` when b lies in another free component."""
        try:
            return self.scene.walker_path(a, b, self.s.ped_radius + 0.05)
        except ValueError as exc:  # e.g. a region a walker cannot squeeze out of
            raise _Unreachable(str(exc)) from None

    def _extend(self, wps: np.ndarray) -> np.ndarray:
        target = float(self.rng.uniform(10.0, 18.0))
        for _ in range(3):
            have = polyline_length(wps)
            if have >= target:
                break
            need = target - have
            f = self._far_from(wps[-1], min(max(need, 4.0), 10.0), 14.0)
            if f is None:
                f = self._far_from(wps[-1], 3.0, 40.0)
            if f is None:
                break
            try:
                wps = _join(wps, self._path(wps[-1], f))
            except _Unreachable:
                continue
        return wps

    def _speed(self, lo: float, hi: float) -> float:
        return round(float(self.rng.uniform(lo, hi)) * self.s.ped_speed, 3)

    def _clear_start(self, wps: np.ndarray, max_shift: float) -> np.ndarray | None:
        """Drop the patrol's head until its start keeps clear of the robot and other walkers."""
        s = _arc(wps)
        for s0 in np.arange(0.0, min(max(s[-1] - 4.0, 0.0), max_shift) + 1e-9, 0.5):
            p = _cut(wps, float(s0))
            d = min(np.hypot(*(p[0] - q)) for q in self.starts)
            r_min = 2.0 * self.s.ped_radius + 0.3
            if d >= r_min and np.hypot(*(p[0] - self.ref[0])) >= 1.5:
                self.starts.append(p[0])
                return p
        return None

    def _timed(self, full: np.ndarray, s_meet: float, robot_s: float, speed: float) -> np.ndarray:
        """Start `full` so the walker reaches arc `s_meet` when the robot has walked `robot_s`."""
        lead = speed * robot_s / self.s.robot_nominal_speed
        return _cut(full, max(0.0, s_meet - lead))

    def _side_points(
        self, c: np.ndarray, n: np.ndarray, side: float, dmin: float, dmax: float
    ) -> np.ndarray | None:
        v = self.cells - c
        across = side * (v @ n)
        along = np.abs(v @ np.array([-n[1], n[0]]))
        dist = np.hypot(*v.T)
        return self._pick((across > 1.5) & (along < 0.8 * across) & (dist >= dmin) & (dist <= dmax))

    # --- patterns ----------------------------------------------------------------------------
    def frontal(self) -> np.ndarray | None:
        return self._extend(self.ref[::-1].copy())

    def following(self) -> np.ndarray | None:
        s0 = float(self.rng.uniform(1.5, 3.0))
        if self.ref_s[-1] < s0 + 2.0:
            return None
        return self._extend(_cut(self.ref, s0))

    def intersection(self, speed: float) -> np.ndarray | None:
        L = self.ref_s[-1]
        sc = min(float(self.rng.uniform(2.0, 5.0)), 0.7 * L)
        c = _cut(self.ref, sc, sc)[0]
        i = int(np.searchsorted(self.ref_s, sc))
        t = self.ref[min(i + 1, len(self.ref) - 1)] - self.ref[max(i - 1, 0)]
        t = t / max(np.hypot(*t), 1e-9)
        n = np.array([-t[1], t[0]])
        side = 1.0 if self.rng.random() < 0.5 else -1.0
        a = self._side_points(c, n, side, 3.0, 8.0)
        b = self._side_points(c, n, -side, 2.5, 9.0)
        if a is None or b is None:
            return None
        to_c = self._path(a, c)
        full = _join(to_c, self._path(c, b))
        return self._extend(self._timed(full, polyline_length(to_c), sc, speed))

    def corner(self, speed: float) -> np.ndarray | None:
        doors = []
        for d in self.scene.doors:
            dc = np.array(d.center)
            dist = np.hypot(*(self.ref - dc).T)
            k = int(np.argmin(dist))
            if dist[k] < 3.0 and 1.5 < self.ref_s[k] < self.ref_s[-1] - 0.5:
                doors.append((d, dc, k))
        if not doors:
            return None
        d, dc, k = doors[int(self.rng.integers(len(doors)))]
        n = np.array([0.0, 1.0]) if d.axis == "x" else np.array([1.0, 0.0])
        q = _cut(self.ref, max(0.0, self.ref_s[k] - 1.5), max(0.0, self.ref_s[k] - 1.5))[0]
        robot_side = 1.0 if (q - dc) @ n >= 0 else -1.0
        a = self._side_points(dc, n, -robot_side, 2.5, 6.0)
        b = self._side_points(dc, n, robot_side, 3.0, 7.0)
        if a is None or b is None:
            return None
        to_d = self._path(a, dc)
        full = _join(to_d, self._path(dc, b))
        return self._extend(self._timed(full, polyline_length(to_d), float(self.ref_s[k]), speed))

    def background(self) -> np.ndarray | None:
        a = self._pick(np.ones(len(self.cells), dtype=bool))
        if a is None:
            return None
        b = self._far_from(a, 8.0, 30.0)
        return None if b is None else self._extend(self._path(a, b))

    def build(self, pattern: str) -> PatrolSpec | None:
        if pattern == "following":
            speed = self._speed(0.45, 0.6)
        elif pattern == "background":
            speed = self._speed(0.7, 1.2)
        else:
            speed = self._speed(0.8, 1.1)
        try:
            if pattern in ("intersection", "corner"):
                wps = getattr(self, pattern)(speed)
            else:
                wps = getattr(self, pattern)()
        except _Unreachable:
            return None
        if wps is None or polyline_length(wps) < 2.0:
            return None
        # an encounter may slip at most 2 m along its route, or it would miss the robot
        wps = self._clear_start(wps, 1e9 if pattern == "background" else 2.0)
        if wps is None:
            return None
        return PatrolSpec(np.round(resample(wps, WAYPOINT_SPACING), 3), speed, pattern)


def pedestrian_count(scene: Scene, s: SimSettings) -> int:
    return int(np.clip(round(scene.free_area_m2 * s.ped_density), s.ped_min, s.ped_max))


def make_patrols(
    scene: Scene, ref: np.ndarray, rng: np.random.Generator, s: SimSettings
) -> list[PatrolSpec]:
    """Encounter patrols (at least `min_encounters`, about 40 %) plus background patrols."""
    n = pedestrian_count(scene, s)
    n_enc = int(np.clip(round(0.4 * n), min(s.min_encounters, n), n))
    b = PatrolBuilder(scene, ref, rng, s)
    order = [str(p) for p in rng.permutation(np.array(ENCOUNTERS, dtype=object))]
    out: list[PatrolSpec] = []
    tries = 0
    while len(out) < n_enc and tries < 3 * n_enc + 4:
        pattern = (
            order[tries % len(order)]
            if tries < len(order)
            else ("intersection", "frontal", "following")[tries % 3]
        )
        tries += 1
        p = b.build(pattern)
        if p is not None:
            out.append(p)
    tries = 0
    while len(out) < n and tries < 2 * n:
        tries += 1
        p = b.build("background")
        if p is not None:
            out.append(p)
    return out
