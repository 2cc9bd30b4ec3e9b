"""Parity with SUMO's own driver: ``python benchmarks/bench_parity.py [--routes N] [--jobs J]``.

Generated networks (``netgenerate --rand`` with one, two and three lanes, ``--spider`` and
``--grid`` with fringe edges, turnarounds and dead ends left in as netgenerate makes them)
and the shipped barcelona_grid: for each route (the random route of a seed) the LPV ego
and SUMO's driver (``--controller sumo``) on the same network, seed and traffic. Per
route: completed, collisions, red lights, time to complete, rows SUMO has the ego on no
lane, the largest distance of the front bumper from the centre of the lane SUMO reports,
how far the path leaves the lane centres; then the targets of issue 11 against the totals.
A route refused at start (exit 2) is counted as refused, with the reason; each run is its
own ``sumo-lpv run`` process.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from machine import describe

from sumo_lpv.sumo import binaries

ROOT = Path(__file__).resolve().parents[1]
NETWORKS = {  # name: netgenerate arguments
    "rand1": ["--rand", "--seed", "1", "--rand.iterations", "60", "--rand.min-distance", "60"],
    "rand2": ["--rand", "--seed", "2", "--rand.iterations", "60", "--rand.min-distance", "60",
              "--default.lanenumber", "2"],
    "rand3": ["--rand", "--seed", "3", "--rand.iterations", "80", "--rand.min-distance", "45",
              "--rand.max-distance", "200", "--default.lanenumber", "3"],
    "grid1": ["--grid", "--grid.number", "6", "--grid.length", "90", "--grid.attach-length",
              "60", "--default.lanenumber", "2"],
    "spider1": ["--spider", "--seed", "1", "--spider.arm-number", "5",
                "--spider.circle-number", "4", "--spider.space-radius", "80"],
    "spider2": ["--spider", "--seed", "2", "--spider.arm-number", "6",
                "--spider.circle-number", "3", "--spider.space-radius", "70",
                "--default.lanenumber", "2", "--spider.omit-center", "true"],
}
DURATION = 900.0  # s
DENSITY = 20.0  # vehicles / h / km of lane


def build(folder: Path) -> dict[str, Path]:
    nets = {}
    for name, args in NETWORKS.items():
        binaries.run("netgenerate", *args, "--default-junction-type", "traffic_light",
                     "--tls.cycle.time", "60", "-o", f"{name}.net.xml", cwd=folder)
        nets[name] = folder / f"{name}.net.xml"
    nets["barcelona_grid"] = ROOT / "networks" / "barcelona_grid" / "barcelona_grid.net.xml"
    return nets


def one_run(job: tuple[str, Path, int, str, Path]) -> dict:
    """One ``sumo-lpv run`` as a user runs it (its own process: a SUMO crash costs one row)."""
    name, net, seed, controller, out = job
    row = {"network": name, "seed": seed, "controller": controller}
    out.mkdir(parents=True, exist_ok=True)
    scenario = out / "scenario.toml"
    scenario.write_text(f'network = "{net}"\nseed = {seed}\ncontroller = "{controller}"\n'
                        f"duration = {DURATION}\ndensity = {DENSITY}\n"
                        "[ego]\nmin_route_length = 600.0\n[output]\nplots = false\n")
    done = subprocess.run([sys.executable, "-m", "sumo_lpv.cli", "run", str(scenario),
                           "--out", str(out / "run"), "--quiet"],
                          capture_output=True, text=True)
    if done.returncode == 2:
        return {**row, "status": "refused", "reason": done.stderr.strip()}
    if done.returncode != 0 or not (out / "run" / "summary.json").is_file():
        lines = done.stderr.strip().splitlines() or [f"exit code {done.returncode}"]
        return {**row, "status": "error", "reason": lines[-1]}
    summary = json.loads((out / "run" / "summary.json").read_text())
    keys = ("status", "collisions", "red_light_violations", "time_to_complete_s",
            "no_lane_steps", "off_route_steps", "max_lane_offset_m", "max_path_offset_m",
            "stuck_reason")
    return {**row, **{k: summary.get(k) for k in keys}}


def table(rows: list[dict]) -> None:
    by_route: dict[tuple, dict] = {}
    for r in rows:
        by_route.setdefault((r["network"], r["seed"]), {})[r["controller"]] = r
    print("| network | seed | LPV status | SUMO status | LPV / SUMO time s | collisions | "
          "red lights | no-lane rows | off-route rows | max bumper offset m | "
          "max path offset m |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for (net, seed), pair in sorted(by_route.items()):
        lpv, sumo = pair.get("lpv", {}), pair.get("sumo", {})

        def fmt(value, digits=1):
            return "" if value is None else f"{value:.{digits}f}"

        print(f"| {net} | {seed} | {lpv.get('status')} | {sumo.get('status')} | "
              f"{fmt(lpv.get('time_to_complete_s'))} / {fmt(sumo.get('time_to_complete_s'))}"
              f" | {lpv.get('collisions')} | {lpv.get('red_light_violations')} | "
              f"{lpv.get('no_lane_steps')} | {lpv.get('off_route_steps')} | "
              f"{fmt(lpv.get('max_lane_offset_m'), 2)} | "
              f"{fmt(lpv.get('max_path_offset_m'), 2)} |")
    for (net, seed), pair in sorted(by_route.items()):
        for r in pair.values():
            if r["status"] in ("refused", "error"):
                print(f"{r['status']}: {net} seed {seed} {r['controller']}: {r['reason']}")
    summarize(by_route)


def summarize(by_route: dict) -> None:
    pairs = [p for p in by_route.values()
             if all(p.get(c, {}).get("status") not in (None, "refused", "error")
                    for c in ("lpv", "sumo"))]
    sumo_done = [p for p in pairs if p["sumo"]["status"] == "completed"]
    both = [p for p in sumo_done if p["lpv"]["status"] == "completed"]
    ratios = [p["lpv"]["time_to_complete_s"] / p["sumo"]["time_to_complete_s"] for p in both]
    lpv = [p["lpv"] for p in pairs]
    print(f"\nroutes driven {len(pairs)} (refused or failed {len(by_route) - len(pairs)}); "
          f"SUMO's driver completed {len(sumo_done)}, the LPV ego {len(both)} of those "
          f"(target all)")
    print(f"collisions {sum(r['collisions'] for r in lpv)} (target 0); red lights "
          f"{sum(r['red_light_violations'] for r in lpv)} (target 0); rows on no lane "
          f"{sum(r['no_lane_steps'] or 0 for r in lpv)} (target 0); rows off the route "
          f"{sum(r.get('off_route_steps') or 0 for r in lpv)}; largest bumper offset "
          f"{max((r['max_lane_offset_m'] or 0.0) for r in lpv):.2f} m (target <= 2)")
    if ratios:
        print(f"time ratio LPV / SUMO: median {statistics.median(ratios):.2f} "
              f"(target <= 1.25), max {max(ratios):.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--routes", type=int, default=5, help="seeds per network")
    parser.add_argument("--jobs", type=int, default=1, help="parallel runs")
    args = parser.parse_args()
    print(f"machine: {describe()}")
    with tempfile.TemporaryDirectory() as tmp:
        nets = build(Path(tmp))
        jobs = [(name, net, seed, controller, Path(tmp) / f"{name}-{seed}-{controller}")
                for name, net in nets.items() for seed in range(1, args.routes + 1)
                for controller in ("lpv", "sumo")]
        print(f"{len(jobs) // 2} routes x (lpv, sumo), {DURATION:.0f} s, density {DENSITY}")
        with ProcessPoolExecutor(args.jobs) as pool:
            rows = list(pool.map(one_run, jobs))
    table(rows)


if __name__ == "__main__":
    main()
