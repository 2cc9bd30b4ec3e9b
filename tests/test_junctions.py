"""Right of way at junctions (``planning.junction`` on ``sumo.junctions``): the gap
acceptance by itself, and the ego among SUMO traffic on a small crossroads (libsumo)."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from sumo_lpv.config import load_scenario
from sumo_lpv.planning.junction import (
    COMMIT_TOLERANCE,
    GAP_MARGIN,
    INTERNAL_STOP_MARGIN,
    KEEP_CLEAR,
    SPOT_MARGIN,
    STOP_TOLERANCE,
    WAIT_INSIDE,
    YIELD,
    Approach,
    Area,
    DecisionCounts,
    Ego,
    Foe,
    GoProfile,
    area_free,
    decide,
    ego_window,
    foe_window,
    from_internal_stops,
    waiting_spots,
)
from sumo_lpv.run import execute


def test_the_nearest_point_on_a_polyline_is_the_one_shapely_finds():
    """``planning.path.nearest_on_polyline``, which the conflict areas are found with,
    against shapely (GEOS) on random curved polylines, points near and far, a polyline
    with a repeated vertex among them: the same arc lengths and distances (1e-9 m)."""
    import shapely

    from sumo_lpv.planning.path import nearest_on_polyline

    rng = np.random.default_rng(3)
    for case in range(30):
        heading = np.cumsum(rng.normal(0.0, 0.4, 12))
        step = rng.uniform(0.2, 3.0, 12)
        lx = np.concatenate(([0.0], np.cumsum(step * np.cos(heading))))
        ly = np.concatenate(([0.0], np.cumsum(step * np.sin(heading))))
        if case % 5 == 0:
            lx, ly = np.insert(lx, 4, lx[4]), np.insert(ly, 4, ly[4])
        px, py = rng.uniform(-10.0, 25.0, 40), rng.uniform(-15.0, 15.0, 40)
        along, distance = nearest_on_polyline(px, py, lx, ly)
        line, points = shapely.LineString(np.column_stack((lx, ly))), shapely.points(px, py)
        assert along == pytest.approx(shapely.line_locate_point(line, points), abs=1e-9)
        assert distance == pytest.approx(shapely.distance(points, line), abs=1e-9)


def test_a_crossing_foe_s_side_of_the_area_spans_the_ego_s_body(tmp_path):
    """Straight over the crossroads (W -> E), the minor road's straight link S -> N crosses
    the path at right angles: its side of the area spans the ego's width (its body edges
    beside the path), not the point where the centre lines cross. By that point alone, a
    foe standing 0.9 m before it, its front inside the ego's corridor, counted as one that
    stops before the area (penetration study, share 1.0, density 120, seed 1, g2_2)."""
    import sumo_networks

    from sumo_lpv.config import PlannerConfig
    from sumo_lpv.ego import reference_path
    from sumo_lpv.sumo.junctions import crossings
    from sumo_lpv.sumo.network import read_net
    from sumo_lpv.vehicle import VehicleParams

    net = read_net(sumo_networks.crossroads(tmp_path))
    path = reference_path(net, ["WC", "CE"], VehicleParams(), PlannerConfig())
    width = 1.8
    (crossing,) = crossings(net, path, width)
    (across,) = [c for c in crossing.conflicts
                 if any(w.lane == "SC_0" and w.then == ("CN",) for w in c.watches)]
    assert across.foe_length == pytest.approx(width, abs=0.1)


def test_a_turnaround_s_areas_of_the_lanes_it_sweeps_begin_where_it_crosses_them(tmp_path):
    """Turning round at B from AB's lane 0 (SUMO's turnaround is from lane 2), the path
    leaves its lane at the junction's entry, 8 m before the lanes end, and crosses lanes 1
    and 2 there: the areas of the links leaving those lanes begin where it crosses them,
    before those links do, and a car on such a lane counts from there whatever its light
    (past its line); the car waits at the entry, before them."""
    import sumo_networks

    from sumo_lpv.config import PlannerConfig
    from sumo_lpv.ego import reference_path
    from sumo_lpv.sumo.junctions import crossings
    from sumo_lpv.sumo.network import read_net
    from sumo_lpv.vehicle import VehicleParams

    net = read_net(sumo_networks.turnaround_across(tmp_path))
    path = reference_path(net, ["AB", "BA"], VehicleParams(), PlannerConfig())
    (crossing,) = crossings(net, path, 1.8)
    for lane in ("AB_1", "AB_2"):
        (swept,) = [c for c in crossing.conflicts
                    if any(w.lane == lane and w.then == ("BC",) for w in c.watches)]
        (watch,) = [w for w in swept.watches if w.lane == lane]
        assert watch.offset < 0.0 and watch.to_line is None  # begun before the lane's end
        assert swept.enter > crossing.entry
    approach = Approach(crossing.entry, crossing.exit, crossing.unwatched,
                        priority=crossing.priority)
    first = min(area.enter for area in crossing.unwatched)
    assert waiting_spots(approach)[0] == crossing.entry < first


GO_PROFILE = GoProfile(accel=2.0, slow_accel=1.0, cap=8.0)
STANDING = Ego(front=0.0, speed=0.0, length=4.6, min_gap=2.5, emergency_decel=6.0)
LANE_SPEED = 13.89  # m/s


def foe(to_enter: float, speed: float, must_yield: bool = False, accel: float = 0.0,
        area_length: float = 3.0, length: float = 5.0) -> Foe:
    return Foe(to_enter, to_enter + area_length + length, speed, accel, LANE_SPEED,
               must_yield)


# -- the gap acceptance, without SUMO -------------------------------------------------------

def test_a_far_foe_leaves_a_gap_and_a_near_one_does_not():
    area = Area(10.0, 13.0)
    t_in, t_out = ego_window(STANDING, area, GO_PROFILE)
    assert 0.0 < t_in < t_out
    # a foe at the lane's speed whose entry comes just after the ego's exit plus the margin
    far = LANE_SPEED * (t_out + GAP_MARGIN) * 1.3
    near = LANE_SPEED * (t_out + GAP_MARGIN) * 0.8
    assert area_free(STANDING, area._replace(foes=(foe(far, LANE_SPEED),)), GO_PROFILE)
    assert not area_free(STANDING, area._replace(foes=(foe(near, LANE_SPEED),)), GO_PROFILE)


def test_a_foe_that_has_passed_before_the_ego_arrives_leaves_it_free():
    area = Area(60.0, 63.0)  # far ahead: the ego needs several seconds to get there
    passing = foe(-1.0, LANE_SPEED)  # just entering, gone in well under a second
    f_in, f_out = foe_window(passing)
    assert f_in == 0.0 and f_out < 1.0
    assert area_free(STANDING, area._replace(foes=(passing,)), GO_PROFILE)


def test_a_foe_standing_in_the_area_blocks_it_for_good():
    area = Area(10.0, 13.0, (foe(-1.0, 0.0),))
    assert foe_window(area.foes[0])[1] == math.inf
    assert not area_free(STANDING, area, GO_PROFILE)


def test_a_yielding_foe_counts_only_when_it_will_not_stop_in_time():
    area = Area(10.0, 13.0)
    braking = Foe(30.0, 38.0, 8.0, -1.5, LANE_SPEED, True, True)  # at a red light
    cruising_far = foe(150.0, 10.0, must_yield=True)  # needs 0.33: room to stop
    cruising_near = foe(15.0, 10.0, must_yield=True)  # needs 3.3 and does not brake
    assert area_free(STANDING, area._replace(foes=(braking, cruising_far)), GO_PROFILE)
    assert not area_free(STANDING, area._replace(foes=(cruising_near,)), GO_PROFILE)
    # braking is trusted only where a light stops it: on a minor road it may be braking
    # for its own leader, not noticing the ego
    assert not area_free(STANDING, area._replace(foes=(braking._replace(for_signal=False),)),
                         GO_PROFILE)
    # the same foe with priority counts
    assert not area_free(STANDING, area._replace(foes=(braking._replace(must_yield=False),)),
                         GO_PROFILE)


def test_a_yielding_foe_is_trusted_only_if_it_could_stop_on_noticing_the_ego_late():
    """A turner 40 m before the area at 7.3 m/s needs 0.67 m/s^2 to stop, but driving on
    until the standing ego reaches the area 26 m ahead, it would be 2 m before it: it
    counts. One 100 m away at 13 m/s could still stop with FOE_MAX_DECEL then: trusted."""
    area = Area(26.0, 36.0)
    turner = foe(40.0, 7.3, must_yield=True)
    left = turner.to_enter - turner.speed * ego_window(STANDING, area, GO_PROFILE)[0]
    assert 0.0 < left < 2.0
    assert not area_free(STANDING, area._replace(foes=(turner,)), GO_PROFILE)
    far = foe(100.0, 13.0, must_yield=True)
    assert area_free(STANDING, area._replace(foes=(far,)), GO_PROFILE)
    assert not area_free(STANDING, area._replace(foes=(far._replace(must_yield=False),)),
                         GO_PROFILE)


def test_a_foe_at_amber_is_trusted_only_if_it_can_stop_at_its_line():
    """A light stops a car at its stop line, not at the area: 44 m before an area across a
    wide junction but 2.8 m before its line at 6 m/s (6.4 m/s^2 to stop there), a car at
    amber drives on and counts; 30 m before its line it is trusted. Past its line (to_stop
    <= 0) its light no longer stops it."""
    area = Area(10.0, 13.0)
    at_line = Foe(44.0, 52.0, 6.0, 1.9, LANE_SPEED, True, True, 2.8)
    assert not area_free(STANDING, area._replace(foes=(at_line,)), GO_PROFILE)
    assert area_free(STANDING, area._replace(foes=(at_line._replace(to_stop=None),)),
                     GO_PROFILE)  # judged by the area, as a light without a line
    assert area_free(STANDING, area._replace(foes=(at_line._replace(to_stop=30.0),)),
                     GO_PROFILE)
    assert not area_free(STANDING, area._replace(foes=(at_line._replace(to_stop=-1.0),)),
                         GO_PROFILE)


def left_turn(oncoming: tuple[Foe, ...]) -> Approach:
    """A left turn: a minor road's area near the entry, then the oncoming lane, whose
    area SUMO's internal stop (at 21 m) overlaps a little."""
    return Approach(entry=5.0, exit=30.0, areas=(Area(6.0, 8.0), Area(20.0, 24.0, oncoming)),
                    stops=(21.0,), priority=(False, True))


