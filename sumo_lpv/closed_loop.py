"""Closed-loop simulation of a controller and the nonlinear plant on a synthetic trajectory."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sumo_lpv.columns import LOG_COLUMNS
from sumo_lpv.control.base import Controller, body_frame_errors
from sumo_lpv.planning.trajectory import Trajectory
from sumo_lpv.plant_io import Robustness, apply_commands, plant_io, reset_io, sense
from sumo_lpv.vehicle.model import BicyclePlant, VehicleState
from sumo_lpv.vehicle.params import VehicleParams


@dataclass
class TrackingMetrics:
    """Tracking quality of one run (SI units)."""

    rmse_speed_mps: float
    rmse_yaw_rate_radps: float
    rmse_lat_m: float
    max_abs_speed_err_mps: float
    max_abs_yaw_rate_err_radps: float
    max_abs_lat_m: float
    max_abs_long_m: float
    rms_lat_jerk_mps3: float
    saturated_steps: int
    scheduling_clamped_steps: int
    steps: int


def tracking_metrics(log: dict[str, np.ndarray], saturated: int = 0,
                     clamped: int = 0) -> TrackingMetrics:
    """RMS and maximum errors of a log with the ``LOG_COLUMNS`` keys, and the RMS of the
    lateral jerk (``lateral_jerk``)."""
    e_v = log["speed_mps"] - log["speed_ref_mps"]
    e_w = log["yaw_rate_radps"] - log["yaw_rate_ref_radps"]

    def rms(e):
        return float(np.sqrt(np.mean(e * e)))

    return TrackingMetrics(
        rmse_speed_mps=rms(e_v),
        rmse_yaw_rate_radps=rms(e_w),
        rmse_lat_m=rms(log["err_lat_m"]),
        max_abs_speed_err_mps=float(np.abs(e_v).max()),
        max_abs_yaw_rate_err_radps=float(np.abs(e_w).max()),
        max_abs_lat_m=float(np.abs(log["err_lat_m"]).max()),
        max_abs_long_m=float(np.abs(log["err_long_m"]).max()),
        rms_lat_jerk_mps3=rms(lateral_jerk(log)),
        saturated_steps=saturated,
        scheduling_clamped_steps=clamped,
        steps=len(e_v),
    )


def lateral_jerk(log: dict[str, np.ndarray]) -> np.ndarray:
    """d/dt of the lateral acceleration v d(yaw + slip)/dt of the CoG, m/s^3 (central
    differences over the log's samples)."""
    t = log["time_s"]
    course = np.unwrap(log["yaw_rad"] + log["slip_rad"])
    return np.gradient(log["speed_mps"] * np.gradient(course, t), t)


def simulate(
    controller: Controller,
    trajectory: Trajectory,
    params: VehicleParams,
    initial: VehicleState | None = None,
    duration_s: float | None = None,
    robustness: Robustness | None = None,
    seed: int = 1,
) -> dict[str, np.ndarray]:
    """Run controller + plant every ``controller.sample_time_s``; one log row per sample.

    The plant is ``params`` scaled by ``robustness.plant`` (default: the model), seen
    through its sensors and driven through its actuators (``plant_io``; noise seeded with
    ``seed``); the log holds the true plant state and the commands that act. It starts on
    the reference (at rest) unless ``initial`` is given.
    """
    dt = controller.sample_time_s
    robustness = robustness or Robustness()
    ref0 = trajectory.reference(0.0)
    state = initial or VehicleState(ref0.x, ref0.y, ref0.yaw, ref0.speed, 0.0, ref0.yaw_rate)
    plant = BicyclePlant(robustness.plant.apply(params), state)
    io = plant_io(robustness, params, dt)
    reset_io(io, state, seed)
    controller.follow(trajectory.path)
    controller.reset(state)
    steps = round((duration_s or trajectory.duration) / dt)
    rows = np.empty((steps, len(LOG_COLUMNS)))
    for k in range(steps):
        t = k * dt
        ref = trajectory.reference(t)
        force, steer = controller.step(sense(io, plant.x), ref)
        force, steer = apply_commands(io, force, steer, plant.constants)
        x_e, y_e, yaw_e = body_frame_errors(state.x, state.y, state.yaw, ref)
        rows[k] = (t, state.x, state.y, state.yaw, state.speed, state.slip, state.yaw_rate,
                   force, steer, ref.x, ref.y, ref.yaw, ref.speed, ref.yaw_rate, x_e, y_e, yaw_e)
        state = plant.step(force, steer, dt)
        if not np.isfinite(state).all():
            raise FloatingPointError(f"plant state not finite at t = {t:.2f} s: {state}")
    return {name: rows[:, i] for i, name in enumerate(LOG_COLUMNS)}


def write_log_csv(log: dict[str, np.ndarray], path) -> None:
    """Write a log as CSV with the ``LOG_COLUMNS`` header."""
    from pathlib import Path

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    columns = [name for name in LOG_COLUMNS if name in log]
    data = np.column_stack([log[name] for name in columns])
    np.savetxt(path, data, delimiter=",", header=",".join(columns), comments="", fmt="%.9g")
