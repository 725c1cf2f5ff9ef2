"""The frontier search on a hand-made own map: nearest first, the robot's heading as a cost, and
the wall lines."""

from __future__ import annotations

import numpy as np
import pytest

from sparkd.models.explorer import Explorer


def _corridor(
    explorer: Explorer, x_from: float = -2.0, x_to: float = 3.5, gap: bool = False
) -> None:
    """A 1.6 m wide corridor along x with walls on both sides, seen free from `x_from` to `x_to`:
    two frontiers, behind a robot at the origin facing +x and ahead of it. With `gap` the walls
    reach the ceiling (wall-high cells), but the +y wall was never observed over x in [1.5, 2.5):
    the free cells beside that stretch face unknown cells."""
    m = explorer.map
    m.reset(np.zeros(2), np.zeros(2))
    xy = m.cell_centres(np.ones_like(m.kept))
    inside = (xy[:, 0] >= x_from) & (xy[:, 0] <= x_to)
    free = inside & (np.abs(xy[:, 1]) < 0.8)
    wall = inside & (np.abs(xy[:, 1]) >= 0.8) & (np.abs(xy[:, 1]) < 1.0)
    if gap:
        wall &= ~((xy[:, 1] > 0) & (xy[:, 0] >= 1.5) & (xy[:, 0] < 2.5))
        m._tall.reshape(-1)[wall] = 5.0
    kept = m._kept.reshape(-1)  # row-major, as cell_centres enumerates the cells
    kept[free] = -5.0
    kept[wall] = 5.0


@pytest.mark.parametrize(("weight", "side"), [(0.0, -1.0), (1.0, 1.0)])
def test_the_turn_weight_prefers_the_frontier_ahead(weight: float, side: float) -> None:
    e = Explorer(90.0, turn_weight_m=weight)
    _corridor(e)
    e.waypoint(np.array([0.0, 0.0, 0.0]), None)
    assert e.frontier is not None
    assert np.sign(e.frontier[0]) == side  # nearest (behind) without the weight, ahead with it
    assert abs(e.frontier[1]) < 0.8


def test_a_negative_turn_weight_is_refused() -> None:
    with pytest.raises(ValueError, match="turn_weight_m"):
        Explorer(90.0, turn_weight_m=-0.5)


@pytest.mark.parametrize(("weight", "side"), [(0.0, -1.0), (0.5, 1.0)])
def test_the_away_weight_prefers_the_frontier_far_from_the_start(
    weight: float, side: float
) -> None:
    """The episode started 1.5 m behind the robot: the frontier behind (2 m away, 0.5 m from the
    start) is nearest, the one ahead (3.5 m, 5 m from the start) wins with the away weight."""
    e = Explorer(90.0, away_weight=weight)
    e.reset(np.array([-1.5, 0.0]))
    _corridor(e)
    e.waypoint(np.array([0.0, 0.0, 0.0]), None)
    assert e.frontier is not None and np.sign(e.frontier[0]) == side


@pytest.mark.parametrize("bad", [-0.1, 1.0])
def test_an_away_weight_outside_0_1_is_refused(bad: float) -> None:
    with pytest.raises(ValueError, match="away_weight"):
        Explorer(90.0, away_weight=bad)


@pytest.mark.parametrize(("ahead_cost", "side"), [(0.0, -1.0), (3.0, -1.0), (-3.0, 1.0)])
def test_a_frontier_cost_hook_moves_the_pick(ahead_cost: float, side: float) -> None:
    """The hook adds metres per frontier from its world xy: a bonus for the frontier ahead (3.5 m
    away) beats the nearest one behind (2 m); a penalty keeps the pick behind."""
    seen: list[np.ndarray] = []

    def cost(p: np.ndarray) -> float:
        seen.append(p.copy())
        return ahead_cost if p[0] > 0 else 0.0

    e = Explorer(90.0, frontier_cost=cost)
    _corridor(e)
    e.waypoint(np.array([0.0, 0.0, 0.0]), None)
    assert e.frontier is not None and np.sign(e.frontier[0]) == side
    assert {float(np.sign(p[0])) for p in seen} == {-1.0, 1.0}  # asked about both frontiers


