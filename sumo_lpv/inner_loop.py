"""The inner loop of an ego: reference car, controller and plant, every 0.01 s.

``InnerLoop.run`` advances the local planner's reference car, the controller and the plant
together for a number of inner samples and logs each sample in ``log`` (columns
``INNER_LOG_COLUMNS``, the plant state before the sample). With the LPV cascade (or its
fixed-gain variant) the whole loop runs compiled (``drive_cascade``); other controllers
run the same loop in Python.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sumo_lpv.control.base import Controller, body_frame_errors, pose_errors
from sumo_lpv.control.cascade import LPVCascade, cascade_step
from sumo_lpv.jit import bind
from sumo_lpv.planning.local_planner import LocalPlanner, reference_car_step
from sumo_lpv.vehicle.model import BicyclePlant, VehicleState, rk4_step

INNER_LOG_COLUMNS = (
    "x_m", "y_m", "yaw_rad", "speed_mps", "slip_rad", "yaw_rate_radps", "force_n",
    "steer_rad", "x_ref_m", "y_ref_m", "yaw_ref_rad", "speed_ref_mps", "yaw_rate_ref_radps",
    "err_long_m", "err_lat_m", "err_yaw_rad",
)


@njit(cache=True)
def drive_cascade(steps, x, plant, substeps, car, target, s_grid, table, slip, limits,
                  parts, dt, log):
    """``steps`` inner samples of ``dt`` s: reference car (``reference_car_step``), cascade
    (``cascade_step``) and plant state ``x`` (``rk4_step``); returns the distance driven, m."""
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
        self.log = np.empty((steps, len(INNER_LOG_COLUMNS)))
        self._compiled = None
        if isinstance(controller, LPVCascade):
            path = planner.path.path
            self._state = (plant.x, plant.constants, plant.substeps, planner.car,
                           planner.target, path.s, path.table, planner.slip,
                           planner.limits.speed, controller.parts, controller.sample_time_s,
                           self.log)
            self._compiled = bind(drive_cascade, 0, *self._state)

    def run(self, steps: int) -> float:
        """Advance ``steps`` inner samples (``controller.sample_time_s`` each); fill
        ``log[:steps]``; return the distance driven, m."""
        if self._compiled is not None:
            return self._compiled(steps, *self._state)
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
