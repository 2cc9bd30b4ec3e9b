"""The baselines' speed loop: rear force from a PI on speed, with feedforward."""

from __future__ import annotations

from sumo_lpv.control.base import HOLD_BELOW, HOLD_FORCE
from sumo_lpv.vehicle.params import VehicleParams


class SpeedPI:
    """F = M a_ref + F_df(v) + kp (v_ref - v) + ki * integral, clipped; the integral stops
    while the force is saturated (anti-windup)."""

    def __init__(self, params: VehicleParams, sample_time_s: float, kp: float = 2000.0,
                 ki: float = 400.0) -> None:
        self.params = params
        self.dt = sample_time_s
        self.kp, self.ki = kp, ki
        self.integral = 0.0
        self.saturation_count = 0

    def reset(self) -> None:
        self.integral = 0.0

    def force(self, v: float, v_ref: float, a_ref: float) -> float:
        p = self.params
        error = v_ref - v
        raw = p.mass * a_ref + p.resistance(v_ref) + self.kp * error + self.ki * self.integral
        force = min(max(raw, p.min_force), p.max_force)
        if force == raw:
            self.integral += error * self.dt
        else:
            self.saturation_count += 1
        if v_ref <= 0.0 and v < HOLD_BELOW:  # the reference stands: brake and hold
            force = min(force, -HOLD_FORCE)
            self.integral = 0.0
        return force
