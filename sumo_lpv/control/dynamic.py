"""Inner loop: gain-scheduled dynamic LPV controller u_f = K_D(v, sigma) x_D + N_ff r_D.

x_D = (v, alpha, omega, F_xR, delta, i_p) with i_p' = omega_ref - omega; u_f drives the
Apkarian filter F' = gamma (u_F - F), delta' = gamma (u_delta - delta), whose output is
applied to the vehicle. The filter is integrated exactly over each sample and clipped to the
actuator limits; the integral stops while steering is saturated (anti-windup).
N_ff = [C (-A - B K)^-1 B]^-1 at the current scheduling point (``feedforward_grid``).
Below the polytope's lowest v the gains of that v are used (the paper's translation).

An acceleration feedforward is ours: the reference acceleration a_ref needs an extra force
M a_ref in the filter state, so u_f gets (e_F - K[:, F]) M a_ref, the input that holds the
filter at that force with the feedback K acting on it. Without it the speed lags every ramp,
since the loop has no integral on v.

Low-speed force compensation is ours too (``low_speed``): below the polytope's lowest v the
gains and N_ff of v_min model the resistance as the linear damping F_df(v_min) v / v_min,
while the plant has a nearly constant rolling friction (603 N at any v > 0.1 m/s): the loop
under-supplies force at start and stop. The missing F_df(v_ref) - F_df(v_min) v_ref / v_min
(zero from v_min up) is added to the force feedforward like M a_ref.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from sumo_lpv.control.base import HOLD_FORCE
from sumo_lpv.lpv.feedforward import FeedforwardGrid, feedforward_at, feedforward_grid
from sumo_lpv.lpv.gain_schedule import GainSchedule, GainTable, interpolate_gain
from sumo_lpv.vehicle.model import VehicleState
from sumo_lpv.vehicle.params import VehicleParams


class DynamicGains(NamedTuple):
    """What the compiled inner loop reads, and its state."""

    table: GainTable  # vertex gains over (v, sigma)
    feedforward: FeedforwardGrid
    fixed_gain: np.ndarray  # (12,) a frozen gain, or empty: scheduled
    fixed_feedforward: np.ndarray  # (4,) N_ff at the frozen point
    v_min: float  # m/s, lowest v of the polytope
    sigma_offset: float  # rad
    blend: float  # 1 - exp(-gamma h): the exact filter update over one sample
    sample_time_s: float
    mass: float  # kg
    min_force: float  # N
    max_force: float  # N
    max_steer: float  # rad
    low_speed: bool  # add the low-speed resistance compensation
    drag_factor: float  # N s^2/m^2
    friction_force: float  # N
    friction_fade_speed: float  # m/s
    memory: np.ndarray  # (3,): applied force [N], steering [rad], yaw-rate integral [rad]
    counts: np.ndarray  # int64 (2,): saturated samples, clamped scheduling points
    work: np.ndarray  # (12,) room for the interpolated gain


@njit(cache=True, inline="always")
def _resistance(g, v):
    """F_df(v) [N] of the model (as ``VehicleParams.resistance``)."""
    v = max(v, 0.0)
    return g.drag_factor * v * v + g.friction_force * min(1.0, v / g.friction_fade_speed)


@njit(cache=True, inline="always")
def low_speed_force(g, v_ref):
    """Force [N] the linear model misses below v_min: F_df(v_ref) - F_df(v_min) v_ref / v_min."""
    if not g.low_speed or v_ref >= g.v_min:
        return 0.0
    return _resistance(g, v_ref) - _resistance(g, g.v_min) * max(v_ref, 0.0) / g.v_min


@njit(cache=True, inline="always")
def dynamic_step(g, state, v_ref, omega_ref, accel_ref, hold):
    """Advance ``g.memory`` one sample; return the (force [N], steer [rad]) to apply."""
    force0, steer0, integral = g.memory[0], g.memory[1], g.memory[2]
    v_s = max(state.speed, g.v_min)
    sigma = steer0 + g.sigma_offset
    if g.fixed_gain.shape[0]:
        k = g.fixed_gain
        n = (g.fixed_feedforward[0], g.fixed_feedforward[1], g.fixed_feedforward[2],
             g.fixed_feedforward[3])
    else:
        k = g.work
        if interpolate_gain(g.table, (v_s, sigma), k):
            g.counts[1] += 1
        n = feedforward_at(g.feedforward, v_s, sigma)
    x0, x1, x2 = state.speed, state.slip, state.yaw_rate
    f_ref = g.mass * accel_ref + low_speed_force(g, v_ref)
    u_force = (k[0] * x0 + k[1] * x1 + k[2] * x2 + k[3] * force0 + k[4] * steer0
               + k[5] * integral + n[0] * v_ref + n[1] * omega_ref + (1.0 - k[3]) * f_ref)
    u_steer = (k[6] * x0 + k[7] * x1 + k[8] * x2 + k[9] * force0 + k[10] * steer0
               + k[11] * integral + n[2] * v_ref + n[3] * omega_ref - k[9] * f_ref)
    force = force0 + g.blend * (u_force - force0)
    steer = steer0 + g.blend * (u_steer - steer0)
    if hold:
        force = min(force, -HOLD_FORCE)
    saturated = False
    if force > g.max_force or force < g.min_force:
        force = min(max(force, g.min_force), g.max_force)
        saturated = True
    steer_saturated = abs(steer) > g.max_steer
    if steer_saturated:
        steer = math.copysign(g.max_steer, steer)
    if saturated or steer_saturated:
        g.counts[0] += 1
    if not steer_saturated:
        g.memory[2] = integral + (omega_ref - state.yaw_rate) * g.sample_time_s
    g.memory[0], g.memory[1] = force, steer
    return force, steer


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
        low_speed: bool = True,
    ) -> None:
        """``fixed_point`` (v, sigma) freezes gain and feedforward there (no scheduling);
        ``low_speed`` adds the low-speed force compensation."""
        self.schedule = schedule
        self.params = params
        self.sample_time_s = sample_time_s
        grid = feedforward_grid(params, schedule, filter_gain, sigma_offset)
        fixed_gain = fixed_ff = np.empty(0)
        if fixed_point is not None:
            fixed_gain = np.array(schedule.flat_gain(fixed_point))
            fixed_ff = np.array(feedforward_at(grid, *fixed_point))
        self.gains = DynamicGains(
            schedule.table, grid, fixed_gain, fixed_ff, schedule.polytope.lower[0],
            sigma_offset, 1.0 - math.exp(-filter_gain * sample_time_s), sample_time_s,
            params.mass, params.min_force, params.max_force, params.max_steer, low_speed,
            params.drag_factor, params.friction_force, params.friction_fade_speed, np.zeros(3),
            np.zeros(2, dtype=np.int64), np.empty(12))

    @property
    def saturation_count(self) -> int:
        return int(self.gains.counts[0])

    @property
    def clamped_count(self) -> int:
        """Samples whose scheduling point lay outside the polytope."""
        return int(self.gains.counts[1])

    def reset(self, force: float = 0.0, steer: float = 0.0) -> None:
        """Filter states (applied force [N], steering [rad]) and the integral to start from."""
        self.gains.memory[:] = (force, steer, 0.0)

    def step(
        self, state: VehicleState, v_ref: float, omega_ref: float, accel_ref: float = 0.0,
        hold: bool = False,
    ) -> tuple[float, float]:
        """Advance one sample; return the (force [N], steer [rad]) to apply.

        ``hold`` keeps the brake on (at least ``HOLD_FORCE``) to stand still.
        """
        return dynamic_step(self.gains, state, v_ref, omega_ref, accel_ref, hold)
