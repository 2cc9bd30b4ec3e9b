"""The paper-like circuit without SUMO: one controller, one lap, the closed-loop harness.

``drive_circuit`` plans the reference on ``planning.synthetic.paper_circuit`` (with the
model's steady-state sideslip) and drives it with ``closed_loop.simulate`` between the
scenario's sensors and actuators (``plant_io.Robustness``) on its true plant.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from sumo_lpv.closed_loop import TrackingMetrics, simulate, tracking_metrics
from sumo_lpv.control.registry import make_controller
from sumo_lpv.planning.slip import SteadySlip
from sumo_lpv.planning.speed_profile import SpeedLimits
from sumo_lpv.planning.synthetic import paper_circuit
from sumo_lpv.planning.trajectory import Trajectory
from sumo_lpv.plant_io import Robustness


class CircuitRun(NamedTuple):
    controller: str
    length_m: float
    duration_s: float
    log: dict[str, np.ndarray]
    metrics: TrackingMetrics


def drive_circuit(controller_name: str = "lpv", robustness: Robustness | None = None,
                  seed: int = 1) -> CircuitRun:
    """One lap of ``controller_name`` (a plant controller of ``control.registry``)."""
    robustness = robustness or Robustness()
    controller = make_controller(controller_name, robustness.delays_s)
    params = controller.params
    trajectory = Trajectory.plan(paper_circuit(), SpeedLimits(), SteadySlip.of(params))
    log = simulate(controller, trajectory, params, robustness=robustness, seed=seed)
    metrics = tracking_metrics(log, controller.saturation_count,
                               controller.scheduling_clamped_count)
    return CircuitRun(controller_name, trajectory.path.length, trajectory.duration, log,
                      metrics)