def test_a_left_turn_waits_at_its_internal_stop_clear_of_the_oncoming_lane():
    approach = left_turn((foe(60.0, LANE_SPEED),))  # arrives with the ego
    spots = waiting_spots(approach)
    assert spots[0] == approach.entry and len(spots) == 2
    inside = spots[1]
    assert inside < approach.areas[1].enter  # moved back out of the oncoming lane's area
    decision = decide(STANDING, approach, GO_PROFILE)
    assert decision.kind == WAIT_INSIDE and decision.stop_at == inside
    # the first area blocked too: it waits before the junction
    blocked = approach._replace(areas=(Area(6.0, 8.0, (foe(-1.0, 0.0),)),
                                       *approach.areas[1:]))
    assert decide(STANDING, blocked, GO_PROFILE) == (approach.entry, YIELD)
    # nothing coming: it goes
    assert decide(STANDING, left_turn(()), GO_PROFILE).stop_at == math.inf


def test_a_left_turner_leaves_its_internal_stop_only_once_the_oncoming_car_has_passed():
    """SUMO has a car past its internal junction in the oncoming lane's way: the oncoming
    area counts from the internal stop, however far beyond it the lanes cross."""
    wide = Approach(entry=5.0, exit=45.0, areas=(Area(6.0, 8.0), Area(32.0, 36.0)),
                    stops=(21.0,), priority=(False, True))
    moved = from_internal_stops(wide)
    assert moved.areas[0] == wide.areas[0]  # a minor link's area stays where it is
    assert moved.areas[1] == Area(21.0, 36.0)
    at_stop = STANDING._replace(front=waiting_spots(wide)[1])
    # 10 m before its area at the lane's speed: it has left the crossing 2.8 s before the
    # ego could reach it from the stop, but not before the ego would set off
    coming = foe(10.0, LANE_SPEED)
    assert area_free(at_stop, wide.areas[1]._replace(foes=(coming,)), GO_PROFILE)
    with_foe = wide._replace(areas=(wide.areas[0], wide.areas[1]._replace(foes=(coming,))))
    assert decide(at_stop, with_foe, GO_PROFILE) == (at_stop.front, WAIT_INSIDE)
    assert decide(at_stop, wide, GO_PROFILE).stop_at == math.inf  # once it has passed


