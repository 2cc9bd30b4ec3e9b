"""Background traffic (``sumo.traffic``): randomTrips and duarouter given the network's
routing part (``RoutingGraph.write_routing_part``) draw and route what they draw and route
on the whole network file, the way randomTrips alone does it."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from xml.etree import ElementTree

import pytest
import sumolib

from sumo_lpv.config import load_scenario
from sumo_lpv.errors import SimulationError
from sumo_lpv.run import execute
from sumo_lpv.sumo import binaries
from sumo_lpv.sumo.net_file import read_net_file
from sumo_lpv.sumo.traffic import ROUTES, TRIPS, random_traffic

BARCELONA = (Path(__file__).resolve().parents[1] / "networks" / "barcelona_grid"
             / "barcelona_grid.net.xml")


def _walkways(folder: Path) -> Path:
    """A 4 x 4 signalled grid with sidewalks and crossings (walking areas and crossings
    are edges that stay in the routing part, with connections from them)."""
    folder.mkdir(parents=True, exist_ok=True)
    binaries.run("netgenerate", "--grid", "--grid.number", "4", "--grid.length", "150",
                 "--sidewalks.guess", "--crossings.guess", "--tls.guess", "-o", "walk.net.xml",
                 cwd=folder)
    return folder / "walk.net.xml"


def _islands(folder: Path) -> Path:
    """Two two-way roads of 1 km, 400 m apart and not joined: half of the random pairs
    cannot be routed, and randomTrips draws more (its validation)."""
    folder.mkdir(parents=True, exist_ok=True)
    nodes = "\n".join(f'<node id="{n}" x="{x}" y="{y}" type="priority"/>' for n, x, y in
                      (("A", 0, 0), ("B", 500, 0), ("C", 1000, 0),
                       ("D", 0, 400), ("E", 500, 400), ("F", 1000, 400)))
    edges = "\n".join(f'<edge id="{a}{b}" from="{a}" to="{b}" numLanes="1" speed="13.89"/>'
                      for a, b in ("AB", "BC", "BA", "CB", "DE", "EF", "ED", "FE"))
    (folder / "islands.nod.xml").write_text(f"<nodes>\n{nodes}\n</nodes>\n")
    (folder / "islands.edg.xml").write_text(f"<edges>\n{edges}\n</edges>\n")
    binaries.run("netconvert", "--node-files", "islands.nod.xml", "--edge-files",
                 "islands.edg.xml", "-o", "islands.net.xml", cwd=folder)
    return folder / "islands.net.xml"


def _randomtrips_alone(net: Path, out: Path, density: float, seed: int, end: float) -> None:
    """randomTrips on the whole file, routing with its own duarouter calls (the reference)."""
    out.mkdir(parents=True)
    subprocess.run([
        sys.executable, str(binaries.tool("randomTrips.py")), "-n", str(net), "-o", TRIPS,
        "-r", ROUTES, "--insertion-density", f"{density}", "--seed", str(seed), "-b", "0",
        "-e", f"{end}", "--prefix", "bg", "--validate", "--remove-loops",
        "--min-distance", "300", "--fringe-factor", "5",
        "--trip-attributes", 'departLane="best" departSpeed="max"'],
        env=binaries.environment(), cwd=out, check=True, capture_output=True)


def _body(path: Path) -> str:
    """A route or trip file from its <routes> element on (the tools' comments left out)."""
    text = path.read_text()
    return text[text.index("<routes"):]


@pytest.mark.parametrize("build", [None, _walkways, _islands], ids=["barcelona", "walkways",
                                                                    "islands"])
def test_the_routing_part_gives_the_trips_and_routes_of_the_whole_network(tmp_path, build):
    net = BARCELONA if build is None else build(tmp_path / "net")
    density, seed, end = 60.0, 3, 300.0
    _randomtrips_alone(net, tmp_path / "alone", density, seed, end)
    routes = random_traffic(net, tmp_path / "ours", density, seed, end)
    assert routes == tmp_path / "ours" / ROUTES
    expected = _body(tmp_path / "alone" / ROUTES)
    assert expected.count("<vehicle ") >= 10
    assert _body(routes) == expected
    assert _body(tmp_path / "ours" / TRIPS) == _body(tmp_path / "alone" / TRIPS)
    assert sorted(p.name for p in (tmp_path / "ours").iterdir()) == sorted([ROUTES, TRIPS])


def test_the_routing_part_holds_the_normal_network_without_junction_internals(tmp_path):
    net = _walkways(tmp_path / "net")
    part = tmp_path / "part.net.xml"
    read_net_file(net).write_routing_part(part)
    text = part.read_text()
    assert 'function="internal"' not in text and "<request " not in text
    assert " via=" not in text and " shape=" not in text.split("<junction ", 1)[1]
    assert 'function="walkingarea"' in text and 'function="crossing"' in text
    assert part.stat().st_size < net.stat().st_size / 2
    whole, cut = sumolib.net.readNet(str(net)), sumolib.net.readNet(str(part))

    def edges(n):
        return [(e.getID(), e.getLength(), e.getLaneNumber(), e.is_fringe(),
                 sorted(c.getID() for c in e.getOutgoing()),
                 e.getFromNode().getCoord()) for e in n.getEdges()]

    assert edges(cut) == edges(whole)
    assert cut.getBBoxDiameter() == whole.getBBoxDiameter()


def test_a_failing_tool_is_named_with_the_network_and_leaves_no_routing_part(tmp_path,
                                                                           monkeypatch):
    import tempfile

    net = tmp_path / "bicycles.net.xml"  # no lane for cars: randomTrips stops
    net.write_text(_islands(tmp_path / "net").read_text().replace('<lane id="',
                                                                 '<lane allow="bicycle" id="'))
    scratch = tmp_path / "scratch"  # where randomTrips draws (``TrafficDraw``)
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    with pytest.raises(SimulationError, match=rf"{net.name}: randomTrips failed"):
        random_traffic(net, tmp_path / "out", 30.0, 1, 60.0)
    assert list(scratch.iterdir()) == []


ISLANDS = ({"AB", "BC", "BA", "CB"}, {"DE", "EF", "ED", "FE"})


def test_the_routing_graph_finds_a_way_within_an_island_only(tmp_path):
    graph = read_net_file(_islands(tmp_path / "net"))
    assert graph.routable([("AB", "BA"), ("BA", "BC"), ("DE", "ED"), ("AB", "DE"),
                           ("FE", "CB"), ("AB", "nowhere")], "passenger") == \
        [True, True, True, False, False, False]
    assert graph.routable([("AB", "BC")], "bicycle") == [True]


def test_trips_routed_on_insertion_leave_out_those_without_a_way_and_sumo_takes_them(tmp_path):
    net = _islands(tmp_path / "net")
    trips = random_traffic(net, tmp_path / "ours", 120.0, 1, 300.0, "insertion")
    assert trips == tmp_path / "ours" / TRIPS
    assert sorted(p.name for p in trips.parent.iterdir()) == [TRIPS]
    kept = [(t.get("from"), t.get("to")) for t in ElementTree.parse(trips).iter("trip")]
    assert len(kept) >= 5
    assert all(any({a, b} <= island for island in ISLANDS) for a, b in kept)
    # every trip left has a way: SUMO, which stops at a trip it cannot route, runs them all
    binaries.run("sumo", "-n", str(net), "-r", str(trips), "--end", "400",
                 "--no-step-log", "true", "--no-warnings", "true")


def test_a_run_with_traffic_routed_on_insertion_drives_among_it(tmp_path):
    scenario = load_scenario(BARCELONA.parent, {"duration": 60.0, "density": 60.0,
                                                "traffic_routing": "insertion",
                                                "output": {"plots": False}})
    summary = execute(scenario, tmp_path / "run").summary
    assert summary["status"] == "duration_reached"
    assert summary["mean_vehicles"] > 10 and summary["collisions"] == 0
    saved = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert saved["status"] == summary["status"]
    assert (tmp_path / "run" / "traffic" / TRIPS).exists()
    assert not (tmp_path / "run" / "traffic" / ROUTES).exists()


def test_bad_input_found_while_randomtrips_draws_stops_it_and_leaves_nothing(
        tmp_path, monkeypatch):
    """The traffic is drawn while the ego's route and path are built (``TrafficDraw``);
    a route that does not fit the network ends the draw: no process, no scratch folder, no
    run folder."""
    import tempfile

    from sumo_lpv.errors import RouteError

    net = _islands(tmp_path / "net")
    scratch = tmp_path / "scratch"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    started: list[subprocess.Popen] = []
    popen = subprocess.Popen

    def recording(*args, **kwargs):
        started.append(popen(*args, **kwargs))
        return started[-1]

    monkeypatch.setattr(subprocess, "Popen", recording)
    scenario = load_scenario(net, {"density": 120.0, "duration": 60.0,
                                   "ego": {"route": ["AB", "nowhere"]}})
    with pytest.raises(RouteError, match="nowhere"):
        execute(scenario, tmp_path / "out")
    assert len(started) == 1 and started[0].poll() is not None  # randomTrips, ended
    assert list(scratch.iterdir()) == []
    assert not (tmp_path / "out").exists()


def _alive_in_session(session: int) -> list[int]:
    """Processes of the session (Linux's /proc), zombies left out."""
    alive = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[3]) == session and fields[0] != "Z":
            alive.append(int(stat.parent.name))
    return alive


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads Linux's /proc")
def test_a_cancelled_draw_stops_what_randomtrips_runs_too(tmp_path, monkeypatch):
    """randomTrips runs duarouter to validate its trips: a cancelled draw stops both (a
    stand-in randomTrips that starts a child and sleeps)."""
    import time

    from sumo_lpv.sumo import traffic

    net = _islands(tmp_path / "net")
    stand_in = tmp_path / "randomTrips.py"
    stand_in.write_text("import subprocess, sys, time\n"
                        "subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(60)'])\n"
                        "time.sleep(60)\n")
    monkeypatch.setattr(traffic.binaries, "tool", lambda name: stand_in)
    draw = traffic.draw_traffic(net, 120.0, 1, 300.0)
    assert draw is not None and draw._process is not None
    session = draw._process.pid
    deadline = time.monotonic() + 20.0
    while len(_alive_in_session(session)) < 2 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert len(_alive_in_session(session)) == 2
    draw.cancel()
    deadline = time.monotonic() + 5.0
    while _alive_in_session(session) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert _alive_in_session(session) == []
