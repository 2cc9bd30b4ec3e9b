"""Cost of a fleet of LPV-driven vehicles against the same vehicles left to SUMO's driver:
``python benchmarks/bench_fleet.py [--duration S] [--sizes 1,10,30,100] [--repeats N]``.

networks/barcelona_grid at its scenario's density and seed, one background traffic
(generated once), the same LPV ego and the same simulated window in every run. The
baseline run has no fleet: every background vehicle is driven by SUMO. A fleet run of size
N puts at most N background vehicles under the LPV cascade (``[fleet] count = N``; they
join as SUMO inserts them, so early in the window, and whenever the network holds fewer,
the fleet is smaller: the mean fleet size is printed). Each run is a fresh child process;
the best of ``--repeats`` loop times is taken per kind.

Printed per size: the simulation loop's wall time (SUMO start to close, first-call loading
of the compiled code included) per simulated second, the real-time factor, the ratio to the
baseline loop, and the marginal cost per fleet vehicle per 0.1 s step:
(loop - baseline loop) / (fleet vehicle-steps). Run it on a machine nobody else is timing
on; on a shared machine the figures are noisy.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_run import child
from machine import describe

ROOT = Path(__file__).resolve().parents[1]
NETWORK = ROOT / "networks" / "barcelona_grid"


def fleet_run(count: int, duration: float, routes: str, out: str, queue) -> None:
    """One run with a fleet of at most ``count`` vehicles (0: none)."""
    import pandas as pd

    from sumo_lpv.config import load_scenario
    from sumo_lpv.run import execute

    overrides: dict = {"duration": duration, "density": 0.0, "routes": [routes],
                       "output": {"plots": False}}
    if count:
        overrides["fleet"] = {"count": count}
    summary = execute(load_scenario(NETWORK, overrides), Path(out)).summary
    vehicle_steps = 0
    if count:
        vehicle_steps = len(pd.read_parquet(Path(out) / "fleet_trajectory.parquet",
                                            columns=["time_s"]))
    queue.put({"loop": summary["wall_time_s"], "sim": summary["sim_time_s"],
               "vehicle_steps": vehicle_steps, "vehicles": summary["mean_vehicles"],
               "status": summary["status"],
               "ego_collisions": summary["collisions"],
               "fleet_collisions": summary.get("fleet_collisions", 0)})


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=300.0, help="simulated seconds")
    parser.add_argument("--sizes", default="1,10,30,100", help="fleet sizes, comma-separated")
    parser.add_argument("--repeats", type=int, default=1)
    args = parser.parse_args()
    from sumo_lpv.config import load_scenario
    from sumo_lpv.sumo.traffic import random_traffic

    sizes = [int(n) for n in args.sizes.split(",")]
    print(f"machine: {describe()}")
    scenario = load_scenario(NETWORK)
    with tempfile.TemporaryDirectory() as tmp:
        routes = str(random_traffic(scenario.network, Path(tmp), scenario.density,
                                    scenario.seed, args.duration))
        results: dict[int, list[dict]] = {n: [] for n in [0, *sizes]}
        for k in range(args.repeats):
            for n in [0, *sizes]:
                results[n].append(child(fleet_run, n, args.duration, routes,
                                        str(Path(tmp) / f"r{k}_{n}")))
    best = {n: min(runs, key=lambda r: r["loop"]) for n, runs in results.items()}
    base = best[0]
    steps = base["sim"] / 0.1
    print(f"barcelona_grid, density {scenario.density}, seed {scenario.seed}: "
          f"{base['sim']:.1f} s simulated, mean vehicles {base['vehicles']:.0f}, "
          f"best of {args.repeats}")
    print(f"{'fleet':>6} {'mean size':>9} {'loop s':>7} {'s / sim s':>9} {'x real':>7} "
          f"{'ratio':>6} {'us/veh/step':>11}  status")
    for n, r in best.items():
        size = r["vehicle_steps"] / steps
        marginal = ((r["loop"] - base["loop"]) / r["vehicle_steps"] * 1e6
                    if r["vehicle_steps"] else float("nan"))
        print(f"{n:6d} {size:9.1f} {r['loop']:7.2f} {r['loop'] / r['sim']:9.4f} "
              f"{r['sim'] / r['loop']:7.1f} {r['loop'] / base['loop']:6.2f} {marginal:11.1f}  "
              f"{r['status']}, collisions: ego {r['ego_collisions']}, "
              f"fleet {r['fleet_collisions']}")


if __name__ == "__main__":
    main()
