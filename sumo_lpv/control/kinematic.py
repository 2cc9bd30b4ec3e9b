"""Outer loop: gain-scheduled kinematic LPV controller u_C = K_C(v_d, omega, theta_e) x_C + r_C."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from sumo_lpv.control.base import ReferencePoint, pose_errors
from sumo_lpv.lpv.gain_schedule import GainSchedule, GainTable, interpolate_gain
from sumo_lpv.vehicle.model import VehicleState


class KinematicGains(NamedTuple):
    """What the compiled outer loop reads."""

    table: GainTable  # vertex gains over (v_d, omega, theta_e)
    fixed: np.ndarray  # (6,) a frozen gain, or empty: scheduled
    v_min: float  # m/s, lowest v_d of the polytope
    clamped: np.ndarray  # int64 (1,): scheduling points that had to be clamped
    work: np.ndarray  # (6,) room for the interpolated gain


@njit(cache=True, inline="always")
def kinematic_feedback(g, state, x_ref, y_ref, yaw_ref, v_ref):
    """((K_C x_C)[0] [m/s], (K_C x_C)[1] [rad/s], theta_e [rad]) at the plant ``state``."""
    x_e, y_e, theta_e = pose_errors(state.x, state.y, state.yaw, x_ref, y_ref, yaw_ref)
    if g.fixed.shape[0]:
        k = g.fixed
    else:
        k = g.work
        if interpolate_gain(g.table, (max(v_ref, g.v_min), state.yaw_rate, theta_e), k):
            g.clamped[0] += 1
    return (k[0] * x_e + k[1] * y_e + k[2] * theta_e,
            k[3] * x_e + k[4] * y_e + k[5] * theta_e,
            theta_e)


class KinematicLPV:
    """Speed and yaw-rate commands from the pose error (paper eq. 31).

    The errors are the paper's eq. 9, in the body frame of the yaw angle. (The course
    yaw + slip would be closer to the kinematic model's theta, but slip answers steering
    within milliseconds, which closes a fast loop the 0.1 s outer loop cannot hold: at low
    speed it oscillates at the outer Nyquist rate.) Below the polytope's lowest v_d the
    gain of v_d = v_d,min is used (the paper's translation for v_d in [0, 1]).
    """

    def __init__(self, schedule: GainSchedule,
                 fixed_point: tuple[float, float, float] | None = None) -> None:
        """``fixed_point`` (v_d, omega, theta_e) freezes the gain there (no scheduling)."""
        self.schedule = schedule
        fixed = np.array(schedule.flat_gain(fixed_point)) if fixed_point else np.empty(0)
        self.gains = KinematicGains(schedule.table, fixed, schedule.polytope.lower[0],
                                    np.zeros(1, dtype=np.int64), np.empty(6))

    @property
    def clamped_count(self) -> int:
        """Calls whose scheduling point lay outside the polytope."""
        return int(self.gains.clamped[0])

    def feedback(
        self, state: VehicleState, reference: ReferencePoint
    ) -> tuple[float, float, float]:
        """(K_C x_C)[0], (K_C x_C)[1] and theta_e [rad]."""
        return kinematic_feedback(self.gains, state, reference.x, reference.y, reference.yaw,
                                  reference.speed)
