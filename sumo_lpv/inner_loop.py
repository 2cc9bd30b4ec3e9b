"""The inner loop of an ego: reference car, controller and plant, every 0.01 s.

``InnerLoop.run`` advances the local planner's reference car, the controller and the plant
together for a number of inner samples and logs each sample in ``log`` (columns
``TRACKING_COLUMNS``, the plant state before the sample). With the LPV cascade (or its
fixed-gain variant) the whole loop runs compiled (``drive_cascade``); other controllers
run the same loop in Python.

The compiled helpers it calls that take bundles of arrays (sensors and actuators, the
cascade and its loops, the delay predictor, the reference car) are inlined
(``inline="always"``): around a call it does not inline, numba counts a reference up and
down for every array the bundle holds, atomically, some 200 times per sample in all, which
cost more than the loop's arithmetic (5.4-6.0 against 2.6-4.6 us per sample in a fleet's
loop, 2-core VM).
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
from sumo_lpv.plant_io import PlantIO, Robustness, apply_commands, plant_io, sense
from sumo_lpv.vehicle.model import BicyclePlant, PlantConstants, rk4_step


class CascadeLoop(NamedTuple):
    """What ``drive_cascade`` reads and updates: the plant (state ``x``, its constants and
    RK4 substeps), the reference car and its target on the path (grid ``s_grid`` [m],
    ``table``), the slip model and speed limits, the cascade's ``parts``, sensors and
    actuators ``io``, the inner sample time ``dt`` [s] and the ``log``."""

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
    io: PlantIO
    dt: float
    log: np.ndarray


@njit(cache=True)
def drive_cascade(loop, steps):
    """``steps`` inner samples of ``loop.dt`` s: reference car (``reference_car_step``),
    cascade (``cascade_step``) between sensors and actuators (``plant_io``) and plant
    (``rk4_step``); returns the distance driven, m."""
    x, plant, substeps, car, target = loop.x, loop.plant, loop.substeps, loop.car, loop.target
    s_grid, table, slip, limits = loop.s_grid, loop.table, loop.slip, loop.limits
    parts, io, dt, log = loop.parts, loop.io, loop.dt, loop.log
    distance = 0.0
    for k in range(steps):
        ref = reference_car_step(car, target, s_grid, table, slip, limits, dt)
        force, steer = cascade_step(parts, sense(io, x), ref)
        force, steer = apply_commands(io, force, steer, plant)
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
                 plant: BicyclePlant, steps: int, io: PlantIO | None = None) -> None:
        """``steps``: the most inner samples one ``run`` takes; ``io``: the sensors and
        actuators between them (default exact and immediate)."""
        self.planner = planner
        self.controller = controller
        self.plant = plant
        self.io = io or plant_io(Robustness(), controller.params, controller.sample_time_s)
        self.log = np.empty((steps, len(TRACKING_COLUMNS)))
        self._compiled: Callable[[int], float] | None = None
        self.follow()

    def follow(self) -> None:
        """Drive along the planner's path as it is now (after ``LocalPlanner.follow``):
        the compiled loop is bound to the new path, its compiled code is reused."""
        planner, plant, controller = self.planner, self.plant, self.controller
        if isinstance(controller, LPVCascade):
            path = planner.path.path
            loop = CascadeLoop(plant.x, plant.constants, plant.substeps, planner.car,
                               planner.target, path.s, path.table, planner.slip,
                               planner.limits.speed, controller.parts, self.io,
                               controller.sample_time_s, self.log)
            self._compiled = bind(drive_cascade, loop, per_call=(0,))

    def run(self, steps: int) -> float:
        """Advance ``steps`` inner samples (``controller.sample_time_s`` each); fill
        ``log[:steps]``; return the distance driven, m."""
        if self._compiled is not None:
            return self._compiled(steps)
        planner, controller, plant, log = self.planner, self.controller, self.plant, self.log
        dt, io = controller.sample_time_s, self.io
        distance = 0.0
        for k in range(steps):
            ref = planner.step()
            state = plant.state
            force, steer = controller.step(sense(io, plant.x), ref)
            force, steer = apply_commands(io, force, steer, plant.constants)
            log[k] = (*state, force, steer, ref.x, ref.y, ref.yaw, ref.speed, ref.yaw_rate,
                      *body_frame_errors(state.x, state.y, state.yaw, ref))
            after = plant.step(force, steer, dt)
            distance += math.hypot(after.x - state.x, after.y - state.y)
        return distance
