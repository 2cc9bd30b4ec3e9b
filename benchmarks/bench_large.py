"""A large city: time to the first step and peak memory of a run of one LPV ego against
SUMO's own load of the same network: ``python benchmarks/bench_large.py [--grid N]
[--density D] [--routing duarouter|insertion] [--repeats K]``.

The network is built here, in a temporary folder: ``netgenerate --grid`` with N x N
junctions, 100 m apart (default 88: 30 624 normal edges, 182 680 with the internal ones,
83 MB of XML). Each measurement is a fresh child process (spawned; libsumo holds one
simulation per process), with Python and libsumo imported before the clock starts:

- SUMO's own load: ``libsumo.start`` with the network alone, and one step;
- sumo-lpv: ``run.execute`` on the network (a random route by the seed, no background
  traffic unless ``--density``, routed as ``--routing`` says: the scenario's
  ``traffic_routing``; no plots), from the call until its first SUMO step (the progress
  callback, which then ends the run).

Peak memory is the child's maximum resident set size (getrusage; the tools sumo-lpv runs
as processes of their own are not in it: randomTrips, beside the run while it builds the
ego's route and path, and duarouter after it; their peaks, from ``/usr/bin/time -f %M``,
are in the README). The kinds alternate; the best of
``--repeats`` wall times and the largest peaks are reported, with their ratios (targets,
issue 15: both <= 2).
"""

from __future__ import annotations

import argparse
import resource
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_run import child
from bench_start import to_first_step
from machine import describe


def _peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # Linux: kB


def sumo_load(net: str, queue) -> None:
    import libsumo

    start = time.perf_counter()
    libsumo.start(["sumo", "-n", net, "--no-step-log", "true", "--no-warnings", "true"])
    libsumo.simulationStep()
    queue.put({"wall": time.perf_counter() - start, "peak": _peak_mb()})
    libsumo.close()


def lpv_load(net: str, density: float, routing: str, out: str, queue) -> None:
    import libsumo  # noqa: F401 (imported before the clock, as in sumo_load)

    from sumo_lpv.config import load_scenario

    overrides = {"duration": 60.0, "density": density, "seed": 1,
                 "traffic_routing": routing, "output": {"plots": False}}
    queue.put(to_first_step(lambda: load_scenario(Path(net), overrides), Path(out),
                            lambda: {"peak": _peak_mb()}))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", type=int, default=88, help="junctions per side")
    parser.add_argument("--density", type=float, default=0.0,
                        help="background vehicles / h / km of lane (default none)")
    parser.add_argument("--routing", choices=["duarouter", "insertion"], default="duarouter",
                        help="traffic_routing of the random traffic (default duarouter)")
    parser.add_argument("--repeats", type=int, default=1)
    args = parser.parse_args()
    from sumo_lpv.sumo import binaries

    print(f"machine: {describe()}")
    with tempfile.TemporaryDirectory() as tmp:
        net = str(Path(tmp) / "large_grid.net.xml")
        binaries.run("netgenerate", "--grid", "--grid.number", str(args.grid),
                     "--grid.length", "100", "-o", net)
        size_mb = Path(net).stat().st_size / 1e6
        sumo, lpv = [], []
        for k in range(args.repeats):
            sumo.append(child(sumo_load, net))
            lpv.append(child(lpv_load, net, args.density, args.routing,
                             str(Path(tmp) / f"run{k}")))
    wall_s, wall_l = min(r["wall"] for r in sumo), min(r["wall"] for r in lpv)
    peak_s, peak_l = max(r["peak"] for r in sumo), max(r["peak"] for r in lpv)
    print(f"netgenerate --grid {args.grid} x {args.grid} ({size_mb:.0f} MB), density "
          f"{args.density:g}, traffic routed by {args.routing}, best of {args.repeats}")
    print(f"{'':24} {'to first step s':>15} {'peak MB':>8}")
    print(f"{'SUMO alone':24} {wall_s:15.1f} {peak_s:8.0f}")
    print(f"{'sumo-lpv run, one ego':24} {wall_l:15.1f} {peak_l:8.0f}")
    print(f"{'ratio (target <= 2)':24} {wall_l / wall_s:15.2f} {peak_l / peak_s:8.2f}")


if __name__ == "__main__":
    main()
