"""Background traffic: SUMO's randomTrips + duarouter, seeded, at a given density."""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn
from xml.etree import ElementTree

from sumo_lpv.errors import ConfigError, SimulationError
from sumo_lpv.sumo import binaries

if TYPE_CHECKING:
    from sumo_lpv.sumo.net_file import RoutingGraph

TRIPS, ROUTES = "traffic.trips.xml", "traffic.rou.xml"
ROUTING_NET = "traffic.net.xml"  # the network's routing part, while randomTrips runs
ROUTING_NET_ROUTES = "traffic.net.rou.xml"  # randomTrips' routes on it, not used
_OUT, _ERR = "randomTrips.out", "randomTrips.err"  # what it prints, in the scratch folder
TRIP_VCLASS = "passenger"  # of randomTrips' trips (no vehicle type given)
MAX_VEHICLES = 250_000  # one run's random trips at most (~50 MB of routes); the default
# run inserts ~600


def expected_vehicles(net: Path, density: float, end: float) -> float:
    """Vehicles randomTrips inserts: ``density`` per hour per km of lane, over ``end`` s."""
    from sumo_lpv.sumo.net_file import read_net_file

    lanes_km = read_net_file(net).lane_length() / 1000.0
    return density * lanes_km * end / 3600.0


def check_traffic_size(net: Path, density: float, end: float) -> None:
    """ConfigError when the traffic would exceed MAX_VEHICLES."""
    vehicles = expected_vehicles(net, density, end)
    if vehicles > MAX_VEHICLES:
        raise ConfigError(f"{net}: keys 'density' and 'duration': {density:g} vehicles / h / km "
                          f"of lane for {end:g} s would insert {vehicles:.0f} vehicles, more "
                          f"than {MAX_VEHICLES}")


def random_traffic(net: Path, out_dir: Path, density: float, seed: int, end: float,
                   routing: str = "duarouter") -> Path | None:
    """Write the background traffic: ``density`` vehicles per hour per km of lane, until
    ``end`` s; its file for SUMO (None for density 0: no background traffic).
    ``draw_traffic(...).into(out_dir)``: see ``TrafficDraw``."""
    draw = draw_traffic(net, density, seed, end, routing)
    return draw.into(out_dir) if draw is not None else None


def draw_traffic(net: Path, density: float, seed: int, end: float,
                 routing: str = "duarouter") -> TrafficDraw | None:
    """randomTrips started on ``net``'s traffic (None for density 0); ConfigError at once
    when it would exceed MAX_VEHICLES (see ``TrafficDraw``)."""
    if density <= 0:
        return None
    check_traffic_size(net, density, end)
    return TrafficDraw(net, density, seed, end, routing)


