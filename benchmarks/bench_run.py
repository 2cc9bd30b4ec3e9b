"""Run cost of the LPV ego against the same run with SUMO's own driver: ``python
benchmarks/bench_run.py [--duration S] [--repeats N]``.

Same network (networks/barcelona_grid, its scenario's density and seed), the same
background traffic (generated once), the same ego route, and the same simulated interval:
the LPV run goes until its ego completes the route (or ``--duration``), and the run with
SUMO's driver is stepped to that same simulated time (its ego arrives a little earlier and
is then gone, as in any SUMO run). Both loops keep the books a run's summary needs (the
number of vehicles, collisions and teleports every step); the SUMO-driven one does nothing
else. Each run is a fresh child process (libsumo holds one simulation per process); the
kinds alternate and the best of ``--repeats`` is reported.

A third run replays the LPV run's own trajectory.csv: the same moveToXY (keepRoute 3) and
setSpeed every step, nothing else (no planner, controller, plant, queries or logging). It
is what the actuation the issue prescribes costs by itself: SUMO matches each position
against every lane of the ego's whole route, and a remote-controlled vehicle makes SUMO's
own step dearer.

Two wall times per run: the simulation loop (SUMO start to close) and the whole run (from
reading the network, so with building the ego's path, the controller and loading the
compiled code for the LPV run). The ratio that has the target (<= 1.3, issue 4) is the
loop's; the whole run's is printed beside it.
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

    start = time.perf_counter()
    scenario = load_scenario(NETWORK, {"duration": duration, "density": 0.0,
                                       "routes": [routes], "output": {"plots": False}})
    summary = execute(scenario, Path(out)).summary
    queue.put({"loop": summary["wall_time_s"], "whole": time.perf_counter() - start,
               "sim": summary["sim_time_s"], "vehicles": summary["mean_vehicles"],
               "status": summary["status"]})


def sumo_driver_run(until: float, routes: str, queue) -> None:
    from sumo_lpv.config import load_scenario
    from sumo_lpv.run import resolve_route, sumo_args
    from sumo_lpv.sumo.backend import ApiBackend
    from sumo_lpv.sumo.network import read_net

    start = time.perf_counter()
    scenario = load_scenario(NETWORK, {"duration": until, "density": 0.0, "routes": [routes]})
    route = resolve_route(scenario, read_net(scenario.network))
    backend = ApiBackend("libsumo")
    loop_start = time.perf_counter()
    backend.start(sumo_args(scenario, [Path(routes)]))
    backend.add_vehicle_type("ego_type", 3.0, 1.6, 2.5)
    backend.add_vehicle("ego", route, 0.0, "ego_type")
    counts = []
    collisions = teleports = 0
    arrived = None
    while backend.time() < until - 1e-6:
        backend.step()
        counts.append(backend.vehicle_count())
        collisions += sum("ego" in c[:2] for c in backend.collisions())
        teleports += len(backend.teleported())
        if arrived is None and counts[-1] and not backend.has_vehicle("ego"):
            arrived = backend.time()
    sim_time = backend.time()
    backend.close()
    end = time.perf_counter()
    queue.put({"loop": end - loop_start, "whole": end - start, "sim": sim_time,
               "vehicles": sum(counts) / max(len(counts), 1), "arrived": arrived})


def replay_run(until: float, routes: str, trajectory: str, queue) -> None:
    import csv

    from sumo_lpv.config import load_scenario
    from sumo_lpv.lpv.design import load_design
    from sumo_lpv.run import EGO_TYPE, resolve_route, sumo_args
    from sumo_lpv.sumo.backend import ApiBackend
    from sumo_lpv.sumo.network import read_net
    from sumo_lpv.vehicle import BodyGeometry

    start = time.perf_counter()
    scenario = load_scenario(NETWORK, {"duration": until, "density": 0.0, "routes": [routes]})
    route = resolve_route(scenario, read_net(scenario.network))
    with open(trajectory, newline="") as f:
        poses = [(float(r["time_s"]), float(r["x_m"]), float(r["y_m"]), float(r["yaw_rad"]),
                  float(r["speed_mps"]), r["edge"], int(r["lane"])) for r in csv.DictReader(f)]
    params, body = load_design().settings.vehicle, BodyGeometry()
    backend = ApiBackend("libsumo", cog_to_front=body.cog_to_front(params))
    loop_start = time.perf_counter()
    backend.start(sumo_args(scenario, [Path(routes)]))
    backend.add_vehicle_type(EGO_TYPE, body.length(params), body.width,
                             scenario.planner.min_gap)
    backend.add_vehicle("ego", route, scenario.ego.depart, EGO_TYPE)
    while not backend.has_vehicle("ego"):
        backend.step()
    backend.take_control("ego")
    k = 0
    while backend.time() < until - 1e-6 and k < len(poses):
        now = backend.time()
        while k + 1 < len(poses) and poses[k][0] < now - 1e-6:
            k += 1
        _, x, y, yaw, speed, edge, lane = poses[k]
        backend.place("ego", x, y, yaw, speed, edge, lane)
        backend.step()
        k += 1
    sim_time = backend.time()
    backend.close()
    end = time.perf_counter()
    queue.put({"loop": end - loop_start, "whole": end - start, "sim": sim_time,
               "vehicles": float("nan")})


def child(target, *args) -> dict:
    """``target(*args, queue)`` in a fresh process (one libsumo per process); what it puts
    on the queue."""
    context = mp.get_context("spawn")
    queue = context.Queue()
    process = context.Process(target=target, args=(*args, queue))
    process.start()
    result = queue.get()
    process.join()
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=None,
                        help="simulated seconds at most (default: the scenario's)")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    from sumo_lpv.config import load_scenario
    from sumo_lpv.sumo.traffic import random_traffic

    print(f"machine: {describe()}")
    scenario = load_scenario(NETWORK)
    duration = args.duration or scenario.duration
    with tempfile.TemporaryDirectory() as tmp:
        routes = random_traffic(scenario.network, Path(tmp), scenario.density, scenario.seed,
                                duration)
        lpv, driver, replay = [], [], []
        for k in range(args.repeats):
            out = Path(tmp) / f"r{k}"
            lpv.append(child(lpv_run, duration, str(routes), str(out)))
            driver.append(child(sumo_driver_run, lpv[-1]["sim"], str(routes)))
            replay.append(child(replay_run, lpv[-1]["sim"], str(routes),
                                str(out / "trajectory.csv")))
    best_lpv = min(lpv, key=lambda r: r["loop"])
    best_driver = min(driver, key=lambda r: r["loop"])
    best_replay = min(replay, key=lambda r: r["loop"])
    sim = best_lpv["sim"]
    print(f"barcelona_grid, density {scenario.density}, seed {scenario.seed}: {sim:.1f} s "
          f"simulated by both (LPV run: {best_lpv['status']}; SUMO's driver's ego arrived at "
          f"{best_driver['arrived'] or float('nan'):.1f} s), best of {args.repeats}")
    for name, r in (("LPV ego", best_lpv), ("SUMO-driven ego", best_driver),
                    ("actuation replay", best_replay)):
        print(f"{name:16s} loop {r['loop']:6.2f} s (real-time factor {r['sim'] / r['loop']:5.1f}x,"
              f" {1e6 * r['loop'] / (r['sim'] / 0.1):5.0f} us per 0.1 s step), whole run "
              f"{r['whole']:6.2f} s, mean vehicles {r['vehicles']:.0f}")
    print(f"ratio LPV / SUMO driver, simulation loop: "
          f"{best_lpv['loop'] / best_driver['loop']:.2f}   target 1.3")
    print(f"ratio LPV / SUMO driver, whole run:       "
          f"{best_lpv['whole'] / best_driver['whole']:.2f}")
    print(f"ratio actuation replay / SUMO driver, simulation loop: "
          f"{best_replay['loop'] / best_driver['loop']:.2f}   (the prescribed moveToXY + "
          f"setSpeed alone)")


if __name__ == "__main__":
    main()
