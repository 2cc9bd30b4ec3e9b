"""Outer loop: gain-scheduled kinematic LPV controller u_C = K_C(v_d, omega, theta_e) x_C + r_C."""

from __future__ import annotations

from sumo_lpv.control.base import ReferencePoint, body_frame_errors
from sumo_lpv.lpv.gain_schedule import GainSchedule
from sumo_lpv.vehicle.model import VehicleState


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
        self._v_min = schedule.polytope.lower[0]
        self._fixed = schedule.flat_gain(fixed_point) if fixed_point else None

    def feedback(
        self, state: VehicleState, reference: ReferencePoint
    ) -> tuple[float, float, float]:
        """(K_C x_C)[0], (K_C x_C)[1] and theta_e [rad]."""
        x_e, y_e, theta_e = body_frame_errors(state.x, state.y, state.yaw, reference)
        if self._fixed is not None:
            k = self._fixed
        else:
            v_d = max(reference.speed, self._v_min)
            k = self.schedule.flat_gain((v_d, state.yaw_rate, theta_e))
        return (
            k[0] * x_e + k[1] * y_e + k[2] * theta_e,
            k[3] * x_e + k[4] * y_e + k[5] * theta_e,
            theta_e,
        )
