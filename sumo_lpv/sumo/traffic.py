"""Background traffic: SUMO's randomTrips + duarouter, seeded, at a given density."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from sumo_lpv.sumo import binaries


def random_traffic(net: Path, out_dir: Path, density: float, seed: int, end: float) -> Path | None:
    """Write ``traffic.rou.xml``: ``density`` vehicles per hour per km of lane, until ``end`` s.

    Returns None for density 0 (no background traffic).
    """
    if density <= 0:
        return None
    out_dir = out_dir.resolve()
    out_dir.mkdir(parents=True, exist_ok=True)
    net = net.resolve()
    trips, routes = out_dir / "traffic.trips.xml", out_dir / "traffic.rou.xml"
    args = [
        sys.executable, str(binaries.tool("randomTrips.py")),
        "-n", str(net), "-o", str(trips), "-r", str(routes),
        "--insertion-density", f"{density}", "--seed", str(seed),
        "-b", "0", "-e", f"{end}", "--prefix", "bg", "--validate", "--remove-loops",
        "--min-distance", "300", "--fringe-factor", "5",
        "--trip-attributes", 'departLane="best" departSpeed="max"',
    ]
    result = subprocess.run(args, env=binaries.environment(), capture_output=True, text=True,
                            cwd=out_dir)
    if result.returncode != 0 or not routes.exists():
        detail = (result.stderr or result.stdout).strip().splitlines()
        raise RuntimeError(f"randomTrips failed: {detail[-1] if detail else result.returncode}")
    for leftover in out_dir.glob("traffic.rou.alt.xml"):
        leftover.unlink()
    return routes