def test_at_an_internal_stop_an_area_begun_before_it_still_counts_until_left():
    """Waiting at its internal stop inside the area of a link that yields to it (begun
    1 m before the stop), the ego does not set off while a foe stands in that area; once
    the foe has left, or with the ego's rear past the area, it goes."""
    standing_inside = foe(-3.0, 0.0, must_yield=True)
    approach = Approach(entry=5.0, exit=30.0,
                        areas=(Area(20.0, 26.0, (standing_inside,)),), stops=(21.5,),
                        priority=(False,))
    spot = waiting_spots(approach)[1]
    assert spot == pytest.approx(21.5 - INTERNAL_STOP_MARGIN) and spot > 20.0
    at_stop = STANDING._replace(front=spot)
    assert decide(at_stop, approach, GO_PROFILE) == (spot, WAIT_INSIDE)
    left = approach._replace(areas=(approach.areas[0]._replace(foes=()),))
    assert decide(at_stop, left, GO_PROFILE).stop_at == math.inf
    past = STANDING._replace(front=26.0 + STANDING.length + 0.1)
    assert decide(past, approach, GO_PROFILE).stop_at == math.inf


def test_waiting_at_an_internal_stop_even_at_its_tolerance_the_car_is_before_it():
    """bg119 of ``INTERNAL_STOP_MARGIN`` (d9, internal stop 66.7 m along its path): at rest
    COMMIT_TOLERANCE past its waiting place it still waits there, its front SPOT_MARGIN
    before the internal stop, so SUMO has it on the link's first part (it stood 0.1 m
    before the stop, where SUMO had it past, and a SUMO car stopped for it)."""
    approach = Approach(entry=59.0, exit=112.4, stops=(66.7,), priority=(False,),
                        areas=(Area(81.4, 93.2, (foe(30.0, LANE_SPEED),)),))
    spot = waiting_spots(approach)[1]
    at_tolerance = STANDING._replace(front=spot + COMMIT_TOLERANCE)
    assert decide(at_tolerance, approach, GO_PROFILE) == (spot, WAIT_INSIDE)
    assert 66.7 - at_tolerance.front == pytest.approx(SPOT_MARGIN)


