"""Robustness table: ``python benchmarks/bench_robustness.py [--markdown]``.

Every plant controller on the paper-like circuit (one lap, no traffic, closed-loop harness
``sumo_lpv.circuit``) for every case of issue 14's table: the true plant scaled, noisy
sensors, delayed steering. The cases are scenario tables ([plant], [sensors],
[actuators], as in ``scenarios/robustness.toml``); the controllers keep their nominal
model. Prints per case and controller: lateral RMSE / max [m], speed RMSE [m/s], yaw-rate
RMSE [rad/s], lateral jerk RMS [m/s^3]; "unstable" when the plant state diverges or the
lateral error exceeds 5 m. Tracking figures, not timings: the seed fixes the noise, so
they do not depend on the machine's load.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from machine import describe

from sumo_lpv.circuit import drive_circuit
from sumo_lpv.closed_loop import TrackingMetrics
from sumo_lpv.control.registry import NAMES
from sumo_lpv.plant_io import Robustness
from sumo_lpv.vehicle.disturbances import ActuatorLimits, PlantScale, SensorNoise

NOISE = SensorNoise(position_m=0.05, yaw_rad=0.005, speed_mps=0.05, yaw_rate_radps=0.005)
CASES = {
    "nominal": Robustness(),
    "cornering stiffness x0.5": Robustness(plant=PlantScale(cornering_stiffness=0.5)),
    "mass x1.5 + stiffness x0.5": Robustness(plant=PlantScale(mass=1.5,
                                                              cornering_stiffness=0.5)),
    "rolling friction and drag x2": Robustness(plant=PlantScale(rolling_friction=2.0,
                                                                drag=2.0)),
    "noise (0.05 m, 0.005 rad, 0.05 m/s, 0.005 rad/s)": Robustness(sensors=NOISE),
    "steering delay 50 ms": Robustness(actuators=ActuatorLimits(steer_delay_s=0.05)),
    "steering delay 100 ms": Robustness(actuators=ActuatorLimits(steer_delay_s=0.1)),
}
CONTROLLERS = tuple(name for name in NAMES if name != "sumo")
DIVERGED_M = 5.0


def run_case(controller: str, robustness: Robustness, seed: int = 1) -> TrackingMetrics | None:
    """The metrics of one lap, None when it diverges."""
    try:
        metrics = drive_circuit(controller, robustness, seed).metrics
    except FloatingPointError:
        return None
    return None if metrics.max_abs_lat_m > DIVERGED_M else metrics


def cell(m: TrackingMetrics | None) -> str:
    if m is None:
        return "unstable"
    return (f"{m.rmse_lat_m:.4f} / {m.max_abs_lat_m:.3f}, {m.rmse_speed_mps:.4f}, "
            f"{m.rmse_yaw_rate_radps:.4f}, {m.rms_lat_jerk_mps3:.2f}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--markdown", action="store_true", help="print a Markdown table")
    parser.add_argument("--seed", type=int, default=1, help="seed of the sensor noise")
    args = parser.parse_args(argv)
    print(f"machine: {describe()}")
    print("cell: lateral RMSE / max [m], speed RMSE [m/s], yaw-rate RMSE [rad/s], "
          "lateral jerk RMS [m/s^3]")
    if args.markdown:
        print("| case | " + " | ".join(CONTROLLERS) + " |")
        print("|---" * (len(CONTROLLERS) + 1) + "|")
    for case, robustness in CASES.items():
        results = {name: run_case(name, robustness, args.seed) for name in CONTROLLERS}
        stable = {n: m for n, m in results.items() if m is not None}
        best = min(stable, key=lambda n: stable[n].rmse_lat_m) if stable else "none"
        if args.markdown:
            print(f"| {case} (best lateral: {best}) | "
                  + " | ".join(cell(results[n]) for n in CONTROLLERS) + " |")
        else:
            print(f"{case} (lowest lateral RMSE: {best})")
            for name in CONTROLLERS:
                print(f"  {name:13s} {cell(results[name])}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
