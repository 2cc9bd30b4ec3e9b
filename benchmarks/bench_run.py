"""Run cost of the LPV ego against the same run with SUMO's own driver: ``python
benchmarks/bench_run.py [--duration S] [--repeats N]``.

Same network (networks/barcelona_grid), seed, traffic and ego route. Each run is a fresh
child process (libsumo holds one simulation per process), the two kinds alternate, and
the wall time of the simulation loop (start of SUMO to its close, traffic generation
excluded) is reported as the best of ``--repeats``, with the ratio and the real-time
factor. Target: ratio <= 1.3 at the default density.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from machine import describe

ROOT = Path(__file__).resolve().parents[1]
NETWORK = ROOT / "networks" / "barcelona_grid"


def lpv_run(duration: float, routes: str, out: str, queue) -> None:
    from sumo_lpv.config import load_scenario
    from sumo_lpv.run import execute

    scenario = load_scenario(NETWORK, {"duration": duration, "density": 0.0,
                                       "routes": [routes], "output": {"plots": False}})
    start = time.perf_counter()
    summary = execute(scenario, Path(out)).summary
    queue.put((time.perf_counter() - start, summary["sim_time_s"], summary["mean_vehicles"]))


def sumo_driver_run(duration: float, routes: str, queue) -> None:
    from sumo_lpv.config import load_scenario
    from sumo_lpv.run import resolve_route, sumo_args
    from sumo_lpv.sumo.backend import ApiBackend
    from sumo_lpv.sumo.network import read_net

    scenario = load_scenario(NETWORK, {"duration": duration, "density": 0.0,
                                       "routes": [routes]})
    route = resolve_route(scenario, read_net(scenario.network))
    backend = ApiBackend("libsumo")
    start = time.perf_counter()
    backend.start(sumo_args(scenario, [Path(routes)]))
    backend.add_vehicle_type("ego_type", 3.0, 1.6, 2.5)
    backend.add_vehicle("ego", route, 0.0, "ego_type")
    counts = []
    inserted = False
    while backend.time() < duration:
        backend.step()
        counts.append(backend.vehicle_count())
        present = backend.has_vehicle("ego")
        if inserted and not present:
            break  # arrived
        inserted = inserted or present
    sim_time = backend.time()
    backend.close()
    queue.put((time.perf_counter() - start, sim_time, sum(counts) / max(len(counts), 1)))


def child(target, *args):
    queue = mp.get_context("spawn").Queue()
    process = mp.get_context("spawn").Process(target=target, args=(*args, queue))
    process.start()
    result = queue.get()
    process.join()
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=600.0)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    from sumo_lpv.config import load_scenario
    from sumo_lpv.sumo.traffic import random_traffic

    print(f"machine: {describe()}")
    scenario = load_scenario(NETWORK)
    with tempfile.TemporaryDirectory() as tmp:
        routes = random_traffic(scenario.network, Path(tmp), scenario.density, scenario.seed,
                                args.duration)
        lpv, driver = [], []
        for k in range(args.repeats):
            lpv.append(child(lpv_run, args.duration, str(routes), str(Path(tmp) / f"r{k}")))
            driver.append(child(sumo_driver_run, args.duration, str(routes)))
    best_lpv, best_driver = min(lpv), min(driver)
    print(f"barcelona_grid, density {scenario.density}, seed {scenario.seed}, "
          f"up to {args.duration:.0f} s simulated, best of {args.repeats}")
    print(f"LPV ego:          wall {best_lpv[0]:6.2f} s for {best_lpv[1]:6.1f} s simulated "
          f"(real-time factor {best_lpv[1] / best_lpv[0]:5.1f}x, mean vehicles "
          f"{best_lpv[2]:.0f})")
    print(f"SUMO-driven ego:  wall {best_driver[0]:6.2f} s for {best_driver[1]:6.1f} s "
          f"simulated (real-time factor {best_driver[1] / best_driver[0]:5.1f}x)")
    per_lpv = best_lpv[0] / best_lpv[1]
    per_driver = best_driver[0] / best_driver[1]
    print(f"ratio of wall time per simulated second, LPV / SUMO driver: "
          f"{per_lpv / per_driver:.2f}   target 1.3")


if __name__ == "__main__":
    main()
