"""The shipped networks: reproducible builds and the geometry they promise."""

from __future__ import annotations

import itertools
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Polygon

from sumo_lpv.config import load_scenario
from sumo_lpv.run import resolve_route
from sumo_lpv.sumo import binaries
from sumo_lpv.sumo.netbuild import build
from sumo_lpv.sumo.netbuild.barcelona import SIZE
from sumo_lpv.sumo.network import read_net
from sumo_lpv.sumo.traffic import random_traffic

ROOT = Path(__file__).resolve().parents[1]
BARCELONA = ROOT / "networks" / "barcelona_grid"
NET_FILE = BARCELONA / "barcelona_grid.net.xml"


@pytest.fixture(scope="module")
def net():
    return read_net(NET_FILE)


@pytest.mark.slow
def test_build_script_reproduces_the_committed_files(tmp_path):
    build("barcelona_grid", tmp_path)
    for suffix in (".nod.xml", ".edg.xml", ".tll.xml", ".net.xml"):
        name = f"barcelona_grid{suffix}"
        assert (tmp_path / name).read_bytes() == (BARCELONA / name).read_bytes(), name


def test_paper_circuit_rebuilds_and_closes(tmp_path):
    build("paper_circuit", tmp_path)
    committed = ROOT / "networks" / "paper_circuit"
    for suffix in (".nod.xml", ".edg.xml", ".net.xml"):
        name = f"paper_circuit{suffix}"
        assert (tmp_path / name).read_bytes() == (committed / name).read_bytes(), name
    from sumo_lpv.planning.synthetic import paper_circuit

    path = paper_circuit()
    assert math.hypot(path.x[-1] - path.x[0], path.y[-1] - path.y[0]) < 0.02
    assert path.heading[-1] - path.heading[0] == pytest.approx(2 * math.pi, abs=1e-9)


def test_block_pitch_and_size(net):
    xs = sorted({round(n.getCoord()[0], 2) for n in net.getNodes() if n.getID().startswith("g")})
    ys = sorted({round(n.getCoord()[1], 2) for n in net.getNodes() if n.getID().startswith("g")})
    assert len(xs) == len(ys) >= 9  # at least 8 x 8 blocks
    assert np.allclose(np.diff(xs), 133.3, atol=0.01)
    assert np.allclose(np.diff(ys), 133.3, atol=0.01)


def direction(edge) -> float:
    (x0, y0), (x1, y1) = edge.getFromNode().getCoord(), edge.getToNode().getCoord()
    return math.degrees(math.atan2(y1 - y0, x1 - x0)) % 360


def test_one_way_streets_alternate_and_have_three_lanes(net):
    for j in range(1, SIZE - 1):
        if j == SIZE // 2:
            continue
        edges = [e for e in net.getEdges(withInternal=False) if e.getID().startswith(f"R{j}")]
        headings = {round(direction(e)) for e in edges}
        assert headings == ({0} if j % 2 == 0 else {180}), (j, headings)
        assert {e.getLaneNumber() for e in edges} == {3}
    for i in range(1, SIZE - 1):
        edges = [e for e in net.getEdges(withInternal=False) if e.getID().startswith(f"C{i}")]
        assert {round(direction(e)) for e in edges} == ({90} if i % 2 == 0 else {270})


def test_gran_via_and_diagonal_are_two_way_avenues_at_50(net):
    gran_via = [e for e in net.getEdges(withInternal=False) if e.getID().startswith("R4")]
    assert {round(direction(e)) for e in gran_via} == {0, 180}
    assert {e.getLaneNumber() for e in gran_via} == {3}
    diagonal = [e for e in net.getEdges(withInternal=False) if e.getID().startswith("D")]
    assert {round(direction(e)) for e in diagonal} == {45, 225}
    for e in gran_via + diagonal:
        assert e.getSpeed() == pytest.approx(50 / 3.6, abs=0.01)
    streets = [e for e in net.getEdges(withInternal=False) if e not in gran_via + diagonal]
    assert {round(e.getSpeed() * 3.6) for e in streets} == {30}


