"""Prediction of the state over a known actuator delay (a Smith predictor on the model).

A command sent now acts ``n_steer`` (``n_force``) samples later. The inner loop therefore
regulates the state the plant will have then: the controller's own model is run forward
from the measured state with the commands still in flight (the latest one where a command
is not yet sent). Without it a 50 ms steering delay turns the yaw-rate loop into a 2.3 Hz
oscillation; with it the loop sees the delay-free plant as long as the model is right.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from sumo_lpv.vehicle.model import PlantConstants, VehicleState, rk4_step
from sumo_lpv.vehicle.params import VehicleParams


class DelayPredictor(NamedTuple):
    """The model, the delays in samples and the commands sent during the last ``horizon``."""

    model: PlantConstants
    n_force: int
    n_steer: int
    dt: float  # s
    sent: np.ndarray  # (max(horizon, 1), 2): (force [N], steer [rad]), oldest first
    x: np.ndarray  # (6,) room for the prediction


@njit(cache=True, inline="always")
def predict(pred, state):
    """``state`` advanced over the longer delay with the commands in flight."""
    horizon = max(pred.n_force, pred.n_steer)
    if horizon == 0:
        return state
    x = pred.x
    x[0], x[1], x[2], x[3], x[4], x[5] = state
    latest = pred.sent[horizon - 1]
    for j in range(horizon):
        force = pred.sent[horizon - pred.n_force + j, 0] if j < pred.n_force else latest[0]
        steer = pred.sent[horizon - pred.n_steer + j, 1] if j < pred.n_steer else latest[1]
        rk4_step(x, force, steer, pred.dt, 1, pred.model)
    return VehicleState(x[0], x[1], x[2], x[3], x[4], x[5])


@njit(cache=True, inline="always")
def record(pred, force, steer):
    """Remember the commands just sent."""
    horizon = max(pred.n_force, pred.n_steer)
    if horizon == 0:
        return
    for i in range(horizon - 1):
        pred.sent[i] = pred.sent[i + 1]
    pred.sent[horizon - 1, 0], pred.sent[horizon - 1, 1] = force, steer


def delay_predictor(params: VehicleParams, force_delay_s: float, steer_delay_s: float,
                    sample_time_s: float) -> DelayPredictor:
    """A predictor on ``params``' model for delays in seconds (rounded to whole samples)."""
    n_force, n_steer = round(force_delay_s / sample_time_s), round(steer_delay_s / sample_time_s)
    return DelayPredictor(PlantConstants.of(params), n_force, n_steer, sample_time_s,
                          np.zeros((max(n_force, n_steer, 1), 2)), np.zeros(6))
