"""State estimator for noisy measurements: an extended Kalman filter on the bicycle model.

The filter predicts with the controller's own nonlinear model (``vehicle.model``) and the
force and steering that act on the plant (measured, as a steering-angle sensor and the
motor's torque give them), and corrects with the measured (x, y, yaw, v, omega). The
sideslip is not measured: the filter infers it from the model and from where the car goes.
The Jacobian of the prediction is a forward difference of the model's derivative.

Process noise (per sqrt(s)) covers what the model gets wrong (a heavier car, wet tyres);
measurement noise is the sensors' (``SensorNoise``). Every plant controller is given the
estimate instead of the measurement when the sensors are noisy.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from sumo_lpv.control.base import wrap_angle
from sumo_lpv.vehicle.model import PlantConstants, VehicleState, derivative, rk4_step
from sumo_lpv.vehicle.params import VehicleParams

PROCESS_NOISE = (0.02, 0.02, 0.005, 0.3, 0.05, 0.3)
"""Process noise density per state (x, y [m], yaw [rad], v [m/s], alpha [rad], omega
[rad/s]) per sqrt(s)."""

MEASURED = (0, 1, 2, 3, 5)
"""State indices of the measured channels (x, y, yaw, v, omega)."""


class KalmanFilter(NamedTuple):
    """What the compiled filter reads, and its state."""

    model: PlantConstants  # the controller's nominal vehicle
    q: np.ndarray  # (6, 6) process noise covariance per sample
    r: np.ndarray  # (5, 5) measurement noise covariance
    dt: float  # s
    x: np.ndarray  # (6,) state estimate
    p: np.ndarray  # (6, 6) its covariance


@njit(cache=True)
def _jacobian(kf, force, steer):
    """I + dt * d(derivative)/dx at the estimate, forward differences."""
    x = kf.x
    f0 = np.array(derivative(x[0], x[1], x[2], x[3], x[4], x[5], force, steer, kf.model))
    jac = np.eye(6)
    for j in range(6):
        h = 1e-6 * max(1.0, abs(x[j]))
        xp = x.copy()
        xp[j] += h
        f1 = np.array(derivative(xp[0], xp[1], xp[2], xp[3], xp[4], xp[5], force, steer,
                                 kf.model))
        jac[:, j] += kf.dt * (f1 - f0) / h
    return jac


@njit(cache=True)
def kalman_predict(kf, force, steer):
    """Advance the estimate over one sample with the (force [N], steer [rad]) applied."""
    jac = _jacobian(kf, force, steer)
    rk4_step(kf.x, force, steer, kf.dt, 1, kf.model)
    kf.p[:, :] = jac @ kf.p @ jac.T + kf.q


@njit(cache=True)
def kalman_correct(kf, z):
    """Correct the estimate with the measurement ``z`` (5,): x, y, yaw, v, omega."""
    h = np.zeros((5, 6))
    innovation = np.empty(5)
    for i in range(5):
        h[i, MEASURED[i]] = 1.0
        innovation[i] = z[i] - kf.x[MEASURED[i]]
    innovation[2] = wrap_angle(innovation[2])
    ph = kf.p @ h.T
    gain = ph @ np.linalg.inv(h @ ph + kf.r)
    kf.x[:] += gain @ innovation
    kf.x[3] = max(kf.x[3], 0.0)
    kf.p[:, :] = (np.eye(6) - gain @ h) @ kf.p
    kf.p[:, :] = 0.5 * (kf.p + kf.p.T)


@njit(cache=True)
def estimate(kf):
    """The estimate as a ``VehicleState``."""
    x = kf.x
    return VehicleState(x[0], x[1], x[2], x[3], x[4], x[5])


def kalman_filter(params: VehicleParams, sigmas: np.ndarray, sample_time_s: float,
                  process_noise: tuple[float, ...] = PROCESS_NOISE) -> KalmanFilter:
    """A filter on ``params``' model for measurement sigmas (5,) (x, y, yaw, v, omega)."""
    floor = 1e-4  # keeps R invertible on exact channels
    q = np.diag(np.square(process_noise)) * sample_time_s
    r = np.diag(np.square(np.maximum(np.asarray(sigmas, dtype=float), floor)))
    return KalmanFilter(PlantConstants.of(params), q, r, sample_time_s, np.zeros(6),
                        np.eye(6))


def reset_filter(kf: KalmanFilter, state: VehicleState) -> None:
    """Start from ``state`` with the measurement noise as uncertainty."""
    kf.x[:] = state
    kf.p[:, :] = np.diag([kf.r[0, 0], kf.r[1, 1], kf.r[2, 2], kf.r[3, 3], 1e-4, kf.r[4, 4]])
