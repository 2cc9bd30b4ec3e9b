"""The inner loop of an ego: reference car, controller and plant, every 0.01 s.

``InnerLoop.run`` advances the local planner's reference car, the controller and the plant
together for a number of inner samples and logs each sample in ``log`` (columns
``TRACKING_COLUMNS``, the plant state before the sample). With the LPV cascade (or its
fixed-gain variant) the whole loop runs compiled (``drive_cascade``); other controllers
run the same loop in Python.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from numba import njit

from sumo_lpv.columns import TRACKING_COLUMNS
from sumo_lpv.control.base import Controller, body_frame_errors, pose_errors
from sumo_lpv.control.cascade import CascadeParts, LPVCascade, cascade_step
from sumo_lpv.jit import bind
from sumo_lpv.planning.local_planner import LocalPlanner, reference_car_step
from sumo_lpv.planning.slip import SteadySlip
from sumo_lpv.planning.speed_profile import SpeedLimits
from sumo_lpv.vehicle.model import BicyclePlant, PlantConstants, VehicleState, rk4_step


class CascadeLoop(NamedTuple):
    """What ``drive_cascade`` reads and updates: the plant (state ``x``, its constants and
    RK4 substeps), the reference car and its target on the path (grid ``s_grid`` [m],
    ``table``), the slip model and speed limits, the cascade's ``parts``, the inner sample
    time ``dt`` [s] and the ``log``."""

    x: np.ndarray
    plant: PlantConstants
    substeps: int
    car: np.ndarray
    target: np.ndarray
    s_grid: np.ndarray
    table: np.ndarray
    slip: SteadySlip
    limits: SpeedLimits
    parts: CascadeParts
    dt: float
    log: np.ndarray


@njit(cache=True)
def drive_cascade(loop, steps):
    """``steps`` inner samples of ``loop.dt`` s: reference car (``reference_car_step``),
    cascade (``cascade_step``) and plant (``rk4_step``); returns the distance driven, m."""
    x, plant, substeps, car, target = loop.x, loop.plant, loop.substeps, loop.car, loop.target
    s_grid, table, slip, limits = loop.s_grid, loop.table, loop.slip, loop.limits
    parts, dt, log = loop.parts, loop.dt, loop.log
    distance = 0.0
    for k in range(steps):
        ref = reference_car_step(car, target, s_grid, table, slip, limits, dt)
        state = VehicleState(x[0], x[1], x[2], x[3], x[4], x[5])
        force, steer = cascade_step(parts, state, ref)
        x_e, y_e, yaw_e = pose_errors(x[0], x[1], x[2], ref.x, ref.y, ref.yaw)
        row = log[k]
        row[0], row[1], row[2], row[3], row[4], row[5] = x[0], x[1], x[2], x[3], x[4], x[5]
        row[6], row[7] = force, steer
        row[8], row[9], row[10], row[11], row[12] = ref.x, ref.y, ref.yaw, ref.speed, \
            ref.yaw_rate
        row[13], row[14], row[15] = x_e, y_e, yaw_e
        rk4_step(x, force, steer, dt, substeps, plant)
        distance += math.hypot(x[0] - row[0], x[1] - row[1])
    return distance


class InnerLoop:
    """``planner``'s reference car, ``controller`` and ``plant``, advanced together."""

    def __init__(self, planner: LocalPlanner, controller: Controller,
                 plant: BicyclePlant, steps: int) -> None:
        """``steps``: the most inner samples one ``run`` takes."""
        self.planner = planner
        self.controller = controller
        self.plant = plant
        self.log = np.empty((steps, len(TRACKING_COLUMNS)))
        self._compiled: Callable[[int], float] | None = None
        if isinstance(controller, LPVCascade):
            path = planner.path.path
            loop = CascadeLoop(plant.x, plant.constants, plant.substeps, planner.car,
                               planner.target, path.s, path.table, planner.slip,
                               planner.limits.speed, controller.parts,
                               controller.sample_time_s, self.log)
            self._compiled = bind(drive_cascade, loop, per_call=(0,))

    def run(self, steps: int) -> float:
        """Advance ``steps`` inner samples (``controller.sample_time_s`` each); fill
        ``log[:steps]``; return the distance driven, m."""
        if self._compiled is not None:
            return self._compiled(steps)
        planner, controller, plant, log = self.planner, self.controller, self.plant, self.log
        dt = controller.sample_time_s
        distance = 0.0
        for k in range(steps):
            ref = planner.step()
            state = plant.state
            force, steer = controller.step(state, ref)
            log[k] = (*state, force, steer, ref.x, ref.y, ref.yaw, ref.speed, ref.yaw_rate,
                      *body_frame_errors(state.x, state.y, state.yaw, ref))
            after = plant.step(force, steer, dt)
            distance += math.hypot(after.x - state.x, after.y - state.y)
        return distance