def test_past_the_commit_point_the_ego_does_not_stop_inside_an_area():
    approach = Approach(entry=20.0, exit=40.0, areas=(Area(21.0, 30.0, (foe(5.0, 10.0),)),))
    fast_and_close = STANDING._replace(front=15.0, speed=12.0)  # 5 m to go: cannot stop
    assert decide(fast_and_close, approach, GO_PROFILE).stop_at == math.inf
    in_time = STANDING._replace(front=0.0, speed=12.0)
    assert decide(in_time, approach, GO_PROFILE) == (20.0, YIELD)


def test_creeping_onto_its_waiting_place_the_ego_still_waits_there():
    """A few centimetres past the waiting place at 0.15 m/s, it can still stop within
    STOP_TOLERANCE: it is not committed to the busy area beyond."""
    approach = left_turn((foe(20.0, LANE_SPEED),))
    inside = waiting_spots(approach)[1]
    creeping = STANDING._replace(front=inside + 0.05, speed=0.15)
    assert decide(creeping, approach, GO_PROFILE) == (inside, WAIT_INSIDE)
    rolling = creeping._replace(speed=3.0)  # this one cannot stop there any more
    assert decide(rolling, approach, GO_PROFILE).stop_at == math.inf


def test_at_rest_past_its_waiting_place_within_the_commit_tolerance_the_ego_waits():
    """Brought to rest by the planner at its STOP_TOLERANCE past the place, plus a
    centimetre of tracking, the ego still waits there, with a foe coming; beyond
    COMMIT_TOLERANCE it is committed."""
    approach = Approach(entry=20.0, exit=40.0, areas=(Area(20.2, 30.0, (foe(30.0, 10.0),)),))
    at_rest = STANDING._replace(front=20.0 + STOP_TOLERANCE + 0.01, speed=0.04)
    assert decide(at_rest, approach, GO_PROFILE) == (20.0, YIELD)
    beyond = at_rest._replace(front=20.0 + COMMIT_TOLERANCE + 0.01)
    assert decide(beyond, approach, GO_PROFILE).stop_at == math.inf