class TrafficDraw:
    """A run's background traffic while randomTrips draws it, in a process of its own in a
    scratch folder: started as soon as the network is read, it runs beside the building of
    the ego's route and path (on a large city, seconds of the time to the first step);
    ``into`` waits for it and finishes the traffic in the run's folder, ``cancel`` stops it
    with the duarouter it runs to validate (bad input found meanwhile: no process and no
    scratch folder are left).

    randomTrips draws the trips (``traffic.trips.xml``) on the network's routing part
    (``RoutingGraph.write_routing_part``, in the scratch folder: the same trips as on the
    whole file, read in a fraction of the time). ``routing``:

    - ``duarouter``: randomTrips validates them there (drawing more for those duarouter
      cannot route) and duarouter routes them on the whole network, as randomTrips alone
      would (without a junction's internal lanes it chooses otherwise between routes of
      about equal length), dropping loops at a route's ends: ``traffic.rou.xml``;
    - ``insertion``: the trips the routing graph finds no way for are left out (not drawn
      again: where parts of a network cannot be reached, fewer than ``density``) and SUMO
      routes each as it inserts it (without the loops removed, and without duarouter's
      load of the whole network before the first step: for large networks).

    The tools run inside their folders and are given its files by their bare names: the
    folder's path never enters their arguments, duarouter's comma-separated file lists or
    the XML comment that records the options (where ``--`` is not allowed), whatever
    characters it holds.
    """

    def __init__(self, net: Path, density: float, seed: int, end: float,
                 routing: str) -> None:
        from sumo_lpv.sumo.net_file import read_net_file

        self.net, self.routing = net, routing
        self.graph = read_net_file(net)
        self._process: subprocess.Popen | None = None
        self._scratch = tempfile.TemporaryDirectory(prefix="sumo-lpv-traffic-",
                                                    ignore_cleanup_errors=True)
        folder = Path(self._scratch.name)
        try:
            self.graph.write_routing_part(folder / ROUTING_NET)
            validation = ["-r", ROUTING_NET_ROUTES, "--validate", "--remove-loops"] \
                if routing == "duarouter" else ["--no-validate"]
            args = [sys.executable, str(binaries.tool("randomTrips.py")),
                    "-n", ROUTING_NET, "-o", TRIPS, *validation,
                    "--insertion-density", f"{density}", "--seed", str(seed),
                    "-b", "0", "-e", f"{end}", "--prefix", "bg",
                    "--min-distance", "300", "--fringe-factor", "5",
                    "--trip-attributes", 'departLane="best" departSpeed="max"']
            with (folder / _OUT).open("w") as out, (folder / _ERR).open("w") as err:
                # a session of its own: ``cancel`` stops randomTrips with the duarouter it
                # runs to validate the trips
                self._process = subprocess.Popen(args, env=binaries.environment(),
                                                 stdout=out, stderr=err, cwd=folder,
                                                 start_new_session=os.name == "posix")
        except BaseException:
            self.cancel()
            raise

    def into(self, out_dir: Path) -> Path:
        """Wait for randomTrips, then the traffic's file for SUMO in ``out_dir`` (created);
        SimulationError naming the network when a tool fails."""
        if self._process is None:
            raise RuntimeError("the traffic's draw was cancelled or finished")
        folder = Path(self._scratch.name)
        try:
            code = self._process.wait()
            self._process = None
            if code != 0:
                said = (folder / _ERR).read_text() or (folder / _OUT).read_text()
                _failed(self.net, "randomTrips", said, code)
            out_dir = out_dir.resolve()
            out_dir.mkdir(parents=True, exist_ok=True)
            trips = out_dir / TRIPS
            shutil.move(folder / TRIPS, trips)
        finally:
            self.cancel()
        if self.routing == "insertion":
            _drop_unroutable(self.graph, trips)
            return trips
        _tool(self.net, "duarouter", [
            str(binaries.binary("duarouter")), "-n", str(self.net.resolve()), "-r", TRIPS,
            "-o", ROUTES, "--ignore-errors", "--remove-loops", "--alternatives-output", "NUL",
            "--no-step-log", "--no-warnings"], out_dir)
        return out_dir / ROUTES

    def cancel(self) -> None:
        """Stop randomTrips (and what it runs) if it still runs; remove the scratch folder."""
        if self._process is not None:
            if os.name == "posix":
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(self._process.pid, signal.SIGKILL)
            else:
                self._process.kill()
            self._process.wait()
            self._process = None
        self._scratch.cleanup()


def _drop_unroutable(graph: RoutingGraph, trips: Path) -> None:
    """Rewrite ``trips`` without the trips that have no way from their first edge to their
    last for TRIP_VCLASS (``RoutingGraph.routable``)."""
    tree = ElementTree.parse(trips)
    root = tree.getroot()
    drawn = [element for element in root if element.tag == "trip"]
    ways = graph.routable([(t.get("from", ""), t.get("to", "")) for t in drawn], TRIP_VCLASS)
    dropped = {id(t) for t, way in zip(drawn, ways, strict=True) if not way}
    root[:] = [element for element in root if id(element) not in dropped]
    tree.write(trips, encoding="UTF-8", xml_declaration=True)


def _tool(net: Path, name: str, args: list[str], cwd: Path) -> None:
    """Run one of SUMO's tools in ``cwd``; SimulationError naming ``net`` when it fails."""
    result = subprocess.run(args, env=binaries.environment(), capture_output=True, text=True,
                            cwd=cwd)
    if result.returncode != 0:
        _failed(net, name, result.stderr or result.stdout, result.returncode)


def _failed(net: Path, name: str, said: str, code: int) -> NoReturn:
    """SimulationError: the tool ``name`` failed on ``net`` (the last line it printed)."""
    detail = said.strip().splitlines()
    raise SimulationError(f"{net}: {name} failed: {detail[-1] if detail else code}")
