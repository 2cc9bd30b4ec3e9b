"""Inner loop: gain-scheduled dynamic LPV controller u_f = K_D(v, sigma) x_D + N_ff r_D.

x_D = (v, alpha, omega, F_xR, delta, i_p) with i_p' = omega_ref - omega; u_f drives the
Apkarian filter F' = gamma (u_F - F), delta' = gamma (u_delta - delta), whose output is
applied to the vehicle. The filter is integrated exactly over each sample and clipped to the
actuator limits; the integral stops while steering is saturated (anti-windup).
N_ff = [C (-A - B K)^-1 B]^-1 at the current scheduling point (``FeedforwardTable``).
Below the polytope's lowest v the gains of that v are used (the paper's translation).

An acceleration feedforward is ours: the reference acceleration a_ref needs an extra force
M a_ref in the filter state, so u_f gets (e_F - K[:, F]) M a_ref, the input that holds the
filter at that force with the feedback K acting on it. Without it the speed lags every ramp,
since the loop has no integral on v.
"""

from __future__ import annotations

import math

from sumo_lpv.lpv.feedforward import FeedforwardTable
from sumo_lpv.lpv.gain_schedule import GainSchedule
from sumo_lpv.vehicle.model import VehicleState
from sumo_lpv.vehicle.params import VehicleParams

HOLD_FORCE = 500.0
"""Brake force [N] that holds the car at a standstill."""


class DynamicLPV:
    """Tracks (v_ref, omega_ref) with rear force and steering."""

    def __init__(
        self,
        schedule: GainSchedule,
        params: VehicleParams,
        filter_gain: float,
        sigma_offset: float,
        sample_time_s: float,
        fixed_point: tuple[float, float] | None = None,
    ) -> None:
        """``fixed_point`` (v, sigma) freezes gain and feedforward there (no scheduling)."""
        self.schedule = schedule
        self.params = params
        self.sigma_offset = sigma_offset
        self.sample_time_s = sample_time_s
        self.feedforward = FeedforwardTable(params, schedule, filter_gain, sigma_offset)
        self._v_min = schedule.polytope.lower[0]
        self._blend = 1.0 - math.exp(-filter_gain * sample_time_s)
        self.saturation_count = 0
        self._fixed = None
        if fixed_point is not None:
            self._fixed = (schedule.flat_gain(fixed_point), self.feedforward(*fixed_point))
        self.reset()

    def reset(self, force: float = 0.0, steer: float = 0.0) -> None:
        """Filter states (applied force [N], steering [rad]) and the integral to start from."""
        self.force = force
        self.steer = steer
        self.integral = 0.0

    def step(
        self, state: VehicleState, v_ref: float, omega_ref: float, accel_ref: float = 0.0,
        hold: bool = False,
    ) -> tuple[float, float]:
        """Advance one sample; return the (force [N], steer [rad]) to apply.

        ``hold`` keeps the brake on (at least ``HOLD_FORCE``) to stand still.
        """
        p = self.params
        v_s = max(state.speed, self._v_min)
        sigma = self.steer + self.sigma_offset
        if self._fixed is None:
            k = self.schedule.flat_gain((v_s, sigma))
            n = self.feedforward(v_s, sigma)
        else:
            k, n = self._fixed
        x0, x1, x2, x3, x4, x5 = (state.speed, state.slip, state.yaw_rate, self.force,
                                  self.steer, self.integral)
        f_ref = p.mass * accel_ref
        u_force = (k[0] * x0 + k[1] * x1 + k[2] * x2 + k[3] * x3 + k[4] * x4 + k[5] * x5
                   + n[0] * v_ref + n[1] * omega_ref + (1.0 - k[3]) * f_ref)
        u_steer = (k[6] * x0 + k[7] * x1 + k[8] * x2 + k[9] * x3 + k[10] * x4 + k[11] * x5
                   + n[2] * v_ref + n[3] * omega_ref - k[9] * f_ref)
        force = self.force + self._blend * (u_force - self.force)
        steer = self.steer + self._blend * (u_steer - self.steer)
        if hold:
            force = min(force, -HOLD_FORCE)
        saturated = False
        if force > p.max_force or force < p.min_force:
            force = min(max(force, p.min_force), p.max_force)
            saturated = True
        steer_saturated = abs(steer) > p.max_steer
        if steer_saturated:
            steer = math.copysign(p.max_steer, steer)
        if saturated or steer_saturated:
            self.saturation_count += 1
        if not steer_saturated:
            self.integral += (omega_ref - state.yaw_rate) * self.sample_time_s
        self.force, self.steer = force, steer
        return force, steer