def test_into_a_merge_the_ego_goes_behind_a_foe_only_once_it_has_entered_the_area():
    """A foe with priority 10 m before the area at the lane's speed leaves it long before
    a standing ego could get there: a crossing is free behind it, a merge is not until
    the foe has entered the area (SUMO orders cars on merging links by their distances
    to the merge: the ego set off would be the foe's leader). A foe the ego goes well
    ahead of leaves a merge free as it does a crossing."""
    coming = foe(10.0, LANE_SPEED)
    crossing = Area(20.0, 24.0, (coming,))
    merge = crossing._replace(merge=True)
    t_in, _ = ego_window(STANDING, crossing, GO_PROFILE)
    assert foe_window(coming)[1] + GAP_MARGIN < t_in
    assert area_free(STANDING, crossing, GO_PROFILE)
    assert not area_free(STANDING, merge, GO_PROFILE)
    entered = coming._replace(to_enter=-0.5, to_exit=coming.to_exit - 10.5)
    assert area_free(STANDING, merge._replace(foes=(entered,)), GO_PROFILE)
    far = foe(LANE_SPEED * 20.0, LANE_SPEED)
    assert area_free(STANDING, merge._replace(foes=(far,)), GO_PROFILE)


def test_keep_clear_waits_for_room_beyond_the_junction():
    free = Approach(entry=5.0, exit=25.0, areas=(Area(10.0, 14.0),))
    queued = free._replace(leader_rear=28.0, leader_speed=0.0)  # 3 m of room, needs 7.1
    assert decide(STANDING, queued, GO_PROFILE) == (5.0, KEEP_CLEAR)
    assert decide(STANDING, queued._replace(leader_rear=40.0), GO_PROFILE).stop_at == math.inf
    moving = queued._replace(leader_speed=8.0)
    assert decide(STANDING, moving, GO_PROFILE).stop_at == math.inf


def test_keep_clear_counts_the_cars_that_will_join_the_queue_beyond():
    """A queue stands 20 m beyond the exit; the ego (4.6 m, gap 2.5 m) needs 7.1 m. With
    one car of 5 m ahead on the way 12.5 m are left and it goes; with two, 5 m, and it
    keeps clear, whatever its leader does; with no car standing beyond, it goes."""
    free = Approach(entry=5.0, exit=25.0, areas=(Area(10.0, 14.0),))
    one = free._replace(queue_rear=20.0, joining=(5.0,), leader_rear=26.0, leader_speed=8.0)
    assert decide(STANDING, one, GO_PROFILE).stop_at == math.inf
    two = one._replace(joining=(5.0, 5.0))
    assert decide(STANDING, two, GO_PROFILE) == (5.0, KEEP_CLEAR)
    assert decide(STANDING, two._replace(queue_rear=math.inf), GO_PROFILE).stop_at == math.inf


def test_the_queue_beyond_a_junction_is_read_with_the_cars_on_the_way_to_it(tmp_path):
    """Straight W->E over crossroads: the last standing car on the lane beyond (CE_0) and
    the cars that will join it, those behind it there and on the ego's internal lane;
    the ego itself, mapped there by SUMO, is none of them; none standing: no queue."""
    from types import SimpleNamespace

    import sumo_networks

    from sumo_lpv.config import PlannerConfig
    from sumo_lpv.ego import reference_path
    from sumo_lpv.sumo.backend import LaneVehicle
    from sumo_lpv.sumo.junctions import JunctionObserver, crossings
    from sumo_lpv.sumo.network import read_net
    from sumo_lpv.vehicle import VehicleParams

    net = read_net(sumo_networks.crossroads(tmp_path))
    path = reference_path(net, ["WC", "CE"], VehicleParams(), PlannerConfig())
    (crossing,) = crossings(net, path, 1.6)
    lane, length = crossing.beyond
    assert lane.startswith("CE_") and length == pytest.approx(net.getLane(lane).getLength())
    assert crossing.way and all(via.startswith(":C_") for via in crossing.way)

    def car(name: str, to_end: float, speed: float, length: float = 5.0) -> LaneVehicle:
        return LaneVehicle(name, to_end, speed, 0.0, length, 1.8, ())

    head = car("head", length - 30.0, 0.0)  # front 30 m in, standing
    tail = car("tail", length - 17.0, 0.1)  # front 17 m in, rear 12 m: the last standing
    coming = car("coming", length - 4.0, 6.0, 4.0)  # behind it, moving
    on_lanes = {lane: [head, coming, tail], crossing.way[-1]: [car("inside", 3.0, 5.0),
                                                               car("ego", 9.0, 5.0)]}
    backend = SimpleNamespace(lane_vehicles=lambda lane_id: on_lanes.get(lane_id, []))
    observer = JunctionObserver(backend, "ego")
    assert observer._queue_beyond(crossing) == (pytest.approx(12.0), (4.0, 5.0))
    on_lanes[lane] = [head._replace(speed=3.0), tail._replace(speed=3.0), coming]
    assert observer._queue_beyond(crossing) == (math.inf, ())


