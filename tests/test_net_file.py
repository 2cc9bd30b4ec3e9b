"""The network file read lightly (``sumo.net_file``): the routes sumolib's whole network
gives, and a route's neighbourhood with the path, lane plan, junction conflicts and route
area the whole network gives."""

from __future__ import annotations

import gzip
from pathlib import Path

import numpy as np
import pytest
import sumo_networks

from sumo_lpv.config import PlannerConfig, load_scenario
from sumo_lpv.ego import reference_path
from sumo_lpv.errors import NetworkError
from sumo_lpv.run import resolve_route
from sumo_lpv.sumo.junctions import crossings
from sumo_lpv.sumo.net_file import read_net_file
from sumo_lpv.sumo.network import (
    RouteError,
    check_route,
    choose_lanes,
    path_offsets,
    random_route,
    read_net,
    route_area,
    shortest_route,
)
from sumo_lpv.vehicle import VehicleParams

BARCELONA = Path(__file__).resolve().parents[1] / "networks" / "barcelona_grid"
EGO_WIDTH = 1.8  # m


@pytest.fixture(scope="module")
def spider(tmp_path_factory) -> Path:
    return sumo_networks.spider(tmp_path_factory.mktemp("spider"))


def _plain(value):
    """Nested tuples of floats and strings (arrays as lists), for comparing crossings."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, tuple):
        return tuple(_plain(v) for v in value)
    return value


def _outcome(function, *args):
    """What ``function(*args)`` returns, or the message of the RouteError it raises."""
    try:
        return function(*args)
    except RouteError as exc:
        return str(exc)


@pytest.mark.parametrize("name", ["bus", "two_way", "wide", "signals"])
def test_the_routing_graph_draws_the_routes_the_whole_network_does(nets, name):
    full, graph = read_net(nets[name]), read_net_file(nets[name])
    edges = [e.getID() for e in graph.getEdges()]
    assert edges == [e.getID() for e in full.getEdges(withInternal=False)]
    for vclass in ("passenger", "bus"):
        for seed in range(8):
            drawn = [_outcome(random_route, net, np.random.default_rng(seed), 50.0, vclass)
                     for net in (full, graph)]
            assert drawn[0] == drawn[1]
        for a in edges:
            for b in edges:
                assert _outcome(shortest_route, graph, a, b, vclass) == \
                    _outcome(shortest_route, full, a, b, vclass)


def test_a_route_refused_by_the_routing_graph_is_refused_alike(nets):
    graph = read_net_file(nets["bus"])
    with pytest.raises(RouteError, match=r"edge 'BC' .*'passenger'.*allows bus"):
        check_route(graph, ["AB", "BC", "CE"])
    with pytest.raises(RouteError, match="'XY' is not in the network"):
        check_route(graph, ["AB", "XY"])


@pytest.mark.parametrize("where", ["barcelona", "spider"])
def test_a_routes_neighbourhood_gives_what_the_whole_network_gives(where, spider):
    """Path points, lane plan, route area, offsets and every junction's conflict areas with
    the lanes their foes are watched on: equal to the last bit."""
    if where == "barcelona":
        scenario = load_scenario(BARCELONA)
        path_file = scenario.network
        route = resolve_route(scenario, read_net_file(path_file))
    else:
        path_file = spider
        route = random_route(read_net_file(path_file), np.random.default_rng(3), 300.0)
    full, near = read_net(path_file), read_net_file(path_file).neighbourhood(route)
    assert len(near.getEdges(withInternal=False)) < len(full.getEdges(withInternal=False))
    params, planner = VehicleParams(), PlannerConfig()
    a, b = reference_path(full, route, params, planner), reference_path(near, route, params,
                                                                        planner)
    assert np.array_equal(a.path.x, b.path.x) and np.array_equal(a.path.y, b.path.y)
    assert choose_lanes(full, route) == choose_lanes(near, route)
    assert route_area(full, route) == route_area(near, route)
    assert np.array_equal(path_offsets(full, route, a.path.x, a.path.y),
                          path_offsets(near, route, a.path.x, a.path.y))
    whole, cut = crossings(full, a, EGO_WIDTH), crossings(near, a, EGO_WIDTH)
    assert whole and _plain(tuple(whole)) == _plain(tuple(cut))
    assert any(watch.lane for crossing in cut for conflict in crossing.conflicts
               for watch in conflict.watches)


def test_a_paths_crossings_do_not_depend_on_the_paths_seen_before():
    """The junctions' links are worked out once per network and kept for every path
    (``sumo.junctions._links``): a path's crossings after those of other paths through
    the same junctions are those of the path on a network read afresh."""
    seen, fresh = read_net(BARCELONA / "barcelona_grid.net.xml"), read_net(
        BARCELONA / "barcelona_grid.net.xml")
    params, planner = VehicleParams(), PlannerConfig()
    routes = [random_route(seen, np.random.default_rng(seed), 800.0) for seed in range(6)]
    before = {crossing.key.split("@")[0] for route in routes[1:]
              for crossing in crossings(seen, reference_path(seen, route, params, planner),
                                        EGO_WIDTH)}
    after = crossings(seen, reference_path(seen, routes[0], params, planner), EGO_WIDTH)
    alone = crossings(fresh, reference_path(fresh, routes[0], params, planner), EGO_WIDTH)
    assert {crossing.key.split("@")[0] for crossing in after} & before  # junctions shared
    assert len(after) > 3 and _plain(tuple(after)) == _plain(tuple(alone))


def test_a_gzipped_network_reads_as_the_plain_one(tmp_path):
    plain = BARCELONA / "barcelona_grid.net.xml"
    packed = tmp_path / "barcelona_grid.net.xml.gz"
    packed.write_bytes(gzip.compress(plain.read_bytes()))
    a, b = read_net_file(plain), read_net_file(packed)
    assert [e.getID() for e in a.getEdges()] == [e.getID() for e in b.getEdges()]
    assert a.lane_length() == pytest.approx(b.lane_length(), rel=0, abs=0)
    route = random_route(b, np.random.default_rng(1), 500.0)
    assert len(b.neighbourhood(route).getEdges(withInternal=False)) > len(route) / 2


@pytest.mark.parametrize("text", ["<net version='1.20'><edge id='a' from='x'",
                                  "<net version='1.20'></net>", "not xml"])
def test_an_unreadable_network_file_is_named(tmp_path, text):
    bad = tmp_path / f"bad{abs(hash(text))}.net.xml"
    bad.write_text(text)
    with pytest.raises(NetworkError, match=f"{bad}: key 'network'"):
        read_net_file(bad)
