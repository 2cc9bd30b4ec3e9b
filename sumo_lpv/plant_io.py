"""What lies between a controller and its plant: sensors, state estimator, actuators.

Every inner sample a simulator calls ``sense`` (the plant state as the controller sees it)
and ``apply_commands`` (the controller's commands as the plant gets them). With exact
sensors the controller sees the plant state itself; with noisy ones (``SensorNoise``) it
sees the Kalman filter's estimate (``control.estimator``), whatever the controller.
Commands are clipped to the plant's limits, then delayed and rate-limited
(``ActuatorLimits``); the filter predicts with the commands that act.

Both functions are compiled, so the compiled inner loop (``inner_loop.drive_cascade``) runs
them too; Python loops call the same functions.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numba import njit

from sumo_lpv.control.estimator import (
    KalmanFilter,
    estimate,
    kalman_correct,
    kalman_filter,
    kalman_predict,
    reset_filter,
)
from sumo_lpv.vehicle.disturbances import (
    ActuatorLimits,
    ActuatorModel,
    PlantScale,
    SensorNoise,
    actuate,
    measure,
    reset_actuators,
    seed_noise,
)
from sumo_lpv.vehicle.model import VehicleState, saturate
from sumo_lpv.vehicle.params import VehicleParams


@dataclass(frozen=True)
class Robustness:
    """A scenario's departures from the ideal: the true plant, its sensors and actuators."""

    plant: PlantScale = field(default_factory=PlantScale)
    sensors: SensorNoise = field(default_factory=SensorNoise)
    actuators: ActuatorLimits = field(default_factory=ActuatorLimits)

    @property
    def delays_s(self) -> tuple[float, float]:
        """(force, steering) delays [s], which a controller may know of."""
        return self.actuators.force_delay_s, self.actuators.steer_delay_s


class PlantIO(NamedTuple):
    """Sensor sigmas, the filter and the actuator model as the compiled loop reads them."""

    sigmas: np.ndarray  # (5,) x, y [m], yaw [rad], v [m/s], omega [rad/s]
    noisy: bool
    kalman: KalmanFilter
    actuators: ActuatorModel
    measured: np.ndarray  # (5,) room for a measurement


@njit(cache=True, inline="always")
def sense(io, x):
    """The state a controller sees of the plant state array ``x`` (6,)."""
    if not io.noisy:
        return VehicleState(x[0], x[1], x[2], x[3], x[4], x[5])
    measure(io.sigmas, x, io.measured)
    kalman_correct(io.kalman, io.measured)
    return estimate(io.kalman)


@njit(cache=True, inline="always")
def apply_commands(io, force, steer, plant):
    """The (force [N], steer [rad]) acting on the plant (``PlantConstants``) this sample."""
    force, steer = saturate(force, steer, plant)
    force, steer = actuate(io.actuators, force, steer)
    if io.noisy:
        kalman_predict(io.kalman, force, steer)
    return force, steer


def plant_io(robustness: Robustness, params: VehicleParams, sample_time_s: float) -> PlantIO:
    """Sensors, filter (on the controller's model ``params``) and actuators of a scenario."""
    sigmas = robustness.sensors.sigmas()
    return PlantIO(sigmas, robustness.sensors.active,
                   kalman_filter(params, sigmas, sample_time_s),
                   robustness.actuators.model(sample_time_s), np.zeros(5))


def reset_io(io: PlantIO, state: VehicleState, seed: int) -> None:
    """Start the filter at ``state``, empty the actuators, seed the sensor noise."""
    reset_filter(io.kalman, state)
    reset_actuators(io.actuators)
    seed_noise(seed)
