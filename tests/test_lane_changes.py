"""Tactical lane changes: the decision and its hysteresis, the rebuilt path (no SUMO), and
on small two-lane roads a lane blocked by a stopped car or by a queue that never moves
(libsumo)."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
import pandas as pd
import pytest

from sumo_lpv.config import PlannerConfig, load_scenario
from sumo_lpv.ego import path_shaping
from sumo_lpv.lane_change import (
    COOLDOWN,
    DETOUR_DWELL,
    DWELL,
    EDGE_MARGIN,
    FULL_ROOM,
    HOLD_MARGIN,
    MIN_CHANGE_LENGTH,
    SAME_PLAN,
    SWING_OUT_ROOM,
    WAIT_REAR_CLEARANCE,
    LaneChooser,
    Own,
    blend_lead,
    change_length,
    changed_path,
    crossing_distance,
    follower_allows,
    gaps_allow,
    queue_gap,
    queue_room,
    queued,
)
from sumo_lpv.planning.progress import FOE, LANE_GAP, waiting_for
from sumo_lpv.planning.reference_path import ReferencePath
from sumo_lpv.run import execute
from sumo_lpv.sumo.backend import (
    BLINKER,
    CHANGE_UNDER_WAY,
    COOPERATE_DECEL,
    COOPERATE_SPEED,
    INTRUSION,
    NEIGHBOUR_LEADERS_LEFT,
    NEIGHBOUR_LEADERS_RIGHT,
    ONCOMING_TIME,
    ApiBackend,
    LaneVehicle,
    NeighbourLane,
    gap_behind_follower,
)
from sumo_lpv.sumo.network import (
    CHANGE_ROOM,
    HOLD_MIN,
    SWAP_STAGGER,
    Centerline,
    _change_span,
    choose_lanes,
    read_net,
    through_lanes,
)
from sumo_lpv.vehicle import VehicleParams

LANE_WIDTH = 3.2  # m


def _line(y: float, lane: int, signal_at: float | None = None) -> Centerline:
    """A straight centre-line along x from 0 to 300 m at ``y``, on edge E, lane ``lane``;
    a signal from ``signal_at`` on."""
    x = np.arange(0.0, 300.01, 0.5)
    signals = tuple(0 if signal_at is not None and xi >= signal_at else -1 for xi in x)
    return Centerline(np.column_stack((x, np.full_like(x, y))), np.full(len(x), 13.89),
                      ("E",) * len(x), (lane,) * len(x), signals, (("tl", 2),))


def _path(line: Centerline) -> ReferencePath:
    return ReferencePath(line.points, line.speed_limits, line.edges, line.lanes,
                         line.signals, line.lights, smoothing=2.0, max_curvature=0.15)


def test_the_rebuilt_path_keeps_what_is_behind_and_has_no_lateral_jump():
    old = _path(_line(0.0, 0, signal_at=20.0))
    new = changed_path(old, 100.0, 30.0, _line(LANE_WIDTH, 1, signal_at=250.0),
                       smoothing=2.0, max_curvature=0.15)
    p, q = old.path, new.path
    kept = p.s < 100.0
    assert np.array_equal(q.s[:kept.sum()], p.s[kept])  # same arc lengths, same points
    assert np.array_equal(q.x[:kept.sum()], p.x[kept]) and np.array_equal(q.y[:kept.sum()],
                                                                         p.y[kept])
    step = np.hypot(np.diff(q.x), np.diff(q.y))
    assert step.max() < 0.3  # samples 0.25 m apart: nowhere a jump
    assert np.all(np.diff(q.y) >= -1e-9)  # moves across once, never back
    assert abs(q.y[q.s < 100.0]).max() == 0.0
    # on the new lane once the lead-in (4 m), the change and the smoothing are behind
    assert np.allclose(q.y[q.s > 140.0], LANE_WIDTH, atol=1e-3)
    assert abs(q.heading).max() < math.atan(LANE_WIDTH * math.pi / (2 * 30.0)) + 0.01
    assert abs(q.curvature).max() < 1.2 * LANE_WIDTH * math.pi ** 2 / (2 * 30.0 ** 2)
    for s in (99.9, 100.0, 100.1):  # the reference at the join is where it was: the same
        # point; the heading to 1e-3 rad (the tail's heading smoothing reaches 2 sigma back
        # from the blend, into the 4 m lead-in: 1.9e-4 rad)
        assert np.allclose(q.at(s)[:2], p.at(s)[:2], atol=1e-4)
        assert abs(q.at(s)[2] - p.at(s)[2]) < 1e-3
    assert new.label(50.0) == ("E", 0) and new.label(115.0) == ("E", 1)
    assert new.stop_lines[0] == old.stop_lines[0]
    # the change's own edge carries no stop line of the target: only the one behind
    assert len(new.stop_lines) == 1
    assert new.project(150.0, LANE_WIDTH, 140.0) == pytest.approx(150.0, abs=0.5)


@pytest.mark.parametrize("lanes", [1, 2])
def test_the_crossing_distance_is_where_the_rebuilt_path_crosses_into_each_lane(lanes):
    """A change across one or two lanes of LANE_WIDTH (``changed_path``, 30 m, smoothing 2 m):
    where ``crossing_distance`` puts the crossing into the lane-th lane (metres along the
    lanes, as the blend is laid out), the path is half a lane short of that lane's centre
    (to 5 cm: the path is smoothed)."""
    old = _path(_line(0.0, 0))
    new = changed_path(old, 100.0, 30.0, _line(lanes * LANE_WIDTH, lanes), smoothing=2.0,
                       max_curvature=0.15)
    for lane in range(1, lanes + 1):
        at = 100.0 + crossing_distance(30.0, 2.0 * 2.0, lane, lanes)
        y = float(np.interp(at, new.path.x, new.path.y))
        assert y == pytest.approx((lane - 0.5) * LANE_WIDTH, abs=0.05)


# m bg48's two-lane move drove before its centre crossed into the far lane: 30 m at 2.59
# m/s, the blend after the lead of the ego's path smoothing
BG48_REACH = crossing_distance(change_length(2.59, 2), blend_lead(
    path_shaping(VehicleParams(), PlannerConfig())[0]), 2, 2)


@pytest.mark.parametrize(("speed", "gap", "follower_speed", "top", "reach", "allows"), [
    (2.59, 24.3, 4.74, math.inf, BG48_REACH, False),  # bg48's two-lane move, the far lane
    (2.59, 80.0, 4.74, math.inf, BG48_REACH, True),  # the same follower 80 m back
    (0.0, 45.0, 8.0, math.inf, 15.5, False),  # from a standstill, a follower at 8 m/s ...
    (0.0, 45.0, 8.0, 8.0, 15.5, True),  # ... that cannot go faster
    (3.17, 20.0, 4.08, math.inf, 11.5, False),  # bg1103's (density 120, seed 2)
    (8.0, 10.0, 0.0, math.inf, 11.5, True),  # a standing car 10 m behind, at 8 m/s
    (8.0, 10.0, 8.0, math.inf, 11.5, False),  # ... at 8 m/s as well: too close already
])
def test_a_follower_is_judged_at_the_speed_it_reaches_by_the_time_the_car_is_there(
        speed, gap, follower_speed, top, reach, allows):
    """``follower_allows``: the target lane's follower at ``follower_speed`` [m/s] ``gap`` m
    behind (its top speed ``top``), a change that crosses into its lane ``reach`` m on,
    the car at ``speed`` on a free lane (``_own``'s leader 50 m ahead): bg48's and bg1103's
    cases passed at the follower's speed of the moment (it then sped up and hit it), and
    pass no more; room enough, a follower standing or at its top speed still pass."""
    own = _own(speed, leader_gap=50.0, leader_speed=13.89)
    lane = _free_left(gap, follower_speed)._replace(follower_top=top)
    assert follower_allows(own, lane, reach) is allows
    if (speed, gap) in ((2.59, 24.3), (3.17, 20.0)):  # its speed of the moment left room
        assert follower_allows(own, lane, 0.0)


def _own(speed: float = 8.0, leader_gap: float = 35.0, leader_speed: float = 0.0) -> Own:
    return Own(speed, 13.89, leader_gap, leader_speed, math.inf, 2.5, edge_left=200.0)


def _free_left(follower_gap: float = math.inf, follower_speed: float = 0.0) -> NeighbourLane:
    return NeighbourLane(1, 1, math.inf, 0.0, follower_gap, follower_speed)


THROUGH = {0: 0.0, 1: 0.0}


def test_a_standing_leader_with_a_free_lane_beside_changes_after_the_dwell_only():
    chooser = LaneChooser()
    times = np.arange(0.0, DWELL + 0.55, 0.1)
    steps = [chooser.choose(t, _own(), [_free_left()], THROUGH, 0) for t in times]
    changed = [t for t, lane in zip(times, steps, strict=True) if lane is not None]
    assert len(changed) == 1 and DWELL - 1e-6 <= changed[0] <= DWELL + 0.15
    assert steps[list(times).index(changed[0])] == 1 and chooser.changes == 1


def test_no_second_change_within_the_cooldown_so_it_does_not_weave():
    chooser = LaneChooser()
    t = 0.0
    while chooser.choose(t, _own(), [_free_left()], THROUGH, 0) is None:
        t += 0.1
    back = NeighbourLane(-1, 0, math.inf, 0.0, math.inf, 0.0)
    later = [chooser.choose(t + dt, _own(), [back], THROUGH, 1)
             for dt in np.arange(0.1, COOLDOWN - 0.05, 0.1)]
    assert later == [None] * len(later) and chooser.changes == 1


def test_a_fast_follower_close_behind_on_the_target_lane_is_waited_for():
    chooser = LaneChooser()
    close = [chooser.choose(t, _own(), [_free_left(20.0, 13.0)], THROUGH, 0)
             for t in np.arange(0.0, 5.0, 0.1)]
    assert close == [None] * len(close) and chooser.wants  # still wants the lane
    assert chooser.choose(5.0, _own(), [_free_left(150.0, 13.0)], THROUGH, 0) == 1


def test_a_lane_a_car_beyond_it_changes_into_is_not_changed_into():
    chooser = LaneChooser()
    contested = _free_left()._replace(contested=True)
    assert [chooser.choose(t, _own(), [contested], THROUGH, 0)
            for t in np.arange(0.0, DWELL + 2.0, 0.1)] == [None] * len(
                np.arange(0.0, DWELL + 2.0, 0.1))
    assert chooser.choose(DWELL + 2.0, _own(), [_free_left()], THROUGH, 0) == 1


@pytest.fixture
def wide_backend(nets):
    """SUMO (libsumo) on the three-lane ``wide`` net, closed after the test."""
    backend = ApiBackend("libsumo")
    backend.start(["-n", str(nets["wide"]), "--step-length", "0.1", "--no-step-log",
                   "--no-warnings"])
    yield backend
    backend.close()


def _add_on_ab(backend: ApiBackend, cars) -> None:
    """Cars (ID, lane, front position [m], speed [m/s]) on route AB, keeping their lanes
    and speeds."""
    v = backend.api.vehicle
    backend.api.route.add("r", ["AB"])
    for vid, lane, pos, speed in cars:
        v.add(vid, "r", departLane=str(lane), departPos=str(pos), departSpeed=str(speed))
        v.setLaneChangeMode(vid, 0)
        v.setSpeed(vid, speed)


def test_a_blinker_beyond_the_target_lane_contests_it_and_ours_shows_a_change(wide_backend):
    """Three lanes: a car on lane 2 alongside a car on lane 0 that blinks to its right
    (into lane 1) contests lane 1 for it; not when it blinks left, nor far ahead. Our
    own cars show a change under way (``indicate``) and give the signals back."""
    v = wide_backend.api.vehicle
    wide_backend.api.route.add("r", ["AB"])
    for vid, lane, pos in (("me", 0, 60.0), ("beside", 2, 63.0), ("ahead", 2, 120.0)):
        v.add(vid, "r", departLane=str(lane), departPos=str(pos), departSpeed="0")
        v.setLaneChangeMode(vid, 0)
        v.setSpeed(vid, 0.0)
    wide_backend.step()

    def contested() -> bool:
        wide_backend.refresh()
        return next(n for n in wide_backend.neighbour_lanes("me") if n.side == 1).contested

    assert not contested()
    v.setSignals("ahead", BLINKER[-1])  # far ahead: not alongside
    assert not contested()
    v.setSignals("beside", BLINKER[1])  # to its left: away from lane 1
    assert not contested()
    v.setSignals("beside", BLINKER[-1])  # to its right: into lane 1
    assert contested()
    wide_backend.indicate("beside", -1, waiting=True)  # ours, waiting for its gap: ...
    assert not contested()
    wide_backend.indicate("beside", -1)  # ... not; changing
    assert contested()
    assert not any(n.contested for n in wide_backend.neighbour_lanes("beside"))
    for _ in range(5):  # shown at every step while the change is under way
        wide_backend.indicate("me", 1)
        wide_backend.step()
        assert v.getSignals("me") & BLINKER[1] and not v.getSignals("me") & BLINKER[-1]
    wide_backend.indicate("me", 0)
    wide_backend.step()
    assert not v.getSignals("me") & (BLINKER[1] | BLINKER[-1])


def test_a_car_waiting_ahead_beside_to_change_in_is_let_in(wide_backend):
    """Three lanes: a car standing ahead on lane 0 that blinks to its left (into lane 1)
    is the leader of a car on lane 1 that can stop behind it braking no harder than
    COOPERATE_DECEL, at the gap to its rear; not while it blinks the other way, both ways
    (hazard lights) or not at all, nor for a car too near at 12 m/s to stop behind it so,
    nor once it drives off."""
    v = wide_backend.api.vehicle
    _add_on_ab(wide_backend, (("me", 1, 40.0, 0.0), ("fast", 1, 55.0, 12.0),
                              ("waiting", 0, 70.0, 0.0)))
    wide_backend.step()

    def leader(vid: str) -> tuple[str, float]:
        wide_backend.refresh()
        sur = wide_backend.surroundings(vid, 100.0)
        return sur.leader_id, sur.leader_gap

    fast_gap = 70.0 - 5.0 - v.getLanePosition("fast")  # 10 m, it needs 48 m at 12 m/s
    assert leader("me")[0] == "fast" and leader("fast") == ("", math.inf)
    v.setSignals("waiting", BLINKER[-1])  # to its right: away from lane 1
    assert leader("fast") == ("", math.inf)
    v.setSignals("waiting", BLINKER[1])  # into lane 1
    assert leader("fast") == ("", math.inf) and fast_gap < 12.0 ** 2 / (2 * COOPERATE_DECEL)
    v.remove("fast")
    wide_backend.step()
    v.setSignals("waiting", BLINKER[1])
    found, gap = leader("me")
    assert found == "waiting" and gap == pytest.approx(70.0 - 5.0 - 40.0, abs=0.01)
    v.setSignals("waiting", 0)
    assert leader("me") == ("", math.inf)
    v.setSignals("waiting", BLINKER[1] | BLINKER[-1])  # SUMO's hazard lights at a stop
    assert leader("me") == ("", math.inf)
    v.setSignals("waiting", BLINKER[1])
    v.setSpeed("waiting", 10.0)
    for _ in range(10):
        wide_backend.step()
        v.setSignals("waiting", BLINKER[1])
    assert v.getSpeed("waiting") >= COOPERATE_SPEED and leader("me") == ("", math.inf)


def test_a_car_of_ours_changing_in_beyond_a_car_beside_is_a_leader(wide_backend):
    """Three lanes: a car on lane 1 at 12 m/s; ahead on lane 0 a car keeping its lane
    (getNeighbors' nearest there) and beyond it one of ours (``indicate``) changing into
    lane 1 with its body within CHANGE_UNDER_WAY of the line: that one is the leader (it
    was not, behind the car between: seed 5's bg766 into bg347); nor is it while it only
    waits for its gap, or once its change is over."""
    v = wide_backend.api.vehicle
    _add_on_ab(wide_backend, (("fast", 1, 30.0, 12.0), ("between", 0, 45.0, 3.0),
                              ("changing", 0, 80.0, 3.0)))
    wide_backend.step()
    (x0, y0), (x1, y1) = wide_backend.api.lane.getShape("AB_0")[:2]
    heading = math.atan2(y1 - y0, x1 - x0)
    offset = -CHANGE_UNDER_WAY + 0.05 + 0.5 * float(wide_backend.api.lane.getWidth("AB_0")) \
        - 0.5 * float(v.getWidth("changing"))
    x, y = v.getPosition("changing")
    v.moveToXY("changing", "AB", 0, x - offset * math.sin(heading),
               y + offset * math.cos(heading), v.getAngle("changing"), keepRoute=2)

    def leader(side: int, waiting: bool = False) -> str:
        wide_backend.indicate("changing", side, waiting)
        wide_backend.step()
        wide_backend.refresh()
        return wide_backend.surroundings("fast", 100.0).leader_id

    assert leader(1) == "changing"
    assert v.getLateralLanePosition("changing") == pytest.approx(offset, abs=0.05)
    assert leader(1, waiting=True) == ""
    assert leader(0) == ""


def test_a_car_ahead_beside_that_has_begun_to_change_in_is_a_leader(wide_backend):
    """Three lanes: a car ahead on lane 0 at 3 m/s (too fast to be let in) blinking into
    lane 1 is no leader of a car 10 m behind on lane 1 at 12 m/s while it keeps to its
    lane's centre; with its body within CHANGE_UNDER_WAY of the line it is, and without
    the blinker it is not until its body is INTRUSION over the line."""
    v = wide_backend.api.vehicle
    _add_on_ab(wide_backend, (("fast", 1, 55.0, 12.0), ("changing", 0, 70.0, 3.0)))
    wide_backend.step()
    (x0, y0), (x1, y1) = wide_backend.api.lane.getShape("AB_0")[:2]
    heading = math.atan2(y1 - y0, x1 - x0)

    def leader(over: float, blinks: bool) -> str:
        """SUMO's "fast" leader with "changing" placed ``over`` m over the line."""
        offset = over + 0.5 * float(wide_backend.api.lane.getWidth("AB_0")) \
            - 0.5 * float(v.getWidth("changing"))
        x, y = v.getPosition("changing")
        v.moveToXY("changing", "AB", 0, x - offset * math.sin(heading),
                   y + offset * math.cos(heading) - v.getLateralLanePosition("changing")
                   * math.cos(heading), v.getAngle("changing"), keepRoute=2)
        wide_backend.step()
        assert v.getLateralLanePosition("changing") == pytest.approx(offset, abs=0.02)
        v.setSignals("changing", BLINKER[1] if blinks else 0)
        wide_backend.refresh()
        return wide_backend.surroundings("fast", 100.0).leader_id

    assert leader(-0.7, True) == ""
    assert leader(-CHANGE_UNDER_WAY + 0.05, False) == ""
    assert leader(-CHANGE_UNDER_WAY + 0.05, True) == "changing"
    assert leader(INTRUSION + 0.05, False) == "changing"


@pytest.mark.parametrize("gap", [-3.0, 0.0, 15.0])
def test_a_follower_beside_is_dropped_behind_by_its_whole_length_and_gap(gap):
    """The ego's front bumper (rear at 0, 4.6 m long) to the rear bumper of a 5 m car
    whose front bumper is ``gap`` m behind the ego's rear: behind it, however far."""
    follower_rear = -gap - 5.0
    assert gap_behind_follower(gap, 4.6, 5.0) == pytest.approx(follower_rear - 4.6)
    assert gap_behind_follower(gap, 4.6, 5.0) < 0.0


def test_a_follower_may_make_the_car_drop_back_only_while_it_would_stop_in_its_lane():
    """``EgoDriver._stops_in_lane`` on a change from lane 0 (y = 0) to lane 1 that begins at
    x = 100 m (a 30 m blend, 1.8 m wide car, front bumper 1.5 m ahead of the CoG, 3 m/s^2):
    standing before the move, or slow enough to stop before the body reaches the line, it
    would; fast enough that braking carries the body over the line, it would not (it then
    drives on across, as braked it crept over the line into the follower's way); no change
    coming: yes."""
    from types import SimpleNamespace

    from sumo_lpv.ego import EgoDriver
    from sumo_lpv.sumo.backend import Surroundings

    path = changed_path(_path(_line(0.0, 0)), 100.0, 30.0, _line(LANE_WIDTH, 1),
                        smoothing=2.0, max_curvature=0.15)
    lane = SimpleNamespace(getShape=lambda: [(0.0, 0.0), (300.0, 0.0)],
                           getWidth=lambda: LANE_WIDTH)
    car = SimpleNamespace(_change_side=1, sur=Surroundings("E", 0, 0.0, "", math.inf, 0.0),
                          path=path, s=0.0, front=1.5, width=1.8, plant=None,
                          planner_config=SimpleNamespace(max_decel=3.0), _lane_lines={},
                          _net=SimpleNamespace(getLane=lambda lane_id: lane))
    car._lane_line = lambda lane_id: EgoDriver._lane_line(car, lane_id)  # type: ignore[arg-type]

    def stops(s: float, speed: float, side: int = 1) -> bool:
        car.s, car._change_side = s, side
        car.plant = SimpleNamespace(x=np.array([s, 0.0, 0.0, speed]))
        return EgoDriver._stops_in_lane(car)  # type: ignore[arg-type]

    # the blend starts 4 m on (twice the smoothing); the body reaches the line 0.7 m across:
    # the front bumper at x = 104 + 30 / pi * acos(1 - 0.7 / 1.6) = 113.3 m
    assert stops(90.0, 0.0) and stops(100.0, 3.0)  # the front stops at 103.0 m
    assert stops(100.0, 7.0)  # at 109.7 m
    assert not stops(100.0, 10.0)  # 16.7 m to stop: the front at 118.2 m
    assert not stops(113.0, 0.0)  # standing with its front at 114.5 m
    assert stops(113.0, 0.0, side=0)


@pytest.mark.parametrize(("behind", "speed", "counts"), [
    (-2.0, 0.0, True),  # alongside: always dropped behind
    (1.5, 0.0, True),  # standing within its minimum gap (2.5 m) of the rear
    (3.0, 0.0, False),  # standing beyond it: the change may be made in front of it
    (5.0, 3.0, True),  # 3 m/s within its minimum gap and FOLLOWER_WINDOW s at its speed
    (9.0, 3.0, False),  # ... beyond them
])
def test_a_follower_on_the_target_lane_counts_within_its_gap_and_window_only(
        wide_backend, behind, speed, counts):
    """A car on AB_1 whose front is ``behind`` m behind the rear of "me" on AB_0 (it
    changing left, while it could still stop in its lane) is dropped behind (a negative
    side gap) within its minimum gap plus FOLLOWER_WINDOW s at its speed only. With that
    window at 1 m/s at least, a car standing 3 m behind counted, and two fleet cars
    swapping lanes each stood for the other (penetration study, share 1.0, density 120,
    seed 2, R4e0)."""
    v = wide_backend.api.vehicle
    wide_backend.api.route.add("r", ["AB"])
    v.add("me", "r", departLane="0", departPos="60", departSpeed="0")
    pos = 60.0 - v.getLength("me") - behind  # m, the follower's front
    v.add("other", "r", departLane="1", departPos=str(pos), departSpeed=str(speed))
    for vid, target in (("me", 0.0), ("other", speed)):
        v.setLaneChangeMode(vid, 0)
        v.setSpeedMode(vid, 0)
        v.setSpeed(vid, target)
    wide_backend.step()
    assert v.getLanePosition("other") == pytest.approx(pos, abs=1e-6)  # as inserted
    side_gap = wide_backend.surroundings("me", 100.0, change_side=1, followers=True).side_gap
    assert (side_gap < 0.0) is counts
    if counts:
        assert side_gap == pytest.approx(-(behind + 2 * v.getLength("me")), abs=1e-6)


def test_a_car_ahead_with_its_body_over_the_line_into_the_lane_is_a_leader(wide_backend):
    """SUMO has a car on one lane only: one standing on AB_1 with its body 0.3 m over the
    line into AB_0 is the leader of a car on AB_0 behind it (the gap from bumper to
    bumper), not when it stands in its lane's centre, nor over the line on its other side,
    nor beyond the look-ahead."""
    import math

    v, lane = wide_backend.api.vehicle, wide_backend.api.lane
    wide_backend.api.route.add("r", ["AB"])
    for vid, index, pos in (("me", 0, 40.0), ("across", 1, 70.0)):
        v.add(vid, "r", departLane=str(index), departPos=str(pos), departSpeed="0")
        v.setLaneChangeMode(vid, 0)
        v.setSpeed(vid, 0.0)
    wide_backend.step()
    (x0, y0), (x1, y1) = lane.getShape("AB_1")[:2]
    heading = math.atan2(y1 - y0, x1 - x0)
    fx, fy = v.getPosition("across")

    def leader_with_offset(offset: float, look_ahead: float = 100.0):
        """The leader of "me" with "across" placed ``offset`` m left of AB_1's centre."""
        v.moveToXY("across", "AB", 1, fx - offset * math.sin(heading),
                   fy + offset * math.cos(heading), v.getAngle("across"), 2)
        wide_backend.step()
        assert v.getLaneID("across") == "AB_1"
        sur = wide_backend.surroundings("me", look_ahead)
        return sur.leader_id, sur.leader_gap

    width = v.getWidth("across")
    over = 0.5 * lane.getWidth("AB_1") - 0.5 * width + 0.3  # m right of the centre
    found, gap = leader_with_offset(-over)
    assert found == "across"
    assert gap == pytest.approx(70.0 - v.getLength("across") - 40.0, abs=0.1)
    assert leader_with_offset(0.0)[0] == ""
    assert leader_with_offset(over)[0] == ""
    assert leader_with_offset(-over, look_ahead=20.0)[0] == ""


def test_from_inside_a_junction_a_car_beyond_it_with_its_body_over_the_line_is_a_leader(
        tmp_path):
    """On swap_lanes, "me" in the junction B from AB_0 to BC_0 and a car standing at the
    start of BC_1 with its body 0.3 m over the line into BC_0: it is the leader (the gap
    from the front bumper to its rear), not when it stands in its lane's centre (from
    inside a junction, getNeighbors finds no car beside)."""
    import math

    import sumo_networks

    backend = ApiBackend("libsumo")
    backend.start(["-n", str(sumo_networks.swap_lanes(tmp_path / "net")), "--step-length",
                   "0.1", "--no-step-log", "--no-warnings"])
    try:
        v, lane = backend.api.vehicle, backend.api.lane
        backend.api.route.add("r", ["AB", "BC"])
        backend.api.route.add("rc", ["BC"])
        v.add("across", "rc", departLane="1", departPos="15", departSpeed="0")
        v.add("me", "r", departLane="0", departPos=str(lane.getLength("AB_0") - 3.0),
              departSpeed="4")
        for vid, speed in (("across", 0.0), ("me", 4.0)):
            v.setLaneChangeMode(vid, 0)
            v.setSpeedMode(vid, 0)
            v.setSpeed(vid, speed)
        backend.step()
        (x0, y0), (x1, y1) = lane.getShape("BC_1")[:2]
        heading = math.atan2(y1 - y0, x1 - x0)
        fx, fy = v.getPosition("across")
        width = v.getWidth("across")
        over = 0.5 * lane.getWidth("BC_1") - 0.5 * width + 0.3  # m right of the centre
        (ax, ay), (bx, by) = lane.getShape("AB_0")[-2:]
        ab = math.hypot(bx - ax, by - ay)
        before_b = (bx - 2.0 * (bx - ax) / ab, by - 2.0 * (by - ay) / ab)  # 2 m before B
        for offset, leader in ((-over, "across"), (0.0, "")):
            v.moveToXY("across", "BC", 1, fx - offset * math.sin(heading),
                       fy + offset * math.cos(heading), v.getAngle("across"), 2)
            v.moveToXY("me", "AB", 0, *before_b, v.getAngle("me"), 1)
            for _ in range(30):
                backend.step()
                if v.getLaneID("me").startswith(":"):
                    break
            assert v.getLaneID("me").startswith(":") and v.getLaneID("across") == "BC_1"
            sur = backend.surroundings("me", 100.0)
            assert sur.leader_id == leader
            if leader:
                to_bc = lane.getLength(v.getLaneID("me")) - v.getLanePosition("me")
                rear = v.getLanePosition("across") - v.getLength("across")
                assert sur.leader_gap == pytest.approx(to_bc + rear, abs=0.1)
    finally:
        backend.close()


@pytest.mark.parametrize("through", [{0: 0.0}, {0: 0.0, 1: 1.0}])
def test_never_to_a_lane_off_the_route_nor_one_needing_more_changes_past_a_moving_leader(
        through):
    chooser = LaneChooser()
    assert all(chooser.choose(t, _own(leader_speed=2.0), [_free_left()], through, 0) is None
               for t in np.arange(0.0, 2 * DETOUR_DWELL, 0.1))


def test_past_a_standing_leader_a_lane_needing_a_change_back_after_the_long_dwell_only():
    chooser = LaneChooser()
    times = np.arange(0.0, DETOUR_DWELL + 0.55, 0.1)
    steps = [chooser.choose(t, _own(), [_free_left()], {0: 0.0, 1: 1.0}, 0) for t in times]
    changed = [t for t, lane in zip(times, steps, strict=True) if lane is not None]
    assert len(changed) == 1 and DETOUR_DWELL - 1e-6 <= changed[0] <= DETOUR_DWELL + 0.15
    # never one needing two more changes
    chooser = LaneChooser()
    assert all(chooser.choose(t, _own(), [_free_left()], {0: 0.0, 1: 2.0}, 0) is None
               for t in times)


def test_the_room_to_swing_out_is_kept_while_the_lane_beside_stands_and_only_if_reachable():
    chooser = LaneChooser()
    chooser.choose(0.0, _own(), [_free_left(30.0, 13.0)], THROUGH, 0)  # gap too short
    assert chooser.wants
    standing = NeighbourLane(1, 1, 8.0, 0.0, math.inf, 0.0)  # the lane beside stands too
    assert chooser.choose(0.1, _own(), [standing], THROUGH, 0) is None and chooser.wants
    assert chooser.choose(0.2, _own(leader_speed=12.0), [], THROUGH, 0) is None
    assert not chooser.wants  # the lane moves again: the room is given up
    # too close to stop SWING_OUT_ROOM behind the leader without braking hard: not kept
    late = LaneChooser()
    late.choose(0.0, _own(speed=10.0, leader_gap=SWING_OUT_ROOM + 20.0), [_free_left()],
                THROUGH, 0)
    assert not late.wants


def test_where_the_room_is_kept_the_ego_can_pull_out_from_a_standstill():
    chooser = LaneChooser()
    kept = _own(speed=0.0, leader_gap=2.5 + SWING_OUT_ROOM)  # stopped with the room kept
    assert [chooser.choose(t, kept, [_free_left()], THROUGH, 0)
            for t in np.arange(0.0, DWELL + 0.05, 0.1)][-1] == 1
    closer = LaneChooser()  # without the room it could not
    assert all(closer.choose(t, _own(speed=0.0, leader_gap=2.5 + 0.5 * SWING_OUT_ROOM),
                             [_free_left()], THROUGH, 0) is None
               for t in np.arange(0.0, DWELL + 0.05, 0.1))


def _car(to_end: float, speed: float = 0.0) -> LaneVehicle:
    return LaneVehicle("c", to_end, speed, 0.0, 5.0, 1.8, ())


def test_the_room_behind_a_standing_queue_counts_the_cars_on_the_way_there():
    queue = [_car(0.0), _car(7.5), _car(80.0)]  # the last one's rear 15 m from the start
    assert queue_room([], 50.0, queue, 100.0, 2.5) == pytest.approx(15.0)
    ahead = [_car(10.0, 3.0), _car(60.0, 3.0)]  # one ahead of the ego (50 m to the end)
    assert queue_room(ahead, 50.0, queue, 100.0, 2.5) == pytest.approx(7.5)
    assert queue_room([], 50.0, [_car(0.0), _car(80.0, 1.0)], 100.0, 2.5) == math.inf
    assert queue_room([], 50.0, [], 100.0, 2.5) == math.inf


def test_the_gap_to_a_standing_queue_counts_the_moving_cars_that_join_it():
    ego_at = 80.0  # m from the lane's end
    lane = [_car(0.0), _car(7.5), _car(40.0, 6.0), _car(ego_at, 8.0), _car(95.0, 8.0)]
    # the queue's last car's rear 17.5 m from the end, the car at 40 m joins it first
    assert queue_gap(lane, ego_at, 2.5) == pytest.approx(80.0 - 12.5 - 7.5)
    assert queue_gap([_car(10.0, 3.0), _car(ego_at)], ego_at, 2.5) == math.inf
    free = Own(8.0, 8.33, 30.0, 8.0, math.inf, 2.5)  # a moving leader, no queue
    assert not queued(free)
    assert queued(free._replace(queue_gap=35.0))  # within the look-ahead (40 m)
    assert not queued(free._replace(queue_gap=35.0, stop_distance=20.0))  # a red before it
    fast = Own(13.89, 13.89, 80.0, 13.0, math.inf, 2.5)  # look-ahead 55.6 m
    # seen from where the room can still be kept, though beyond the look-ahead
    assert queued(fast._replace(queue_gap=70.0)) and not queued(fast._replace(queue_gap=90.0))


def test_waiting_for_a_planned_change_has_its_own_reason():
    far = math.inf
    assert waiting_for(far, 0.0, far, "", 3.0, 3.0) == LANE_GAP
    assert waiting_for(far, 0.0, far, "", 3.0) == FOE  # a junction's stop
    assert waiting_for(far, 0.0, far, "", 3.0, 9.0) == FOE  # the junction's is nearer


def test_the_lane_plan_and_the_tactical_changes_agree_on_which_edges_are_long_enough():
    """``network.CHANGE_ROOM`` (the plan's poor-change cost) and ``LanePlan``'s rule for a
    planned change made on gaps (HOLD_MIN before the fixed move, a change's length after
    its wait) pick the same edges: an edge they disagree on would get its change where the
    plan did not mean it to be. Also for a change to the left, whose fixed move begins
    later on edges under 68 m, SWAP_STAGGER after where the right-changer waits, and ends
    where the centred one does."""
    for length in np.arange(10.0, 150.0, 0.25):
        for leftward in (False, True):
            start = _change_span(length, leftward)[0]
            waits = (start >= HOLD_MIN and length - (start - HOLD_MARGIN)
                     >= MIN_CHANGE_LENGTH + EDGE_MARGIN + HOLD_MARGIN)
            assert waits == (length >= CHANGE_ROOM - 1e-9), (length, leftward)
        if length >= CHANGE_ROOM:
            (right, change), (left, left_change) = (_change_span(length),
                                                    _change_span(length, True))
            assert left - max(right - SWAP_STAGGER, HOLD_MIN) >= SWAP_STAGGER - 1e-9
            assert left + left_change == pytest.approx(right + change)


def test_before_a_full_continuation_a_lane_needing_a_change_back_after_the_short_dwell():
    free_road = Own(8.0, 13.89, math.inf, 0.0, math.inf, 2.5, edge_left=200.0)  # not slow
    through = {0: 0.0, 1: 1.0}
    chooser = LaneChooser()
    times = np.arange(0.0, DWELL + 0.55, 0.1)
    steps = [chooser.choose(t, free_road, [_free_left()], through, 0, frozenset({0}))
             for t in times]
    changed = [t for t, lane in zip(times, steps, strict=True) if lane is not None]
    assert len(changed) == 1 and DWELL - 1e-6 <= changed[0] <= DWELL + 0.15
    both = LaneChooser()  # the lane beside leads into a full lane as well: no change
    assert all(both.choose(t, free_road, [_free_left()], through, 0, frozenset({0, 1}))
               is None for t in times)
    assert FULL_ROOM > 2.5 + SWING_OUT_ROOM + 3.0  # the ego, its gap and its room fit


def test_no_change_for_a_leader_moving_near_the_limit_or_too_close_to_swing_out():
    chooser = LaneChooser()
    fast = [chooser.choose(t, _own(leader_speed=12.0), [_free_left()], THROUGH, 0)
            for t in np.arange(0.0, 5.0, 0.1)]
    tight = [chooser.choose(t, _own(speed=0.0, leader_gap=5.0), [_free_left()], THROUGH, 0)
             for t in np.arange(0.0, 5.0, 0.1)]
    assert fast == [None] * len(fast) and tight == [None] * len(tight)


BLOCKER = ('<vehicle id="broken" route="r" depart="0" departPos="150" departLane="1">'
           '<stop lane="AB_1" endPos="160" duration="10000"/></vehicle>\n')
# fast cars on the free lane that keep their lane (SUMO's lane-change model off for them)
FAST = ('<vType id="fast" maxSpeed="13.89" lcStrategic="0" lcSpeedGain="0" lcKeepRight="0" '
        'lcCooperative="0"/>\n' + "".join(
            f'<vehicle id="fast{t}" type="fast" depart="{t}" departLane="0" '
            f'departSpeed="max"><route edges="AB BC"/></vehicle>\n' for t in (6, 8, 10)))


def _blocked_run(nets, tmp_path, traffic: str) -> dict:
    """The ego on AB BC (its plan: lane 1) with a car stopped on AB_1 at 160 m."""
    routes = tmp_path / "blocked.rou.xml"
    routes.write_text(f'<routes>\n<route id="r" edges="AB BC"/>\n{traffic}</routes>\n')
    scenario = load_scenario(nets["straight"], {
        "output": {"plots": False}, "density": 0.0, "duration": 150.0, "stuck_after": 30.0,
        "routes": [str(routes)], "ego": {"route": ["AB", "BC"]}})
    return execute(scenario, tmp_path / "run").summary


def test_a_lane_blocked_by_a_stopped_car_is_left_for_the_free_one_and_passed(nets, tmp_path):
    summary = _blocked_run(nets, tmp_path, BLOCKER)
    assert summary["status"] == "completed" and summary["collisions"] == 0
    assert summary["speed_lane_changes"] == 1 and summary["lane_changes"] == 1
    assert summary["no_lane_steps"] == 0 and summary["rmse_lat_m"] < 0.05


def test_with_fast_followers_on_the_free_lane_the_ego_waits_for_the_gap(nets, tmp_path):
    summary = _blocked_run(nets, tmp_path, BLOCKER + FAST)
    assert summary["status"] == "completed" and summary["collisions"] == 0
    assert summary["speed_lane_changes"] == 1
    trips = {t.get("id"): t for t in ET.parse(tmp_path / "run" / "tripinfo.xml").getroot()}
    for car in ("fast6", "fast8", "fast10"):  # none of them had to slow down for the ego
        assert float(trips[car].get("timeLoss")) < 0.5, car
    assert summary["ssm_serious_conflicts"] == 0


def test_a_fleet_vehicle_leaves_a_lane_blocked_by_a_stopped_car_and_passes(nets, tmp_path):
    """A fleet vehicle has the ego's lane plan: inserted on AB_1 ahead of the ego and
    behind the blocker (the fleet of one takes the first car there when the fleet starts,
    with the ego), it changes to the free lane, passes and finishes its route."""
    routes = tmp_path / "fleet.rou.xml"
    routes.write_text('<routes>\n<route id="r" edges="AB BC"/>\n'
                      '<vehicle id="auto" route="r" depart="0" departPos="40" '
                      'departLane="1"/>\n'
                      + BLOCKER.replace('depart="0"', 'depart="1"') + '</routes>\n')
    scenario = load_scenario(nets["straight"], {
        "output": {"plots": False}, "density": 0.0, "duration": 150.0, "fleet": {"count": 1},
        "routes": [str(routes)], "ego": {"route": ["AB", "BC"]}})
    summary = execute(scenario, tmp_path / "run").summary
    vehicles = pd.read_csv(tmp_path / "run" / "fleet_vehicles.csv")
    assert list(vehicles["vehicle_id"]) == ["auto"]
    auto = vehicles.iloc[0]
    assert auto["left_because"] == "finished" and auto["lane_changes"] == 1
    assert summary["fleet_collisions"] == 0 and summary["collisions"] == 0
    assert summary["fleet_lane_changes"] == 1 and auto["rmse_lat_m"] < 0.05


@pytest.fixture(scope="module")
def left_turn(tmp_path_factory):
    import sumo_networks

    return sumo_networks.left_turn_lane(tmp_path_factory.mktemp("left_turn_lane"))


# a queue on AB_1 that never moves (as behind a gridlocked left turn), 3 cars up to 235 m
QUEUE = "".join(f'<vehicle id="q{i}" route="ab" depart="0" departPos="{p}" departLane="1">'
                f'<stop lane="AB_1" endPos="{p}" duration="10000"/></vehicle>\n'
                for i, p in enumerate((235, 227, 219)))
# cars flowing past on lane 0, straight on at C, keeping their lane, one every 8 s
FLOW = ('<vType id="flow" maxSpeed="8" lcStrategic="0" lcSpeedGain="0" lcKeepRight="0" '
        'lcCooperative="0"/>\n' + "".join(
            f'<vehicle id="f{t}" type="flow" route="ae" depart="{t}" departLane="0" '
            f'departSpeed="max"/>\n' for t in range(0, 120, 8)))


def _beside_the_queue(left_turn, tmp_path, others: str) -> dict:
    """The summary of the ego's run on AB, BC, CD (its plan: lane 1 for the left turn at C)
    past QUEUE on AB_1, with the vehicles ``others`` too (run folder ``tmp_path/run``)."""
    routes = tmp_path / "queue.rou.xml"
    routes.write_text('<routes>\n<route id="ab" edges="AB BC CE"/>\n'
                      f'<route id="ae" edges="AB BC CE"/>\n{QUEUE}{others}</routes>\n')
    scenario = load_scenario(left_turn, {
        "output": {"plots": False}, "density": 0.0, "duration": 150.0, "stuck_after": 40.0,
        "routes": [str(routes)], "ego": {"route": ["AB", "BC", "CD"], "depart": 10.0}})
    return execute(scenario, tmp_path / "run").summary


def test_past_a_queue_that_never_moves_the_ego_changes_into_the_flow_and_back(left_turn,
                                                                              tmp_path):
    """The ego's plan is lane 1 all along (the left turn at C needs it); lane 1 of AB holds
    a standing queue, lane 0 flows: the ego keeps room behind the queue, pulls out into a
    gap of the flow, passes, changes back on BC and turns left."""
    summary = _beside_the_queue(left_turn, tmp_path, FLOW)
    assert summary["status"] == "completed" and summary["collisions"] == 0
    assert summary["speed_lane_changes"] == 1 and summary["lane_changes"] == 2  # out, back
    assert summary["ssm_serious_conflicts"] == 0 and summary["rmse_lat_m"] < 0.05


# a car ahead of the ego on AB_1 that drives up to the queue and stays behind it
FOLLOWED = ('<vehicle id="ahead" route="ae" depart="6" departLane="1" departSpeed="max">'
            '<stop lane="AB_1" endPos="211.5" duration="10000"/></vehicle>\n')


def test_a_queue_beyond_a_moving_leader_is_seen_and_the_room_kept_to_pull_out(left_turn,
                                                                              tmp_path):
    """The ego (its plan: lane 1 of AB and BC for the left turn at C) follows a moving car
    into a queue on AB_1 that never moves; lane 0 is free. Seeing only its leader, the
    ego stood close behind it once that one had stopped and could not pull out any more
    (barcelona_grid, density 120, seed 6, C1s3: stuck). It keeps the room from where it
    sees the standing queue beyond its leader, pulls out, passes and turns left."""
    summary = _beside_the_queue(left_turn, tmp_path, FOLLOWED)
    assert summary["status"] == "completed" and summary["collisions"] == 0
    assert summary["speed_lane_changes"] == 1 and summary["ssm_serious_conflicts"] == 0
    log = pd.read_csv(tmp_path / "run" / "trajectory.csv")
    lane1 = -LANE_WIDTH / 2  # y [m] of AB_1's centre
    behind = log[(log.leader_id == "ahead") & ((log.y_m - lane1).abs() < 0.2)]
    # in its lane behind that car, never closer than the room a change from a standstill
    # needs (``gaps_allow``: 0.75 of 15 m beyond the standing gap)
    assert behind.leader_gap_m.min() > 2.5 + 0.75 * 15.0


# a queue that never moves on BC_1 from 5 m after its start
FULL = "".join(f'<vehicle id="q{i}" route="bc" depart="0" departPos="{p}" departLane="1">'
               f'<stop lane="BC_1" endPos="{p}" duration="10000"/></vehicle>\n'
               for i, p in enumerate((10.0, 17.5, 25.0, 32.5, 40.0)))


def test_a_lane_leading_into_a_full_standing_queue_is_left_before_the_junction(nets,
                                                                               tmp_path):
    """The ego's plan is lane 1 of AB and BC; BC_1 is full of standing cars from its start:
    the ego changes to lane 0 on AB, before it could be caught behind the queue with no
    room to pull out, and completes on BC_0."""
    routes = tmp_path / "full.rou.xml"
    routes.write_text(f'<routes>\n<route id="bc" edges="BC"/>\n{FULL}</routes>\n')
    scenario = load_scenario(nets["straight"], {
        "output": {"plots": False}, "density": 0.0, "duration": 100.0, "stuck_after": 30.0,
        "routes": [str(routes)], "ego": {"route": ["AB", "BC"]}})
    summary = execute(scenario, tmp_path / "run").summary
    assert summary["status"] == "completed" and summary["collisions"] == 0
    assert summary["speed_lane_changes"] == 1 and summary["lane_changes"] == 1
    assert summary["rmse_lat_m"] < 0.05


# a vType of 5 m cars that never change lane ({0}: its ID)
_LANE_KEEPER = ('<vType id="{0}" length="5" maxSpeed="13.89" accel="2" lcStrategic="0" '
                'lcSpeedGain="0" lcKeepRight="0" lcCooperative="0"/>')


def _drive_abcd(net, cars: str, tmp_path) -> tuple[dict, pd.DataFrame]:
    """The ego along AB, BC, CD of ``net`` for 80 s among ``cars`` (route file elements):
    its summary and trajectory."""
    routes = tmp_path / "cars.rou.xml"
    routes.write_text(f"<routes>\n{cars}</routes>\n")
    scenario = load_scenario(net, {
        "output": {"plots": False}, "density": 0.0, "duration": 80.0, "stuck_after": 30.0,
        "routes": [str(routes)], "ego": {"route": ["AB", "BC", "CD"]}})
    summary = execute(scenario, tmp_path / "run").summary
    return summary, pd.read_csv(tmp_path / "run" / "trajectory.csv")


def _alongside(first: int) -> str:
    """Three cars on the bus lane AB_1, on into BC_1 and left at C, that keep their lane:
    one each second from ``first`` s, at the speed limit."""
    return (_LANE_KEEPER.format("alongside").replace("<vType ", '<vType vClass="bus" ')
            + "\n" + "".join(
                f'<vehicle id="beside{t}" type="alongside" depart="{t}" departLane="1" '
                f'departSpeed="max"><route edges="AB BC CD"/></vehicle>\n'
                for t in range(first, first + 3)))


# 3 s: alongside where the ego would be at full speed (it needs ~15 s on AB), as with the
# plan's fixed move (main before: a collision); 9 s: alongside where it waits
@pytest.mark.parametrize("first", [3, 9])
def test_a_planned_change_with_cars_alongside_on_the_target_lane_is_made_behind_them(
        tmp_path, first):
    """The ego's plan changes from lane 0 to lane 1 on the 60 m BC for the left turn at C;
    cars on the bus lane beside it come alongside as it gets there. The ego keeps its lane
    and waits for the gap (``LanePlan.wait_at``): no collision, the change behind the last
    of them, the turn made."""
    import sumo_networks

    summary, log = _drive_abcd(
        sumo_networks.turn_lane_beside_bus_lane(tmp_path / "net"), _alongside(first), tmp_path)
    assert summary["status"] == "completed" and summary["collisions"] == 0
    assert summary["lane_changes"] == 1 and summary["ssm_serious_conflicts"] == 0
    changed = log[(log.edge == "BC") & (log.lane == 1)].iloc[0]
    # the first row on the target lane: behind the last car beside it, at a safe gap
    assert changed.leader_id == f"beside{first + 2}" and changed.leader_gap_m > 2.5
    assert (log.edge == "CD").any()


def test_the_lane_plan_changes_one_lane_per_edge_on_edges_long_enough_to_wait_on(tmp_path):
    """Two changes needed for the left turn at X, the last edge 12 m long: one on each
    150 m edge, none on the short one (staying as long as possible, both came on it)."""
    import sumo_networks

    net = read_net(sumo_networks.left_turn_after_chamfer(tmp_path / "net"))
    route = ["AB", "BC", "CX", "XD"]
    assert choose_lanes(net, route, first_lane=0) == [(0, 1), (1, 2), (2, 2), (0, 0)]
    # as many changes as before: the speed changes' bookkeeping (``SAME_PLAN``) holds
    assert through_lanes(net, route) == pytest.approx({1: 1.0, 2: 0.0}, abs=SAME_PLAN / 5)


def test_the_lane_plan_enters_a_shared_lane_on_a_short_edge_from_the_edge_before(tmp_path):
    """On shared_lanes with a 20 m BC whose lane 1 (the left turn's to CD) SUMO's bidi edges
    share with CB: the change is made on AB, where it is made on gaps, and BC is entered
    on lane 1; a fixed move on BC would be blind to the cars coming on along that lane."""
    import sumo_networks

    net = read_net(sumo_networks.shared_lanes(tmp_path / "net", short=True))
    assert net.getEdge("BC").getBidi() is not None
    assert choose_lanes(net, ["AB", "BC", "CD"], first_lane=0) == [(0, 1), (1, 1), (0, 0)]


def test_the_planned_change_is_waited_for_before_the_fixed_move_only_on_its_first_lane(
        tmp_path):
    """On turn_lane_beside_bus_lane the plan's change 0 -> 1 lies on BC: the ego, still on
    AB, sees where to wait (on BC, before the path leaves lane 0); on BC_0 the change is
    pending, also where SUMO maps it onto BC_1 before it changed; past the place, neither
    (the fixed move is driven on)."""
    import sumo_networks

    from sumo_lpv.config import PlannerConfig
    from sumo_lpv.ego import path_shaping, reference_path
    from sumo_lpv.lane_change import HOLD_MARGIN, LanePlan
    from sumo_lpv.vehicle import VehicleParams

    net = read_net(sumo_networks.turn_lane_beside_bus_lane(tmp_path / "net"))
    route = ["AB", "BC", "CD"]
    params, planner = VehicleParams(), PlannerConfig()
    path = reference_path(net, route, params, planner)
    plan = LanePlan(net, route, "passenger", *path_shaping(params, planner))
    s_bc = next(s for s in np.arange(0.0, path.length, 0.25) if path.label(s)[0] == "BC")
    wait = plan.wait_at(path, 100.0, 100.0, "AB", 0)
    assert s_bc + 4.0 <= wait <= s_bc + 15.0  # a few metres into BC
    y = path.path.at(wait + HOLD_MARGIN)[1]
    lane0 = np.asarray(net.getEdge("BC").getLane(0).getShape())
    assert abs(y - lane0[0, 1]) < 0.05  # the path is still on lane 0 there
    assert plan.wait_at(path, 20.0, 50.0, "AB", 0) == math.inf  # beyond the horizon
    assert plan.pending(path, "BC", 0, wait - 1.0) is not None
    assert plan.pending(path, "BC", 1, wait - 1.0) is not None
    assert plan.wait_at(path, wait - 1.0, 100.0, "BC", 1) == wait
    past = wait + 2.0 * HOLD_MARGIN
    assert plan.pending(path, "BC", 0, past) is None
    assert plan.wait_at(path, past, 100.0, "BC", 0) == math.inf


@pytest.mark.parametrize("length", [150.0, 52.0])
def test_two_cars_swapping_lanes_wait_apart_and_both_change(tmp_path, length):
    """On swap_lanes two fleet cars enter side by side, one on each lane, each to turn
    from the other's lane at C: their plans change lane on BC, the right-changer waits
    SWAP_STAGGER before the left-changer. Waiting at the same place, each stood in the
    other's gap until the end of the run; now the left-changer changes ahead, the other
    behind it, and both make their turns without a collision. Also on a BC of 52 m, where
    the right-changer's wait cannot come earlier and the left-changer's comes later (with
    only the former, they stood 2 m apart to the end)."""
    import sumo_networks

    from sumo_lpv.config import PlannerConfig
    from sumo_lpv.ego import path_shaping, reference_path
    from sumo_lpv.lane_change import LanePlan
    from sumo_lpv.vehicle import BodyGeometry, VehicleParams

    net_file = sumo_networks.swap_lanes(tmp_path / "net", length)
    net = read_net(net_file)
    params, planner = VehicleParams(), PlannerConfig()
    waits, long_waits, bc_start = {}, {}, {}
    rear = 5.0 - BodyGeometry().cog_to_front(params)  # CoG to rear of SUMO's 5 m car
    for turn, first_lane in (("CD", 0), ("CF", 1)):
        route = ["AB", "BC", turn]
        path = reference_path(net, route, params, planner, first_lane=first_lane)
        plan = LanePlan(net, route, "passenger", *path_shaping(params, planner), first_lane)
        waits[turn] = plan.wait_at(path, 200.0, 200.0, "AB", first_lane)
        plan = LanePlan(net, route, "passenger", *path_shaping(params, planner), first_lane,
                        rear)
        long_waits[turn] = plan.wait_at(path, 200.0, 200.0, "AB", first_lane)
        bc_start[turn] = next(s for s in np.arange(0.0, path.length, 0.05)
                              if path.label(s)[0] == "BC")
    assert waits["CF"] == pytest.approx(waits["CD"] - SWAP_STAGGER, abs=0.5)
    # a 5 m car waits with its rear off the junction, still a car and a gap apart
    for turn in ("CD", "CF"):
        assert long_waits[turn] - rear >= bc_start[turn] + WAIT_REAR_CLEARANCE - 0.06
        assert long_waits[turn] >= waits[turn]
    assert long_waits["CD"] - long_waits["CF"] >= 5.0 + 2.5

    routes = tmp_path / "swap.rou.xml"
    routes.write_text("<routes>\n" + "".join(
        f'<vehicle id="{name}" depart="0" departLane="{lane}" departSpeed="max">'
        f'<route edges="AB BC {turn}"/></vehicle>\n'
        for name, lane, turn in (("left", 0, "CD"), ("right", 1, "CF"))) + "</routes>\n")
    scenario = load_scenario(net_file, {
        "density": 0.0, "routes": [str(routes)], "duration": 80.0, "fleet": {"count": 2},
        "ego": {"route": ["GH"]}, "output": {"plots": False}})
    summary = execute(scenario, tmp_path / "run").summary
    assert summary["fleet_collisions"] == 0 and summary["fleet_planned_lane_changes"] == 2
    vehicles = pd.read_csv(tmp_path / "run" / "fleet_vehicles.csv").set_index("vehicle_id")
    assert set(vehicles["left_because"]) <= {"finished", "arrived"}
    rows = pd.read_parquet(tmp_path / "run" / "fleet_trajectory.parquet")
    for name, turn in (("left", "CD"), ("right", "CF")):
        assert (rows[rows["vehicle_id"] == name]["edge"] == turn).any()


@pytest.mark.parametrize("length", [150.0, 52.0])
def test_a_car_blinks_for_its_planned_change_where_it_may_begin_it(tmp_path, length):
    """On swap_lanes' BC the blinker shows each planned change (left from lane 0, right
    from lane 1) while the car keeps its first lane up to its wait, but not in BC's
    first START_MARGIN m where the wait lies beyond them (150 m); on the 52 m BC the
    right-changer's wait lies within them, and it blinks from BC's start. None on the
    target lane, past the wait, or on AB."""
    import sumo_networks

    from sumo_lpv.config import PlannerConfig
    from sumo_lpv.ego import path_shaping, reference_path
    from sumo_lpv.lane_change import START_MARGIN, LanePlan
    from sumo_lpv.vehicle import VehicleParams

    net = read_net(sumo_networks.swap_lanes(tmp_path / "net", length))
    params, planner = VehicleParams(), PlannerConfig()
    for turn, first_lane, side in (("CD", 0, 1), ("CF", 1, -1)):
        route = ["AB", "BC", turn]
        path = reference_path(net, route, params, planner, first_lane=first_lane)
        plan = LanePlan(net, route, "passenger", *path_shaping(params, planner), first_lane)
        begin = next(s for s in np.arange(0.0, path.length, 0.05) if path.label(s)[0] == "BC")
        wait = plan.wait_at(path, begin, 200.0, "BC", first_lane)
        target = first_lane + side
        assert plan.waiting_side(path, "AB", first_lane, begin - 5.0) == 0
        early = begin + 1.0
        assert plan.waiting_side(path, "BC", first_lane, early) == (
            side if wait - begin < START_MARGIN else 0)
        if wait - begin > START_MARGIN:
            beyond = begin + START_MARGIN + 0.5  # the plan reads the edge every 0.5 m
            assert plan.waiting_side(path, "BC", first_lane, beyond) == side
        assert plan.waiting_side(path, "BC", first_lane, wait) == side
        assert plan.waiting_side(path, "BC", target, wait) == 0
        assert plan.waiting_side(path, "BC", first_lane, wait + 2.0 * HOLD_MARGIN) == 0


def test_no_change_is_begun_in_the_first_metres_of_an_edge(tmp_path):
    """On left_turn_lane's 250 m AB, a standing leader ahead and lane 1 free: within
    START_MARGIN of AB's start, where SUMO inserts departing cars unseen by a body over
    the line, the ego keeps its lane however long it waits; beyond, it changes after
    the dwell (lane 1 needs a change back: the long one)."""
    import sumo_networks

    from sumo_lpv.config import PlannerConfig
    from sumo_lpv.ego import path_shaping, reference_path
    from sumo_lpv.lane_change import START_MARGIN, LanePlan
    from sumo_lpv.vehicle import VehicleParams

    net = read_net(sumo_networks.left_turn_lane(tmp_path / "net"))
    route = ["AB", "BC", "CE"]
    params, planner = VehicleParams(), PlannerConfig()
    path = reference_path(net, route, params, planner)
    own = Own(8.0, 13.89, 35.0, 0.0, math.inf, 2.5)
    free = NeighbourLane(1, 1, math.inf, 0.0, math.inf, 0.0)

    def changes(s: float) -> list[bool]:
        plan = LanePlan(net, route, "passenger", *path_shaping(params, planner))
        return [plan.change(t, path, s, own, [free], "AB", 0) is not None
                for t in np.arange(0.0, DETOUR_DWELL + 2.0, 0.1)]

    assert not any(changes(0.5 * START_MARGIN))
    assert any(changes(START_MARGIN + 1.0))



def test_the_lanes_two_over_have_their_nearest_leader_and_follower(wide_backend):
    """Three lanes, a car on lane 0: asked for the lanes two over, lane 2 has the nearest
    car ahead (front to its rear) and behind (front to the car's rear) by their places
    along the lane; one alongside is a leader with a negative gap. The lane beside is
    SUMO's getNeighbors' as before, and lanes two over come only when asked for."""
    v = wide_backend.api.vehicle
    wide_backend.api.route.add("r", ["AB"])
    for vid, lane, pos in (("me", 0, 60.0), ("ahead", 2, 90.0), ("far_ahead", 2, 150.0),
                           ("behind", 2, 40.0), ("far_behind", 2, 10.0), ("left", 1, 80.0)):
        v.add(vid, "r", departLane=str(lane), departPos=str(pos), departSpeed="0")
        v.setLaneChangeMode(vid, 0)
        v.setSpeed(vid, 0.0)
    wide_backend.step()
    wide_backend.refresh()
    assert [n.lane_index for n in wide_backend.neighbour_lanes("me")] == [1]
    beside, over = wide_backend.neighbour_lanes("me", 2)
    assert (beside.side, beside.lane_index, over.side, over.lane_index) == (1, 1, 1, 2)
    assert beside.leader_gap == pytest.approx(80.0 - 5.0 - 60.0, abs=0.01)
    assert beside.follower_gap == math.inf
    assert over.leader_gap == pytest.approx(90.0 - 5.0 - 60.0, abs=0.01)
    assert over.follower_gap == pytest.approx(60.0 - 5.0 - 40.0, abs=0.01)
    assert over.follower_top == pytest.approx(float(v.getSpeedFactor("behind")) * float(
        wide_backend.api.lane.getMaxSpeed("AB_2")))
    v.moveTo("ahead", "AB_2", 62.0)  # alongside
    wide_backend.step()
    wide_backend.refresh()
    assert wide_backend.neighbour_lanes("me", 2)[1].leader_gap == pytest.approx(-3.0, abs=0.01)


def test_a_follower_s_top_speed_is_its_own_or_the_lane_s_limit_if_driven_by_us(
        wide_backend):
    """Three lanes of 13.89 m/s: a car behind on lane 1 with a speed factor of 0.8 can
    reach 0.8 of the limit there; one whose type tops out at 8 m/s, 8 m/s; taken control
    of (driven by a planner to the lane's limits), the limit; handed back to SUMO's
    driver, its own again."""
    v = wide_backend.api.vehicle
    _add_on_ab(wide_backend, (("me", 0, 60.0, 0.0), ("behind", 1, 30.0, 0.0)))
    v.setSpeedFactor("behind", 0.8)
    wide_backend.step()
    wide_backend.refresh()
    limit = float(wide_backend.api.lane.getMaxSpeed("AB_1"))
    (left,) = wide_backend.neighbour_lanes("me")
    assert left.follower_top == pytest.approx(0.8 * limit)
    wide_backend.take_control("behind")
    assert wide_backend.neighbour_lanes("me")[0].follower_top == pytest.approx(limit)
    wide_backend.hand_back("behind")
    assert wide_backend.neighbour_lanes("me")[0].follower_top == pytest.approx(0.8 * limit)
    v.add("slow", "r", departLane="1", departPos="45", departSpeed="0")
    v.setMaxSpeed("slow", 8.0)
    v.setSpeed("slow", 0.0)
    wide_backend.step()
    wide_backend.refresh()
    assert wide_backend.neighbour_lanes("me")[0].follower_top == pytest.approx(8.0)


def test_a_car_coming_into_the_lane_two_over_from_the_edge_before_is_its_follower(
        tmp_path):
    """On two_lane_move a car on BC_0 (front 30 m in), one on AB 16 m before its end, whose
    lane leads into BC_2: asked for the lanes two over, BC_2 has that one as its follower,
    its front the rest of AB, the link through B and the car's place on BC from its rear;
    moved onto the link's internal lane, it still is (the rest of the link)."""
    import sumo_networks

    net = sumo_networks.two_lane_move(tmp_path / "net")
    backend = ApiBackend("libsumo")
    backend.start(["-n", str(net), "--step-length", "0.1", "--no-step-log", "--no-warnings"])
    try:
        v = backend.api.vehicle
        backend.api.route.add("bc", ["BC", "CD"])
        backend.api.route.add("ab", ["AB", "BC", "CE"])
        ab = float(backend.api.lane.getLength("AB_0"))
        for vid, route, lane, pos in (("me", "bc", 0, 30.0), ("up", "ab", 0, ab - 16.0)):
            v.add(vid, route, departLane=str(lane), departPos=str(pos), departSpeed="0")
            v.setSpeed(vid, 0.0)
        backend.step()
        backend.refresh()
        link = backend.api.lane.getLinks("AB_0")[0][7]
        over = next(n for n in backend.neighbour_lanes("me", 2) if n.lane_index == 2)
        assert over.follower_gap == pytest.approx(16.0 + link + (30.0 - 5.0), abs=0.05)
        assert over.leader_gap == math.inf
        # in the junction, on the link's internal lane 1 m from its end
        via = backend.api.lane.getLinks("AB_0")[0][4]
        v.moveTo("up", via, float(backend.api.lane.getLength(via)) - 1.0)
        backend.step()
        assert v.getLaneID("up") == via
        over = next(n for n in backend.neighbour_lanes("me", 2) if n.lane_index == 2)
        rest = float(backend.api.lane.getLength(via)) - float(v.getLanePosition("up"))
        assert over.follower_gap == pytest.approx(rest + link - float(
            backend.api.lane.getLength(via)) + (30.0 - 5.0), abs=0.05)
    finally:
        backend.close()


def test_a_car_on_a_link_split_by_an_internal_junction_is_a_follower_two_over(tmp_path):
    """On crossroads with a three-lane CN, the left turn W->C->N into CN_2 waits at an
    internal junction, which splits its link into two internal lanes: a car on CN_0 (front
    30 m in) asks for the lanes two over; a car on that link, on either internal lane or
    on WC before it, is CN_2's follower, its front the rest of its lane, the internal
    lanes after it and the car's place on CN from its rear (the second part of the link
    was left out)."""
    import sumo_networks

    net = sumo_networks.crossroads(tmp_path / "net", minor_lanes=3)
    backend = ApiBackend("libsumo")
    backend.start(["-n", str(net), "--step-length", "0.1", "--no-step-log", "--no-warnings"])
    try:
        v, lanes = backend.api.vehicle, backend.api.lane
        backend.api.route.add("cn", ["CN"])
        backend.api.route.add("wn", ["WC", "CN"])
        first = next(link[4] for link in lanes.getLinks("WC_0") if link[0] == "CN_2")
        second = lanes.getLinks(first)[0][4]
        assert second.startswith(":")  # the link is split
        link = [("WC_0", 2.0), (first, 1.0), (second, 1.0)]  # lane, m before its end
        v.add("me", "cn", departLane="0", departPos="30", departSpeed="0")
        v.setSpeed("me", 0.0)
        v.add("up", "wn", departLane="0", departPos="10", departSpeed="0")
        v.setSpeed("up", 0.0)
        for k, (lane, before_end) in enumerate(link):
            v.moveTo("up", lane, float(lanes.getLength(lane)) - before_end)
            backend.step()
            backend.refresh()
            assert v.getLaneID("up") == lane
            after = sum(float(lanes.getLength(via)) for via, _ in link[k + 1:])
            rest = float(lanes.getLength(lane)) - float(v.getLanePosition("up"))
            over = next(n for n in backend.neighbour_lanes("me", 2) if n.lane_index == 2)
            assert over.follower_gap == pytest.approx(rest + after + (30.0 - 5.0), abs=0.05)
    finally:
        backend.close()


def test_a_car_coming_on_along_a_shared_lane_beside_is_its_standing_leader(tmp_path):
    """On shared_lanes, the ego on BC's lane 0 at 20 m; a car coming towards it at 8 m/s
    on the track of the lane beside (CB's lane 0), 40 m ahead: it is that lane's leader,
    standing ONCOMING_TIME s nearer (getNeighbors does not give it at all), and no change
    into that lane begins; one on the ego's own track (CB's lane 1) is SUMO's leader, at
    its speed, front to front."""
    import sumo_networks

    net = sumo_networks.shared_lanes(tmp_path / "net")
    backend = ApiBackend("libsumo")
    backend.start(["-n", str(net), "--step-length", "0.1", "--no-step-log", "--no-warnings"])
    try:
        v = backend.api.vehicle
        backend.api.route.add("bc", ["BC"])
        backend.api.route.add("cb", ["CB", "BA"])
        length = float(backend.api.lane.getLength("BC_0"))
        for vid, route, lane, pos, speed in (("me", "bc", 0, 20.0, 0.0),
                                             ("same", "cb", 1, length - 120.0, 8.0),
                                             ("beside", "cb", 0, length - 60.0, 8.0)):
            v.add(vid, route, departLane=str(lane), departPos=str(pos), departSpeed=str(speed))
            v.setLaneChangeMode(vid, 0)
            v.setSpeed(vid, speed)
        backend.step()
        backend.refresh()
        sur = backend.surroundings("me", 200.0)
        assert (sur.leader_id, sur.leader_speed) == ("same", 8.0)
        # its gap front to front (getLeader's is its length longer)
        fronts = abs(v.getPosition("same")[0] - v.getPosition("me")[0])
        assert sur.leader_gap == pytest.approx(fronts, abs=0.3)
        (left,) = backend.neighbour_lanes("me")
        assert left.leader_speed == 0.0
        assert left.leader_gap == pytest.approx(40.0 - ONCOMING_TIME * 8.0, abs=1.0)
        assert not gaps_allow(_own(), left, 30.0, 15.0)
    finally:
        backend.close()


def _two_lane_move_plan(tmp_path):
    import sumo_networks

    from sumo_lpv.config import PlannerConfig
    from sumo_lpv.ego import path_shaping, reference_path
    from sumo_lpv.lane_change import LanePlan
    from sumo_lpv.vehicle import VehicleParams

    net = read_net(sumo_networks.two_lane_move(tmp_path / "net"))
    route = ["AB", "BC", "CD"]
    params, planner = VehicleParams(), PlannerConfig()
    path = reference_path(net, route, params, planner)
    return path, LanePlan(net, route, "passenger", *path_shaping(params, planner))


def test_a_planned_change_across_two_lanes_is_made_when_both_lanes_allow(tmp_path):
    """On two_lane_move's 150 m BC the plan crosses from lane 2 to lane 0: a planned
    change to wait for, across lanes 1 and 0; not made while a fast car comes close behind
    on lane 0 (the far lane) or on lane 1, made when both are free, the path then on lane
    0 before C."""
    path, plan = _two_lane_move_plan(tmp_path)
    begin = next(s for s in np.arange(0.0, path.length, 0.05) if path.label(s)[0] == "BC")
    s = begin + 25.0
    planned = plan.pending(path, "BC", 2, s)
    assert planned is not None and (planned.lane, planned.target) == (2, 0)
    assert list(planned.crossed()) == [1, 0]
    assert begin + 25.0 < planned.wait_at < begin + 60.0
    own = Own(8.0, 13.89, math.inf, 0.0, math.inf, 2.5)
    free = [NeighbourLane(-1, 1, math.inf, 0.0, math.inf, 0.0),
            NeighbourLane(-1, 0, math.inf, 0.0, math.inf, 0.0)]
    for blocked in (0, 1):
        lanes = list(free)
        lanes[blocked] = lanes[blocked]._replace(follower_gap=8.0, follower_speed=13.0)
        assert plan.change(0.0, path, s, own, lanes, "BC", 2) is None
    assert plan.change(0.0, path, s, own, free[:1], "BC", 2) is None  # lane 0 not seen
    changed = plan.change(0.0, path, s, own, free, "BC", 2)
    assert changed is not None and plan.planned_changes == 1
    end = next(s for s in np.arange(path.length, 0.0, -0.05) if changed.label(s)[0] == "BC")
    assert changed.label(end) == ("BC", 0)


# s: the first of three cars on BC_0 comes alongside as the ego crosses lane 1 (main
# before: 16 s, a collision, the fixed move carried the ego into lane 0 in front of one;
# 14 s, a serious SSM conflict)
@pytest.mark.parametrize("first", [14, 16])
def test_a_two_lane_change_is_made_behind_the_cars_on_the_far_lane(tmp_path, first):
    """The ego's route crosses two lanes on two_lane_move's BC for the right turn at C;
    three cars drive on BC's lane 0 at the speed limit, keeping their lane. The ego waits
    in lane 2 until lanes 1 and 0 are free and changes behind the last of them: no
    collision, no serious conflict, the turn made."""
    import sumo_networks

    cars = (f'{_LANE_KEEPER.format("far")}\n' + "".join(
        f'<vehicle id="far{k}" type="far" depart="{first + k}" departLane="0" '
        f'departSpeed="max"><route edges="BC CD"/></vehicle>\n' for k in range(3)))
    summary, log = _drive_abcd(sumo_networks.two_lane_move(tmp_path / "net"), cars, tmp_path)
    assert summary["status"] == "completed" and summary["collisions"] == 0
    assert summary["planned_lane_changes"] == 1 and summary["ssm_serious_conflicts"] == 0
    changed = log[(log.edge == "BC") & (log.lane == 0)].iloc[0]
    assert changed.leader_id == "far2" and changed.leader_gap_m > 2.5
    assert (log.edge == "CD").any()


@pytest.mark.parametrize("heading, bidi, gap, speed", [
    (45.0, "-E_1", 30.0 + 2.5 - 5.0 - ONCOMING_TIME * 6.0, 0.0),  # coming on
    (225.0, "-E_1", 30.0 + 2.5, 6.0),  # the same way
    (45.0, "", 30.0 + 2.5, 6.0)])  # no shared lane
def test_a_leader_beside_coming_on_along_a_shared_lane_stands_where_it_will_be(
        heading, bidi, gap, speed):
    """getNeighbors gave Berlin's car 22, coming towards the ego along the shared lane 2
    (on the twin of the next edge's lane), as that lane's leader at its speed (seed 3): a
    leader beside heading the other way on a lane with a twin stands where its front will
    be in ONCOMING_TIME s; one heading the same way, or on a lane without a twin, is
    taken as SUMO gives it (its distance plus the ego's minimum gap)."""
    from types import SimpleNamespace

    leaders = (NEIGHBOUR_LEADERS_LEFT, NEIGHBOUR_LEADERS_RIGHT)
    vehicle = SimpleNamespace(
        getNeighbors=lambda vid, mode: (("car", 30.0),) if mode in leaders else (),
        getSpeed=lambda vid: 6.0, getLength=lambda vid: 5.0, getMinGap=lambda vid: 2.5,
        getLaneID=lambda vid: "E_2", getAngle=lambda vid: heading if vid == "car" else 225.0)
    lanes = SimpleNamespace(getBidiLane=lambda lane: bidi, getIDList=lambda: ["E_2"])
    api = SimpleNamespace(vehicle=vehicle, lane=lanes,
                          TraCIException=RuntimeError, FatalTraCIError=RuntimeError)
    nearest = ApiBackend(api)._nearest_beside("ego", 1, "E_2")
    assert nearest[:2] == pytest.approx((gap, speed))


def test_a_car_gone_while_its_blinker_showed_a_change_is_forgotten():
    """A car of ours removed by SUMO (arrived, or a collision's removal) while it indicated
    a change under way: the changers' lanes no longer ask SUMO for it."""
    from types import SimpleNamespace

    asked = []

    def lane_of(vehicle_id):
        asked.append(vehicle_id)
        if vehicle_id == "gone":
            raise RuntimeError(f"Vehicle '{vehicle_id}' is not known")
        return "E_1"

    vehicle = SimpleNamespace(getLaneID=lane_of, setSignals=lambda vid, signals: None)
    api = SimpleNamespace(vehicle=vehicle, TraCIException=RuntimeError,
                          FatalTraCIError=RuntimeError)
    backend = ApiBackend(api)
    backend.indicate("here", 1)
    backend.indicate("gone", -1)
    assert backend._changer_lanes() == {"E_1"}
    backend.refresh()
    asked.clear()
    assert backend._changer_lanes() == {"E_1"} and asked == ["here"]
