"""The real world around the controller: a plant unlike its model, noisy sensors, slow actuators.

- ``PlantScale``: the true vehicle as scale factors of the controller's ``VehicleParams``
  (the controller keeps its nominal model).
- ``SensorNoise``: zero-mean Gaussian noise on the measured position [m], yaw [rad],
  speed [m/s] and yaw rate [rad/s]. Sideslip is not measured: with noise on, the
  controllers see a state estimate (``sumo_lpv.control.estimator``) instead.
- ``ActuatorLimits``: pure delays on rear force and steering [s] and a steering rate limit
  [rad/s]; compiled (``ActuatorModel``, ``actuate``) so that the compiled inner loop runs it.

Noise draws come from numba's generator, seeded with ``seed_noise(seed)`` once per run:
the same seed gives the same noise and so the same trajectory.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit

from sumo_lpv.vehicle.params import VehicleParams


@dataclass(frozen=True)
class PlantScale:
    """Factors applied to the model's parameters to make the true plant (1.0: the model).

    ``rolling_friction`` scales mu, ``drag`` the drag coefficient Cd; with ``mass`` the
    friction force mu M g grows as well.
    """

    mass: float = 1.0
    yaw_inertia: float = 1.0
    cornering_stiffness: float = 1.0
    rolling_friction: float = 1.0
    drag: float = 1.0

    def apply(self, params: VehicleParams) -> VehicleParams:
        """The true plant's parameters."""
        return dataclasses.replace(
            params,
            mass=params.mass * self.mass,
            yaw_inertia=params.yaw_inertia * self.yaw_inertia,
            cornering_stiffness=params.cornering_stiffness * self.cornering_stiffness,
            friction_coefficient=params.friction_coefficient * self.rolling_friction,
            drag_coefficient=params.drag_coefficient * self.drag,
        )


@dataclass(frozen=True)
class SensorNoise:
    """Standard deviations of the measurement noise per channel (0: exact)."""

    position_m: float = 0.0
    yaw_rad: float = 0.0
    speed_mps: float = 0.0
    yaw_rate_radps: float = 0.0

    @property
    def active(self) -> bool:
        return any(v > 0.0 for v in dataclasses.astuple(self))

    def sigmas(self) -> np.ndarray:
        """(x, y, yaw, v, omega) sigmas, the measured channels in ``measure``'s order."""
        return np.array([self.position_m, self.position_m, self.yaw_rad, self.speed_mps,
                         self.yaw_rate_radps])


@njit(cache=True)
def seed_noise(seed):
    """Seed numba's generator, which ``measure`` draws from."""
    np.random.seed(seed)


@njit(cache=True)
def measure(sigmas, x, out):
    """Write the measurement (x, y, yaw, v, omega) of the plant state array ``x`` to
    ``out`` (5,), with noise of standard deviations ``sigmas`` (5,)."""
    channels = (0, 1, 2, 3, 5)
    for i in range(5):
        noise = sigmas[i] * np.random.standard_normal() if sigmas[i] > 0.0 else 0.0
        out[i] = x[channels[i]] + noise


@dataclass(frozen=True)
class ActuatorLimits:
    """Delays [s] between command and effect, and the steering rate limit [rad/s]."""

    steer_delay_s: float = 0.0
    force_delay_s: float = 0.0
    steer_rate_max_radps: float | None = None

    def model(self, sample_time_s: float) -> ActuatorModel:
        """The compiled form at the inner sample time (delays rounded to whole samples)."""
        n_force = round(self.force_delay_s / sample_time_s)
        n_steer = round(self.steer_delay_s / sample_time_s)
        rate = self.steer_rate_max_radps
        return ActuatorModel(np.zeros(max(n_force, 1)), np.zeros(max(n_steer, 1)), n_force,
                             n_steer, math.inf if rate is None else rate * sample_time_s,
                             np.zeros(2, dtype=np.int64), np.zeros(1))


class ActuatorModel(NamedTuple):
    """Ring buffers of commands in flight and the state of the rate limiter."""

    force_queue: np.ndarray  # (max(n_force, 1),) N
    steer_queue: np.ndarray  # (max(n_steer, 1),) rad
    n_force: int  # samples of force delay
    n_steer: int  # samples of steering delay
    max_steer_step: float  # rad per sample (inf: no limit)
    head: np.ndarray  # int64 (2,): next slot of each queue
    steer: np.ndarray  # (1,) rad, the steering applied last


@njit(cache=True, inline="always")
def _delayed(queue, n, head, slot, value):
    """Push ``value``, pop the one ``n`` samples old (``value`` itself for n = 0)."""
    if n == 0:
        return value
    i = head[slot]
    out = queue[i]
    queue[i] = value
    head[slot] = (i + 1) % n
    return out


@njit(cache=True, inline="always")
def actuate(act, force, steer):
    """The (force [N], steer [rad]) acting on the plant this sample for the given commands."""
    force = _delayed(act.force_queue, act.n_force, act.head, 0, force)
    steer = _delayed(act.steer_queue, act.n_steer, act.head, 1, steer)
    last = act.steer[0]
    steer = min(max(steer, last - act.max_steer_step), last + act.max_steer_step)
    act.steer[0] = steer
    return force, steer


def reset_actuators(act: ActuatorModel) -> None:
    """Empty the queues (zero commands in flight) and the rate limiter."""
    act.force_queue[:] = 0.0
    act.steer_queue[:] = 0.0
    act.head[:] = 0
    act.steer[0] = 0.0
