"""Controller and synthesis timing: ``python benchmarks/bench_controller.py``.

Prints microseconds per outer step (kinematic LPV), per inner step (dynamic LPV + RK4
plant) and per full cascade step, each called from Python, measured on the paper-like
circuit; per inner sample of the compiled inner loop the ego runs in SUMO (reference car,
cascade and plant, 10 samples per call, as per SUMO step); and the time of both LMI
syntheses. Each timing is the best of ``--repeats`` runs (the machine is shared). Targets:
inner <= 20 us, outer <= 10 us, both syntheses <= 2 s together.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from machine import describe

from sumo_lpv.control.cascade import LPVCascade
from sumo_lpv.planning.slip import SteadySlip
from sumo_lpv.planning.speed_profile import SpeedLimits
from sumo_lpv.planning.synthetic import paper_circuit
from sumo_lpv.planning.trajectory import Trajectory
from sumo_lpv.vehicle import BicyclePlant


def record_run(controller, trajectory, params):
    """States and references seen in one closed-loop run, replayed by the timings."""
    ref0 = trajectory.reference(0.0)
    plant = BicyclePlant(params, plant_state(ref0))
    controller.reset(plant.state)
    dt = controller.sample_time_s
    seen = []
    for k in range(round(trajectory.duration / dt)):
        ref = trajectory.reference(k * dt)
        seen.append((plant.state, ref, controller.v_cmd, controller.omega_cmd))
        plant.step(*controller.step(plant.state, ref), dt)
    return seen


def plant_state(ref):
    from sumo_lpv.vehicle import VehicleState

    return VehicleState(ref.x, ref.y, ref.yaw, ref.speed, 0.0, ref.yaw_rate)


def best_of(repeats: int, fn) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


class Timings:
    """Microseconds per call of each piece, replaying one recorded closed-loop run."""

    def __init__(self, repeats: int) -> None:
        self.repeats = repeats
        self.controller = LPVCascade()
        self.params = self.controller.params
        self.trajectory = Trajectory.plan(paper_circuit(), SpeedLimits(),
                                          SteadySlip.of(self.params))
        self.seen = record_run(self.controller, self.trajectory, self.params)
        self.dt = self.controller.sample_time_s

    def outer(self) -> float:
        inputs = self.seen[::self.controller.outer_every]

        def run():
            for state, ref, _, _ in inputs:
                self.controller.kinematic.feedback(state, ref)
        return best_of(self.repeats, run) / len(inputs) * 1e6

    def inner(self) -> float:
        def run():
            plant = BicyclePlant(self.params)
            for state, ref, v_cmd, omega_cmd in self.seen:
                plant.state = state
                plant.step(*self.controller.dynamic.step(state, v_cmd, omega_cmd, ref.accel),
                           self.dt)
        return best_of(self.repeats, run) / len(self.seen) * 1e6

    def cascade(self) -> float:
        def run():
            plant = BicyclePlant(self.params, self.seen[0][0])
            self.controller.reset(plant.state)
            for _, ref, _, _ in self.seen:
                plant.step(*self.controller.step(plant.state, ref), self.dt)
        return best_of(self.repeats, run) / len(self.seen) * 1e6

    def compiled(self) -> float:
        """The ego's compiled inner loop, 10 samples per call as per SUMO step."""
        import numpy as np

        from sumo_lpv.config import PlannerConfig
        from sumo_lpv.ego import planner_limits
        from sumo_lpv.inner_loop import InnerLoop
        from sumo_lpv.planning.local_planner import LocalPlanner, Traffic
        from sumo_lpv.planning.reference_path import ReferencePath

        path = self.trajectory.path
        m = len(path.s) - 1  # the circuit is closed: leave out the closing point
        reference = ReferencePath(np.column_stack([path.x[:m], path.y[:m]]),
                                  np.full(m, 8.33), ("e",) * m, (0,) * m)
        calls = len(self.seen) // 10

        def run() -> float:
            planner = LocalPlanner(reference, planner_limits(PlannerConfig()),
                                   SteadySlip.of(self.params), self.dt)
            plant = BicyclePlant(self.params, plant_state(self.trajectory.reference(0.0)))
            self.controller.reset(plant.state)
            loop = InnerLoop(planner, self.controller, plant, 10)
            planner.update(0.0, 0.0, Traffic())
            start = time.perf_counter()
            for _ in range(calls):
                loop.run(10)
            return time.perf_counter() - start

        run()  # compile or load
        return min(run() for _ in range(self.repeats)) / (calls * 10) * 1e6


def synthesis_times(repeats: int) -> tuple[float, float, float, float]:
    """(cold incl. importing cvxpy, warm best, kinematic solver, dynamic solver), s."""
    start = time.perf_counter()
    from sumo_lpv.lpv.design import synthesize_design

    first = synthesize_design()
    cold = time.perf_counter() - start
    warm = best_of(repeats, synthesize_design)
    return cold, warm, first.kinematic.solve_time_s, first.dynamic.solve_time_s


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    print(f"machine: {describe()}")
    timings = Timings(args.repeats)
    t_compiled, t_outer = timings.compiled(), timings.outer()
    t_inner, t_cascade = timings.inner(), timings.cascade()
    print(f"closed loop: {len(timings.seen)} inner steps "
          f"({timings.trajectory.duration:.1f} s simulated)")
    print(f"outer step (kinematic LPV):            {t_outer:7.2f} us   target 10 us  "
          f"ratio {t_outer / 10:.2f}")
    print(f"inner step (dynamic LPV + RK4 plant):  {t_inner:7.2f} us   target 20 us  "
          f"ratio {t_inner / 20:.2f}")
    print(f"cascade step incl. plant (per 0.01 s): {t_cascade:7.2f} us   "
          f"real-time factor {timings.dt / (t_cascade * 1e-6):.0f}x")
    print(f"compiled inner loop (reference car + cascade + plant, per 0.01 s): "
          f"{t_compiled:5.2f} us")
    cold, warm, kinematic, dynamic = synthesis_times(args.repeats)
    print(f"synthesis, both loops incl. verification: cold {cold:.2f} s "
          f"(imports cvxpy), warm best {warm:.2f} s")
    print(f"  solver time: kinematic {kinematic:.3f} s, dynamic {dynamic:.3f} s, together "
          f"{kinematic + dynamic:.3f} s   target 2 s  ratio {(kinematic + dynamic) / 2:.2f}")


if __name__ == "__main__":
    main()