def test_each_junction_is_counted_once_per_kind():
    counts = DecisionCounts()
    for _ in range(5):
        counts.asked("J@10", YIELD)
    counts.asked("J@10", WAIT_INSIDE)
    counts.passed("J@10")
    counts.passed("K@90")
    assert counts.counts == {"went": 1, "yielded": 1, "waited_in_junction": 1,
                             "kept_clear": 0}


# -- on a crossroads, with SUMO -------------------------------------------------------------

@pytest.fixture(scope="module")
def crossroads(tmp_path_factory) -> Path:
    import sumo_networks

    return sumo_networks.crossroads(tmp_path_factory.mktemp("crossroads"))


def flows(folder: Path, *flows: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "traffic.rou.xml"
    path.write_text("<routes>\n" + "\n".join(flows) + "\n</routes>\n")
    return path


def drive(net: Path, out: Path, routes: Path, seed: int, **ego) -> tuple[dict, np.ndarray]:
    """The ego's run and its trajectory rows (time [s], x [m], y [m], speed [m/s])."""
    scenario = load_scenario(net, {"density": 0.0, "duration": 120.0, "seed": seed,
                                   "routes": [str(routes)], "ego": ego,
                                   "output": {"plots": False}})
    summary = execute(scenario, out).summary
    with open(out / "trajectory.csv", newline="") as f:
        rows = np.array([[float(r["time_s"]), float(r["x_m"]), float(r["y_m"]),
                          float(r["speed_mps"])] for r in csv.DictReader(f)])
    return summary, rows


ONCOMING = ('<flow id="oncoming" begin="0" end="200" probability="0.2" from="EC" to="CW" '
            'departSpeed="max" departLane="best"/>')


def check_left_turn(crossroads: Path, tmp_path: Path, seed: int) -> dict:
    routes = flows(tmp_path / f"traffic{seed}", ONCOMING)
    summary, _ = drive(crossroads, tmp_path / f"run{seed}", routes, seed,
                       route=["WC", "CN"], depart=10.0)
    assert summary["collisions"] == 0, (seed, summary["collision_events"])
    assert summary["status"] == "completed", (seed, summary["status"])
    # in gaps: no serious conflict with the oncoming stream (SUMO's SSM device)
    assert summary["ssm_serious_conflicts"] == 0, seed
    assert summary["min_pet_s"] is None or summary["min_pet_s"] >= 1.0, seed
    return summary


def test_a_left_turn_across_oncoming_traffic_goes_in_gaps(crossroads, tmp_path):
    decisions = [check_left_turn(crossroads, tmp_path, seed) for seed in (1, 2, 3)]
    assert sum(d["junction_waited_in_junction"] + d["junction_yielded"]
               for d in decisions) >= 1  # the stream made it wait somewhere


@pytest.mark.slow
def test_a_left_turn_across_oncoming_traffic_over_20_seeds(crossroads, tmp_path):
    decisions = [check_left_turn(crossroads, tmp_path, seed) for seed in range(4, 24)]
    waited = sum(d["junction_waited_in_junction"] + d["junction_yielded"] > 0
                 for d in decisions)
    assert waited >= 5  # the stream is dense enough to make it wait in many of them


def test_the_ego_stays_behind_a_car_that_waits_to_turn_off_its_way(tmp_path):
    """A car ahead turns left across a dense oncoming stream and waits at its internal stop,
    its front on the turn's second internal lane, its rear still in the ego's way: SUMO's
    getLeader no longer reports it (with that leader only, the ego hit it at 25 s). The
    ego, going straight, stays behind it and passes once it has turned."""
    import sumo_networks

    net = sumo_networks.crossroads(tmp_path / "net", minor_lanes=3)
    oncoming = ('<flow id="oncoming" begin="0" end="30" period="1" from="EC" to="CW" '
                'departSpeed="max"/>')
    turner = ('<vehicle id="turner" depart="5" departSpeed="max">'
              '<route edges="WC CN"/></vehicle>')
    summary, rows = drive(net, tmp_path / "run", flows(tmp_path, oncoming, turner), 1,
                          route=["WC", "CE"], depart=8.0)
    assert summary["collisions"] == 0, summary["collision_events"]
    assert summary["status"] == "completed"
    before = rows[(rows[:, 1] > -40.0) & (rows[:, 1] < 0.0)]
    assert before[:, 3].min() < 0.5  # it stood behind the turning car


def test_on_the_priority_road_the_ego_waits_for_a_foe_that_does_not_yield(crossroads,
                                                                          tmp_path):
    """Minor-road cars that ignore their yield sign cross in front of the ego: it waits."""
    reckless = ('<vType id="reckless" jmIgnoreFoeProb="1" jmIgnoreFoeSpeed="100" '
                'impatience="1"/>\n<flow id="minor" type="reckless" begin="4" end="24" '
                'period="2.5" from="NC" to="CS" departSpeed="max"/>')
    summary, rows = drive(crossroads, tmp_path / "run", flows(tmp_path, reckless), 1,
                          route=["WC", "CE"])
    assert summary["collisions"] == 0, summary["collision_events"]
    assert summary["status"] == "completed"
    assert summary["junction_yielded"] == 1
    before = rows[(rows[:, 1] > -40.0) & (rows[:, 1] < -5.0)]
    assert before[:, 3].min() < 0.5  # it stood before the crossing
    # it crossed only after the last foe: the flow's last car departs at 24 s, 200 m away
    crossed = rows[np.argmax(rows[:, 1] > 0.0), 0]
    assert crossed > 24.0 + 200.0 / LANE_SPEED


def test_foes_are_watched_through_the_junction_before_their_link(tmp_path):
    """The oncoming link's foes of a left turn are watched on its incoming lane, on the
    internal lanes of the junction before it and on the lanes into that junction, each at
    its distance to the area (a car inside that junction was unseen)."""
    import sumo_networks

    from sumo_lpv.config import PlannerConfig
    from sumo_lpv.ego import reference_path
    from sumo_lpv.sumo.junctions import crossings
    from sumo_lpv.sumo.network import read_net
    from sumo_lpv.vehicle import VehicleParams

    net = read_net(sumo_networks.crossroads_behind_a_junction(tmp_path))
    path = reference_path(net, ["WC", "CN"], VehicleParams(), PlannerConfig())
    (crossing,) = crossings(net, path, 1.6)
    oncoming = [c for c in crossing.conflicts
                if any(w.lane == "XC_0" for w in c.watches)]
    assert oncoming
    for conflict in oncoming:
        by_lane = {w.lane: w for w in conflict.watches}
        (to,) = by_lane["XC_0"].then
        after_x = by_lane["XC_0"].offset + net.getLane("XC_0").getLength()
        inside = [by_lane[lane] for lane in by_lane if lane.startswith(":X_")]
        assert inside  # the junction before the link
        for watch in inside:
            assert watch.then == ("XC", to)
            assert after_x - 1e-6 <= watch.offset < by_lane["EX_0"].offset
        assert by_lane["EX_0"].then == ("XC", to)
        assert by_lane["S2X_0"].then == ("XC", to)  # the side road into X
        # where the foe link's light stops a car: at the end of XC_0, so many metres
        # beyond the lanes before it; none on the link's own internal lanes, past its line
        assert by_lane["XC_0"].to_line == 0.0
        for watch in [*inside, by_lane["EX_0"]]:
            assert watch.to_line == pytest.approx(watch.offset - by_lane["XC_0"].offset)
        link = [by_lane[lane] for lane in by_lane if lane.startswith(":C_")]
        assert link and all(watch.to_line is None for watch in link)


def test_foes_are_watched_on_the_lane_their_link_leads_to_until_their_rear_leaves(tmp_path):
    """A left turn W->C->N: every foe link (S->N and E->N onto its edge beyond, E->W across
    it) is watched on the lane it leads to too, at the offset that continues its last
    internal lane's (a car at the start of that lane is as far past the area as one at the
    end of that lane): a car whose front has left the link may still stand in the area
    with its rear (barcelona_grid d11: watched only for links onto the ego's edge, a fleet
    car set off from a left turn's internal stop into the rear of one standing in a queue
    back across the junction)."""
    import sumo_networks

    from sumo_lpv.config import PlannerConfig
    from sumo_lpv.ego import reference_path
    from sumo_lpv.sumo.junctions import crossings
    from sumo_lpv.sumo.network import read_net
    from sumo_lpv.vehicle import VehicleParams

    net = read_net(sumo_networks.crossroads(tmp_path))
    path = reference_path(net, ["WC", "CN"], VehicleParams(), PlannerConfig())
    (crossing,) = crossings(net, path, 1.6)
    links = {c.getViaLaneID(): c for c in net.getNode("C").getConnections()}
    onto = []
    for conflict in crossing.conflicts:
        foe = links[conflict.watches[0].lane]  # its first internal lane comes first
        lane = foe.getToLane().getID()
        out = [w for w in conflict.watches if w.lane == lane]
        assert len(out) == 1 and out[0].committed and out[0].to_line is None, lane
        last = next(w for w in reversed(conflict.watches) if w.lane.startswith(":"))
        assert out[0].offset + net.getLane(lane).getLength() == pytest.approx(last.offset,
                                                                              abs=1e-9)
        onto.append(foe.getTo().getID() == "CN")
    assert any(onto) and not all(onto)


def test_a_foe_in_the_junction_with_no_waiting_place_left_before_the_area_does_not_yield(
        tmp_path):
    """Going straight W->E on the major road of crossroads: a minor-road car inside the
    junction on a link without an internal stop before the area (N->S straight) is
    committed, and counts as a foe that does not yield although the junction's bits say its
    link does; a left-turner on its first internal lane, which ends at its internal stop
    before the area (E->S), still yields by the bits. Trusted by the bits, a fleet car
    crawling across g2_2 in a queue was driven into (barcelona_grid, density 120)."""
    from types import SimpleNamespace

    import sumo_networks

    from sumo_lpv.config import PlannerConfig
    from sumo_lpv.ego import reference_path
    from sumo_lpv.sumo.backend import LaneVehicle
    from sumo_lpv.sumo.junctions import JunctionObserver, crossings
    from sumo_lpv.sumo.network import read_net
    from sumo_lpv.vehicle import VehicleParams

    net = read_net(sumo_networks.crossroads(tmp_path))
    links = {c.getViaLaneID(): c for c in net.getNode("C").getConnections()}
    path = reference_path(net, ["WC", "CE"], VehicleParams(), PlannerConfig())
    (crossing,) = crossings(net, path, 1.6)
    by_foe = {(links[c.watches[0].lane].getFrom().getID(),
               links[c.watches[0].lane].getTo().getID()): c for c in crossing.conflicts}
    straight, left = by_foe[("NC", "CS")], by_foe[("EC", "CS")]
    assert straight.foe_yields and left.foe_yields  # by the bits, both yield to the ego
    (inside,) = [w for w in straight.watches if w.lane.startswith(":")]
    first, second = [w for w in left.watches if w.lane.startswith(":")]
    assert inside.committed and second.committed and not first.committed

    def must_yield(conflict, lane: str) -> bool:
        """must_yield of a car creeping at 0.5 m/s 1 m before the end of ``lane``."""
        car = LaneVehicle("foe", 1.0, 0.5, 0.0, 5.0, 1.8, ("CS",))
        backend = SimpleNamespace(may_hold_vehicles=lambda lanes: True,
                                  lane_vehicles=lambda lane_id: [car] if lane_id == lane
                                  else [], link_state=lambda *signal: "")
        (found,) = JunctionObserver(backend, "ego")._foes(conflict, "")
        return found.must_yield

    assert not must_yield(straight, inside.lane)
    assert must_yield(left, first.lane)
    assert must_yield(straight, "NC_0")  # before its line, the bits
