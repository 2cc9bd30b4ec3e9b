"""Routes, lanes and paths for the ego's vehicle class on small synthetic networks (no SUMO
run): bus-only edges and bus lanes avoided, turnarounds driven from the outer lanes, every
stop line ahead known, a user's .sumocfg read as SUMO reads it."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest

from sumo_lpv.config import load_scenario
from sumo_lpv.planning.reference_path import ReferencePath
from sumo_lpv.sumo.network import (
    RouteError,
    check_route,
    choose_lanes,
    is_turnaround,
    path_offsets,
    random_route,
    read_net,
    route_area,
    route_centerline,
    shortest_route,
)
from sumo_lpv.sumo.sumocfg import SumocfgError, command_line, parse_time, read_sumocfg
from sumo_lpv.vehicle import VehicleParams

BARCELONA = Path(__file__).resolve().parents[1] / "networks" / "barcelona_grid"
STEER_CURVATURE = math.tan(VehicleParams().max_steer) / VehicleParams().wheelbase  # 1/m




def smoothed(net, route) -> ReferencePath:
    c = route_centerline(net, route)
    return ReferencePath(c.points, c.speed_limits, c.edges, c.lanes, c.signals, c.lights,
                         smoothing=2.0, max_curvature=0.7 * STEER_CURVATURE, room=c.room)


def test_routes_and_lanes_avoid_a_bus_only_edge_and_a_bus_lane(nets):
    net = read_net(nets["bus"])
    route = shortest_route(net, "AB", "CE")
    assert route == ["AB", "BD", "DC", "CE"]  # round, not by the bus-only BC
    assert choose_lanes(net, route)[0] == (1, 1)  # never the bus lane AB_0
    centre = route_centerline(net, route)
    assert ("AB", 0) not in set(zip(centre.edges, centre.lanes, strict=True))
    for seed in range(10):
        drawn = random_route(net, np.random.default_rng(seed), 100.0)
        assert "BC" not in drawn
        check_route(net, drawn)
    # a bus may take the shortcut
    assert shortest_route(net, "AB", "CE", vclass="bus") == ["AB", "BC", "CE"]


def test_a_route_over_a_bus_only_edge_is_refused_naming_the_edge(nets):
    net = read_net(nets["bus"])
    with pytest.raises(RouteError, match=r"edge 'BC' .*'passenger'.*allows bus"):
        check_route(net, ["AB", "BC", "CE"])


def test_a_turnaround_is_driven_from_the_outer_lanes_and_sharp_only_when_narrow(nets):
    for name, lanes in (("narrow", 1), ("wide", 3)):
        net = read_net(nets[name])
        assert is_turnaround(net, "AB", "BA")
        assert choose_lanes(net, ["AB", "BA"]) == [(0, 0), (0, 0)]  # outermost lanes
        path = smoothed(net, ["AB", "BA"])
        offsets = path_offsets(net, ["AB", "BA"], path.path.x, path.path.y)
        kappa = np.abs(path.path.curvature).max()
        if lanes == 1:  # 3.2 m between the lanes: no smoothing makes it drivable
            assert kappa > 0.7 * STEER_CURVATURE * 1.2
        else:  # 16 m between the outer lanes: a half circle of 8 m radius
            assert kappa < 0.7 * STEER_CURVATURE * 1.05
            assert 1.0 / kappa > 6.0
            assert offsets.max() < 1.7  # never beyond the road's outer lanes


@pytest.mark.parametrize("name", ["corner", "acute"])
def test_a_sharp_corner_is_rounded_within_the_steering_limit_and_2_m_of_the_lanes(nets, name):
    net = read_net(nets[name])
    path = smoothed(net, ["AB", "BC"]).path
    # the curvature is the rate of the heading along the path, and the positions bend no
    # more than it says (measured along the unsmoothed line, a 90 deg corner of 2 m kerb
    # radius bent at 0.25 1/m while its curvature said 0.18)
    assert np.gradient(path.heading, path.s) == pytest.approx(path.curvature, abs=1e-3)
    dx, dy = np.gradient(path.x, path.s), np.gradient(path.y, path.s)
    bend = np.abs(np.gradient(np.unwrap(np.arctan2(dy, dx)), path.s)).max()
    assert bend <= 0.7 * STEER_CURVATURE * 1.05
    assert path_offsets(net, ["AB", "BC"], path.x, path.y).max() <= 2.0


def test_a_corner_on_a_two_way_road_is_rounded_on_its_own_side_of_the_road(nets):
    """One lane each way: the oncoming lanes' centres are 3.2 m from the ego's; a path
    rounded by a distance from its lane (2 m either way) came within 1.4 m of them."""
    import shapely

    net = read_net(nets["two_way"])
    path = smoothed(net, ["AB", "BC"]).path
    assert np.abs(path.curvature).max() <= 0.7 * STEER_CURVATURE * 1.05
    oncoming = shapely.MultiLineString([net.getLane(lane).getShape() for lane in ("BA_0", "CB_0")])
    # at most half the lane width less the smallest margin (0.4 m) towards them
    assert shapely.distance(oncoming, shapely.points(path.x, path.y)).min() >= 3.2 - 1.2
    assert path_offsets(net, ["AB", "BC"], path.x, path.y).max() <= 2.0


def test_the_room_a_corner_is_rounded_in_is_the_lanes_the_line_runs_on(nets):
    """On a two-lane road the room beside the line is its own lane's: the lane beside, of
    the same direction, is another driver's (SUMO has the car there only once its front
    bumper is)."""
    net = read_net(nets["acute"])
    for first in (0, 1):
        c = route_centerline(net, ["AB", "BC"], first_lane=first)
        assert c.room is not None
        room = c.room(False)
        straight = np.flatnonzero(np.array(c.edges) == "AB")[1:100]  # AB's first 50 m
        assert room[straight] == pytest.approx(1.6, abs=0.01)  # half its 3.2 m lane


@pytest.mark.parametrize("route", [["C0n7", "R8e0"], ["R8e7", "C8s8", "C8s7"]])
def test_through_a_sharp_corner_the_front_bumper_keeps_to_its_lane(route):
    """barcelona_grid, where a street meets the Diagonal at 135 deg, from lane 0: where
    the front bumper (SUMO's position of the car) is on an edge of the route, it is on
    the lane the path means (penetration study, session 26: rounded within the whole
    road, the paths swung up to 2 m into the lane beside, and cars there hit the fleet
    car SUMO moved onto it)."""
    import shapely

    from sumo_lpv.vehicle.params import BodyGeometry

    net = read_net(BARCELONA / "barcelona_grid.net.xml")
    c = route_centerline(net, route, first_lane=0)
    rp = ReferencePath(c.points, c.speed_limits, c.edges, c.lanes, c.signals, c.lights,
                       smoothing=1.5, max_curvature=0.7 * STEER_CURVATURE, room=c.room)
    p = rp.path
    ahead = BodyGeometry().cog_to_front(VehicleParams())
    bumpers = shapely.points(p.x + ahead * np.cos(p.heading), p.y + ahead * np.sin(p.heading))
    lanes = [lane for e in route for lane in net.getEdge(e).getLanes()]
    distance = np.array([shapely.distance(shapely.LineString(lane.getShape()), bumpers)
                         for lane in lanes])
    nearest = distance.argmin(axis=0)
    checked = 0
    for j, k in enumerate(nearest):
        edge, index = rp.label(float(p.s[j] + ahead))
        if edge == lanes[k].getEdge().getID() and distance[k, j] < 1.6:
            assert lanes[k].getIndex() == index, f"bumper on {lanes[k].getID()} at {p.s[j]:.1f} m"
            checked += 1
    assert checked > 0.8 * len(nearest)


def test_a_corner_too_sharp_for_its_own_lane_is_rounded_over_the_lanes_beside():
    """barcelona_grid, Dsw5 to C2n2 from lane 0 (two corners 38 m apart): within its own
    lanes no rounding fits, and left to the smoothing the corner was cut so far that the
    front bumper was 3.4 m off the road (SUMO had the car on no lane, and it saw no
    leader). Rounded over the lanes beside instead, the bumper stays on the route's lanes
    and junctions."""
    import shapely

    from sumo_lpv.sumo.network import via_lanes
    from sumo_lpv.vehicle.params import BodyGeometry

    net = read_net(BARCELONA / "barcelona_grid.net.xml")
    route = ["Dsw5", "Dsw4", "Dsw3", "C2n2"]
    c = route_centerline(net, route, first_lane=0)
    p = ReferencePath(c.points, c.speed_limits, c.edges, c.lanes, c.signals, c.lights,
                      smoothing=1.5, max_curvature=0.7 * STEER_CURVATURE, room=c.room).path
    lanes = [lane for e in route for lane in net.getEdge(e).getLanes()]
    lanes += [lane for a, b in itertools.pairwise(route)
              for conn in net.getEdge(a).getConnections(net.getEdge(b))
              for lane in via_lanes(net, conn)]
    road = shapely.union_all(
        [shapely.LineString(lane.getShape()).buffer(0.5 * lane.getWidth(), cap_style="flat")
         for lane in lanes]
        + [shapely.Polygon(net.getEdge(e).getToNode().getShape()) for e in route[:-1]])
    ahead = BodyGeometry().cog_to_front(VehicleParams())
    within = p.s < p.length - ahead - 1.0  # the bumper not beyond the route's end
    bumpers = shapely.points(p.x + ahead * np.cos(p.heading), p.y + ahead * np.sin(p.heading))
    assert shapely.distance(road, bumpers[within]).max() < 0.3
    assert np.abs(p.curvature).max() <= 0.7 * STEER_CURVATURE * 1.05


def test_where_the_car_may_stand_before_a_junction_a_rounded_corner_keeps_it_in_lane():
    """barcelona_grid, C6n4 left into the 26 m R5w6, then 135 deg right onto the Diagonal
    (Dne10) from lane 0: rounded within the road alone, the path swung out towards lane 1
    where the car stands for the light at d11 (penetration study, density 120, share 0.1,
    seed 5: stopped there, the ego was rear-ended by a car on lane 0, onto which SUMO had
    just mapped it). Held where it may stand (``in_junction``), the body's overhang over
    lane 0 there is smaller by 0.3 m at least, the turn is still within the steering limit and the
    path within CORNER_MAX_OFFSET of the road."""
    from sumo_lpv.ego import path_shaping
    from sumo_lpv.planning.reference_path import CORNER_MAX_OFFSET
    from sumo_lpv.sumo.network import standing_overhang
    from sumo_lpv.vehicle.params import BodyGeometry

    net = read_net(BARCELONA / "barcelona_grid.net.xml")
    params, body = VehicleParams(), BodyGeometry()
    smoothing, limit = path_shaping(params, load_scenario(BARCELONA).planner)
    route = ["C6n4", "R5w6", "Dne10"]
    c = route_centerline(net, route)

    def overhang(in_junction):
        path = ReferencePath(c.points, c.speed_limits, c.edges, c.lanes, c.signals,
                             c.lights, smoothing=smoothing, max_curvature=limit,
                             room=c.room, in_junction=in_junction)
        assert np.abs(path.path.curvature).max() <= limit * 1.05
        assert path_offsets(net, route, path.path.x, path.path.y).max() <= CORNER_MAX_OFFSET
        return standing_overhang(net, path, body.cog_to_front(params), body.length(params),
                                 body.width)

    held, free = overhang(c.in_junction), overhang(None)
    assert free > 0.8  # m: the case is one the rounding alone gets wrong
    assert held < free - 0.3  # m (0.45 against 0.89 when written)


def test_the_lanes_beside_are_those_the_front_bumper_comes_onto_out_of_a_junction():
    """barcelona_grid, R0w1 to Dne0 from lane 0, a corner rounded over the lane beside:
    the bumper comes onto Dne0_1 at its start, where a car standing there is no leader of
    SUMO's for it; straight on along its lane (R4e5 to R4e6), none."""
    from sumo_lpv.ego import path_shaping
    from sumo_lpv.sumo.network import BESIDE_MOUTH, lanes_beside
    from sumo_lpv.vehicle.params import BodyGeometry

    net = read_net(BARCELONA / "barcelona_grid.net.xml")
    params, body = VehicleParams(), BodyGeometry()
    smoothing, limit = path_shaping(params, load_scenario(BARCELONA).planner)

    def beside(route):
        c = route_centerline(net, route, first_lane=0)
        path = ReferencePath(c.points, c.speed_limits, c.edges, c.lanes, c.signals,
                             c.lights, smoothing=smoothing, max_curvature=limit, room=c.room)
        return path, lanes_beside(net, path, body.cog_to_front(params), body.width)

    path, found = beside(["R0w1", "Dne0"])
    mouth = next(lane for lane in found if lane.lane_id == "Dne0_1")
    assert mouth.s_from - mouth.s_origin <= BESIDE_MOUTH < mouth.s_to - mouth.s_from
    assert path.label(mouth.s_from)[0].startswith((":", "Dne0"))
    assert beside(["R4e5", "R4e6"])[1] == []


def test_the_route_area_is_the_route_and_the_links_it_takes(nets):
    """Not every internal edge of its junctions: on the link to the bus-only BC, SUMO
    would replace the ego's route."""
    net = read_net(nets["bus"])
    area = route_area(net, ["AB", "BD", "DC", "CE"])
    assert {"AB", "BD", "DC", "CE"} <= area and "BC" not in area
    taken = {lane.getEdge().getID() for a, b in (("AB", "BD"), ("BD", "DC"), ("DC", "CE"))
             for conn in net.getEdge(a).getConnections(net.getEdge(b))
             for lane in (net.getLane(conn.getViaLaneID()),)}
    assert taken <= area and all(e.startswith((":B_", ":D_", ":C_")) for e in taken)
    to_bus_road = net.getLane(net.getEdge("AB").getConnections(net.getEdge("BC"))[0]
                              .getViaLaneID()).getEdge().getID()
    assert to_bus_road.startswith(":B_") and to_bus_road not in area


def test_shortest_routes_avoid_turnarounds_where_another_way_exists(tmp_path):
    from sumo_lpv.sumo import binaries

    binaries.run("netgenerate", "--grid", "--grid.number", "3", "--grid.length", "100",
                 "-o", "g.net.xml", cwd=tmp_path)
    net = read_net(tmp_path / "g.net.xml")
    route = shortest_route(net, "A0A1", "A1A0")  # straight back would be a turnaround
    assert len(route) > 2
    assert not any(is_turnaround(net, a, b) for a, b in itertools.pairwise(route))


def test_every_stop_line_within_the_horizon_is_known(nets):
    path = smoothed(read_net(nets["signals"]), ["AB", "BC", "CD"])
    lines = path.stop_lines_within(0.0, 200.0)
    assert [line.signal for line in lines] == ["B", "C"]
    assert lines[1].s - lines[0].s == pytest.approx(7.0, abs=0.5)
    assert path.stop_lines_within(lines[0].s, 200.0) == lines[1:]
    assert path.stop_lines_within(0.0, lines[0].s - 1.0) == []


def test_sumocfg_is_read_as_sumo_reads_it_and_the_command_line_overrides_it(tmp_path):
    (tmp_path / "n.net.xml").write_text("<net/>")
    (tmp_path / "r.rou.xml").write_text("<routes/>")
    (tmp_path / "t.add.xml").write_text("<additional/>")
    cfg = tmp_path / "c.sumocfg"
    cfg.write_text('<configuration><input><net-file value="n.net.xml"/>'
                   '<route-files value="r.rou.xml"/><additional-files value="t.add.xml"/>'
                   '</input><time><begin value="1:00:00"/><end value="3700"/></time>'
                   '<random_number><seed value="42"/></random_number>'
                   '<processing><ignore-route-errors value="true"/></processing>'
                   '</configuration>')
    config = read_sumocfg(cfg)
    assert config.net_file == tmp_path / "n.net.xml"
    assert config.additional_files == (tmp_path / "t.add.xml",)
    assert (config.begin, config.end, config.seed) == (3600.0, 3700.0, 42)
    assert config.option("ignore-route-errors") == "true"
    args = command_line(config, {"step-length": "0.1"}, (tmp_path / "extra.rou.xml",))
    assert args[:2] == ["-c", str(cfg.resolve())]
    assert args[args.index("--step-length") + 1] == "0.1"
    routes = args[args.index("--route-files") + 1].split(",")
    assert routes == [str(tmp_path / "r.rou.xml"), str(tmp_path / "extra.rou.xml")]
    assert parse_time("1:02:03") == 3723.0


@pytest.mark.parametrize("body, key", [
    ('<input><net-file value="missing.net.xml"/></input>', "net-file"),
    ('<input></input>', "net-file"),
    ('<input><net-file value="n.net.xml"/></input><time><end value="x"/></time>', "end"),
])
def test_an_unusable_sumocfg_is_one_line_naming_the_key(tmp_path, body, key):
    (tmp_path / "n.net.xml").write_text("<net/>")
    cfg = tmp_path / "c.sumocfg"
    cfg.write_text(f"<configuration>{body}</configuration>")
    with pytest.raises(SumocfgError, match=f"'{key}'") as info:
        read_sumocfg(cfg)
    assert "\n" not in str(info.value) and "c.sumocfg" in str(info.value)


def test_a_sumocfg_gives_the_seed_and_window_unless_the_command_line_does(nets, tmp_path):
    from sumo_lpv.config import load_scenario

    cfg = tmp_path / "c.sumocfg"
    cfg.write_text(f'<configuration><input><net-file value="{nets["bus"]}"/></input>'
                   '<time><begin value="100"/><end value="400"/></time>'
                   '<random_number><seed value="42"/></random_number></configuration>')
    scenario = load_scenario(cfg)
    assert (scenario.seed, scenario.duration, scenario.density) == (42, 300.0, 0.0)
    assert scenario.sumocfg == cfg.resolve() and scenario.routes == ()
    given = load_scenario(cfg, {"seed": 5, "duration": 60.0})
    assert (given.seed, given.duration) == (5, 60.0)


def test_a_step_on_an_edge_off_the_route_is_counted(nets):
    from sumo_lpv.ego import StepRecord
    from sumo_lpv.run import _book, _Books

    area = route_area(read_net(nets["bus"]), ["AB", "BD", "DC", "CE"])
    books = _Books()
    # ":B_1" is the link AB -> BD, ":B_0" the one to the bus-only BC (in a junction of the
    # route, but not on it: SUMO would replace the route there); "": on no lane
    for edge in ("AB", ":B_1", ":B_0", "BC", "", "CE", "BC"):
        _book(books, StepRecord([], 0.0, False, False, edge == "", 0.0, "", edge), None, area)
    assert books.off_route_steps == 3 and books.no_lane_steps == 1


def test_the_least_offset_rounding_keeps_its_contract_measured_on_its_result():
    """``_least_offset`` (a quadratic program given to Clarabel directly) checked on what
    it returns, not on the solver's word: a 90 deg corner of two 25 m legs rounded to its
    curvature (within CORNER_ACCURACY), its ends kept, no point more than CORNER_MAX_OFFSET
    from the line; None where the road leaves no room for it."""
    import shapely

    from sumo_lpv.planning import reference_path as rp

    corner = np.vstack((np.column_stack((np.linspace(-25.0, 0.0, 101), np.zeros(101))),
                        np.column_stack((np.zeros(100), np.linspace(0.25, 25.0, 100)))))
    x, y = rp._even(corner[:, 0], corner[:, 1])
    limit = 0.15  # 1/m
    rounded = rp._least_offset(x, y, limit, np.full((len(x), 2), 3.0))
    assert rounded is not None
    rx, ry = rounded
    assert rp._curvature(rx, ry).max() <= rp.CORNER_ACCURACY * limit
    assert np.hypot(rx - x, ry - y)[[0, -1]].max() < 1e-9
    offsets = shapely.distance(shapely.points(rx, ry), shapely.LineString(corner))
    assert 1.0 < offsets.max() <= rp.CORNER_MAX_OFFSET + 1e-3
    assert rp._least_offset(x, y, limit, np.full((len(x), 2), 0.3)) is None