def test_grid_junctions_are_chamfered_octagons(net):
    for node in net.getNodes():
        if not node.getID().startswith("g") or node.getID() in ("g0_0", "g8_8"):
            continue
        i, j = (int(v) for v in node.getID()[1:].split("_"))
        if i in (0, SIZE - 1) or j in (0, SIZE - 1) or j == SIZE // 2:
            continue
        shape = Polygon(node.getShape())
        ring = list(shape.exterior.coords)[:-1]
        assert len(ring) == 8, node.getID()
        sides = [(ring[k], ring[(k + 1) % 8]) for k in range(8)]
        chamfers = [math.dist(a, b) for a, b in sides
                    if abs(abs(math.degrees(math.atan2(b[1] - a[1], b[0] - a[0]))) % 90 - 45) < 2]
        assert len(chamfers) == 4 and all(15 < c < 25 for c in chamfers), (node.getID(), chamfers)


def test_traffic_lights_cycle_and_green_wave(net):
    import sumolib

    with_programs = sumolib.net.readNet(str(NET_FILE), withPrograms=True)
    lights = {tls.getID(): tls for tls in with_programs.getTrafficLights()}
    assert len(lights) == len(net.getNodes())  # a light at every junction
    for tls in lights.values():
        program = next(iter(tls.getPrograms().values()))
        assert sum(p.duration for p in program.getPhases()) == 90
    offsets = {e.get("id"): float(e.get("offset", "0"))
               for e in ET.parse(NET_FILE).getroot().iter("tlLogic")}

    def shifts(j: int, eastbound: bool) -> list[float]:
        """Offset of each junction of row j after the one before it, along the row."""
        pairs = [(f"g{i}_{j}", f"g{i + 1}_{j}") for i in range(SIZE - 1)]
        return [(offsets[b] - offsets[a]) % 90 if eastbound else (offsets[a] - offsets[b]) % 90
                for a, b in pairs]

    # a car at the street's limit meets green at every junction: each one a block's
    # driving time (pitch / speed limit, about 16 s) after the one before
    block_time = 133.3 / net.getEdge("R2e0").getSpeed()
    for j, eastbound in ((2, True), (6, True), (1, False), (3, False)):
        row = shifts(j, eastbound)
        assert all(15 <= shift <= 17 for shift in row), (j, row)
        assert np.mean(row) == pytest.approx(block_time, abs=0.2)


def test_default_scenario_route_is_long_and_varied(net):
    scenario = load_scenario(BARCELONA)
    route = resolve_route(scenario, net)
    assert sum(net.getEdge(e).getLength() for e in route) >= 3000.0
    assert any(e.startswith("D") for e in route) and any(e.startswith("R4") for e in route)
    turns = []
    for a, b in itertools.pairwise(route):
        d = (direction(net.getEdge(b)) - direction(net.getEdge(a)) + 180) % 360 - 180
        turns.append(d)
    assert any(d > 30 for d in turns) and any(d < -30 for d in turns)  # left and right
    speeds = {round(net.getEdge(e).getSpeed() * 3.6) for e in route}
    assert speeds == {30, 50}


@pytest.mark.slow
def test_fifteen_minutes_of_default_traffic_without_teleports_or_gridlock(tmp_path):
    import libsumo

    scenario = load_scenario(BARCELONA)
    routes = random_traffic(NET_FILE, tmp_path, scenario.density, scenario.seed, 900.0)
    libsumo.start([str(binaries.binary("sumo")), "-n", str(NET_FILE), "-r", str(routes),
                   "--step-length", "0.1", "--seed", str(scenario.seed), "--no-step-log",
                   "--no-warnings", "--time-to-teleport", "120"])
    teleports = arrived = departed = 0
    try:
        for _ in range(9000):
            libsumo.simulationStep()
            teleports += libsumo.simulation.getStartingTeleportNumber()
            arrived += libsumo.simulation.getArrivedNumber()
            departed += libsumo.simulation.getDepartedNumber()
        halted = sum(libsumo.vehicle.getSpeed(v) < 0.1 for v in libsumo.vehicle.getIDList())
        running = libsumo.vehicle.getIDCount()
    finally:
        libsumo.close()
    assert departed > 100
    assert teleports == 0  # a jam of 120 s would have teleported someone
    assert arrived > 0.6 * departed
    assert halted < 0.7 * max(running, 1)  # waiting at red lights, not locked
