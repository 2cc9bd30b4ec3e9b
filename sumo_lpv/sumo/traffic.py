"""Background traffic: SUMO's randomTrips + duarouter, seeded, at a given density."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from sumo_lpv.errors import ConfigError, SimulationError
from sumo_lpv.sumo import binaries

TRIPS, ROUTES = "traffic.trips.xml", "traffic.rou.xml"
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


def random_traffic(net: Path, out_dir: Path, density: float, seed: int, end: float) -> Path | None:
    """Write ``traffic.rou.xml``: ``density`` vehicles per hour per km of lane, until ``end`` s.

    Returns None for density 0 (no background traffic). randomTrips runs inside ``out_dir``
    and is given the output files by their bare names: the folder's path never enters its
    arguments, duarouter's comma-separated file lists or the XML comment that records the
    options (where ``--`` is not allowed), whatever characters it holds.
    """
    if density <= 0:
        return None
    check_traffic_size(net, density, end)
    out_dir = out_dir.resolve()
    out_dir.mkdir(parents=True, exist_ok=True)
    args = [
        sys.executable, str(binaries.tool("randomTrips.py")),
        "-n", str(net.resolve()), "-o", TRIPS, "-r", ROUTES,
        "--insertion-density", f"{density}", "--seed", str(seed),
        "-b", "0", "-e", f"{end}", "--prefix", "bg", "--validate", "--remove-loops",
        "--min-distance", "300", "--fringe-factor", "5",
        "--trip-attributes", 'departLane="best" departSpeed="max"',
    ]
    result = subprocess.run(args, env=binaries.environment(), capture_output=True, text=True,
                            cwd=out_dir)
    routes = out_dir / ROUTES
    if result.returncode != 0 or not routes.exists():
        detail = (result.stderr or result.stdout).strip().splitlines()
        raise SimulationError(f"{net}: randomTrips failed: "
                              f"{detail[-1] if detail else result.returncode}")
    for leftover in out_dir.glob("traffic.rou.alt.xml"):
        leftover.unlink()
    return routes
