"""Corners and the lane beside: ``python benchmarks/bench_corner_room.py [--routes N]``.

For N random routes (``network.random_route``, seed 1) on each network, the ego's reference
path as a run builds it (``ego.reference_path``): routes refused (no drivable path), and
per route the largest overhang [m] of the car's body, centred on the path, over the line
into a lane beside of the same direction (lanes of the edge the path changes lanes on are
left out: there it crosses by design), and of the body over its own lane where it may
stand before a junction (``network.standing_overhang``). Counted: routes with an overhang
over 0.3 m. The networks: barcelona_grid, the Berlin scenario's network where it is
beside the repository (``../shared``), and netgenerate's rand (two and three lanes),
spider (two lanes) and grid (three lanes), built here. Also the time the paths took to
build (the first includes importing what rounding a corner needs).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from machine import describe

from sumo_lpv.sumo import binaries

ROOT = Path(__file__).resolve().parents[1]
BERLIN = ROOT.parent / "shared" / "networks" / "berlin_doerpfeldstr" / "net.net.xml.gz"
GENERATED = {  # name: netgenerate arguments
    "rand2": ["--rand", "--rand.iterations", "150", "-L", "2", "--seed", "3"],
    "spider2": ["--spider", "--spider.arm-number", "7", "--spider.circle-number", "5",
                "-L", "2"],
    "grid3": ["--grid", "--grid.number", "6", "-L", "3", "--grid.length", "120"],
    "rand3": ["--rand", "--rand.iterations", "150", "-L", "3", "--seed", "5",
              "--rand.min-angle", "20"],
}
OVERHANG = 0.3  # m


def overhang(net, route: list[str], path, width: float) -> float:
    """Largest overhang [m] of a body ``width`` m wide centred on ``path`` over the line
    into a lane beside of the same direction, on the route's edges without a lane change."""
    import shapely

    from sumo_lpv.sumo.network import choose_lanes

    plan = dict(zip(route, choose_lanes(net, route, "passenger"), strict=True))
    worst = 0.0
    p = path.path
    for j in range(0, len(p.x), 2):
        edge_id, index = path.label(float(p.s[j]))
        if edge_id.startswith(":") or plan[edge_id][0] != plan[edge_id][1]:
            continue
        edge = net.getEdge(edge_id)
        lane = edge.getLane(index)
        line = shapely.LineString(lane.getShape())
        point = shapely.Point(p.x[j], p.y[j])
        at = line.project(point)
        a, b = line.interpolate(max(at - 0.5, 0.0)), line.interpolate(min(at + 0.5, line.length))
        left = (b.x - a.x) * (p.y[j] - a.y) - (b.y - a.y) * (p.x[j] - a.x) > 0.0
        beside = index + (1 if left else -1)
        if 0 <= beside < len(edge.getLanes()) and edge.getLane(beside).allows("passenger"):
            worst = max(worst, line.distance(point) + 0.5 * width - 0.5 * lane.getWidth())
    return worst


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--routes", type=int, default=40)
    args = parser.parse_args()

    from sumo_lpv.config import load_scenario
    from sumo_lpv.ego import reference_path
    from sumo_lpv.errors import RouteError
    from sumo_lpv.lpv.design import load_design
    from sumo_lpv.sumo.network import random_route, read_net, standing_overhang
    from sumo_lpv.vehicle import BodyGeometry

    planner = load_scenario(ROOT / "networks" / "barcelona_grid").planner
    params, body = load_design().settings.vehicle, BodyGeometry()
    width = body.width
    print(describe())
    with tempfile.TemporaryDirectory() as tmp:
        networks = {"barcelona_grid": ROOT / "networks" / "barcelona_grid" /
                    "barcelona_grid.net.xml"}
        if BERLIN.exists():
            networks["berlin"] = BERLIN
        for name, options in GENERATED.items():
            networks[name] = Path(tmp) / f"{name}.net.xml"
            binaries.run("netgenerate", *options, "-o", str(networks[name]))
        for name, file in networks.items():
            net = read_net(file)
            rng = np.random.default_rng(1)
            refused, worst, standing, building = 0, [], [], 0.0
            for _ in range(args.routes):
                route = random_route(net, rng, 300.0, "passenger")
                start = time.perf_counter()
                try:
                    path = reference_path(net, route, params, planner)
                except RouteError:
                    refused += 1
                    continue
                finally:
                    building += time.perf_counter() - start
                worst.append(overhang(net, route, path, width))
                standing.append(standing_overhang(net, path, body.cog_to_front(params),
                                                  body.length(params), width))
            over = sum(w > OVERHANG for w in worst)
            stands = sum(w > OVERHANG for w in standing)
            print(f"{name}: {args.routes} routes, refused {refused}, overhang over "
                  f"{OVERHANG} m into a lane beside: {over} (largest {max(worst):.2f} m), over its "
                  f"lane where it stands at a junction: {stands} (largest "
                  f"{max(standing):.2f} m); paths built in {building:.1f} s")


if __name__ == "__main__":
    main()