@pytest.mark.parametrize(("lines", "side"), [(False, 1.0), (True, -1.0)])
def test_wall_lines_drop_a_frontier_that_faces_an_unseen_stretch_of_wall(
    lines: bool, side: float
) -> None:
    """The corridor seen from x = -2.5 to 4 m with the unseen stretch of its +y wall: without the
    lines that stretch is the nearest frontier (~2 m from the origin, where the inflation leaves
    its cells passable); with them it is predicted wall, so the pick is the corridor's end behind
    the robot (2.5 m)."""
    e = Explorer(90.0, wall_lines=lines)
    _corridor(e, x_from=-2.5, x_to=4.0, gap=True)
    assert e.map.layout_blocked().any() == lines
    e.waypoint(np.array([0.0, 0.0, 0.0]), None)
    assert e.frontier is not None
    if lines:
        assert e.frontier[0] < -2.0 and abs(e.frontier[1]) < 0.8  # the end behind
    else:
        assert 1.4 < e.frontier[0] < 2.6 and 0.5 < e.frontier[1] < 0.8  # beside the stretch
    assert np.sign(e.frontier[0] if lines else e.frontier[1]) == side


def _room(explorer: Explorer, gap_m: float) -> None:
    """A 4 m wide room seen free over x in [-2.5, 3.5] with 0.5 m walls along both sides: its
    -x end is a wall with a `gap_m` opening at y = 0, its +x end is open over its whole width."""
    m = explorer.map
    m.reset(np.zeros(2), np.zeros(2))
    xy = m.cell_centres(np.ones_like(m.kept))
    x, y = xy[:, 0], xy[:, 1]
    free = (x >= -2.5) & (x <= 3.5) & (np.abs(y) < 2.0)
    side = (x >= -3.0) & (x <= 3.5) & (np.abs(y) >= 2.0) & (np.abs(y) < 2.5)
    end = (x >= -3.0) & (x < -2.5) & (np.abs(y) < 2.5) & (np.abs(y) >= gap_m / 2)
    kept = m._kept.reshape(-1)
    kept[free] = -5.0
    kept[side | end] = 5.0


@pytest.mark.parametrize(("gain", "side"), [(0.0, -1.0), (0.5, 1.0)])
def test_the_gain_prefers_a_wide_opening_to_a_near_gap(gain: float, side: float) -> None:
    """From x = 0 the 0.75 m gap in the wall behind (2.5 m) is the nearest frontier; the room's
    open end ahead (3.5 m, 4 m wide) wins once a frontier's length earns metres off its cost."""
    e = Explorer(90.0, gain=gain)
    _room(e, gap_m=0.75)
    e.waypoint(np.array([0.0, 0.0, 0.0]), None)
    assert e.frontier is not None and np.sign(e.frontier[0]) == side


@pytest.mark.parametrize(("hold_m", "side"), [(0.0, 1.0), (1.0, -1.0)])
def test_the_hold_keeps_the_frontier_unless_another_is_much_cheaper(
    hold_m: float, side: float
) -> None:
    """Both ends of a corridor are frontiers. From x = -0.4 the one behind (-2 m) is picked;
    from x = +0.4, at the next re-pick, the one ahead (2.5 m) is 0.3 m nearer along the map: the
    pick flips without the hold and stays with a 1 m hold."""
    e = Explorer(90.0, hold_m=hold_m)
    _corridor(e, x_from=-2.0, x_to=2.5)
    e.waypoint(np.array([-0.4, 0.0, 0.0]), None)
    assert e.frontier is not None and e.frontier[0] < 0
    e.since = 10**6  # the next call re-picks
    e.waypoint(np.array([0.4, 0.0, 0.0]), None)
    assert e.frontier is not None and np.sign(e.frontier[0]) == side


@pytest.mark.parametrize(("kw", "bad"), [("gain", -0.1), ("hold_m", -1.0)])
def test_a_negative_gain_or_hold_is_refused(kw: str, bad: float) -> None:
    with pytest.raises(ValueError, match=kw):
        Explorer(90.0, **{kw: bad})
