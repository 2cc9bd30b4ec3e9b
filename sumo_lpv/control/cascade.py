"""The paper's cascade: kinematic LPV outer loop (0.1 s) around a dynamic LPV inner loop."""

from __future__ import annotations

import math

from sumo_lpv.control.base import Actuation, ReferencePoint
from sumo_lpv.control.dynamic import DynamicLPV
from sumo_lpv.control.kinematic import KinematicLPV
from sumo_lpv.lpv.design import Design, load_design, sample_time_ratio
from sumo_lpv.vehicle.model import VehicleState

HOLD_BELOW = 0.5
"""Speed [m/s] below which a car with a standing reference is braked and held."""


class LPVCascade:
    """Drive ``step()`` every inner sample; the outer loop runs every ``outer_every`` calls.

    Between outer samples the pose feedback K_C x_C and theta_e are held while the
    reference feedforward r_C = (v_d cos theta_e, omega_d) follows the reference at the
    inner rate. Speed commands are never negative: the car brakes to a stop, it does not
    reverse.

    The reference acceleration reaches the inner loop as a force M a_ref (our addition).
    When the reference stands still and the car is slower than ``HOLD_BELOW`` the car is
    braked to a stop and held, rather than crept towards a residual position error.
    """

    name = "lpv"

    def __init__(self, design: Design | None = None,
                 operating_point: tuple[float, float] | None = None) -> None:
        """``operating_point`` (v [m/s], omega [rad/s]) freezes both loops' gains at that
        point: the fixed-gain baseline that shows what the scheduling adds."""
        design = design or load_design()
        self.design = design
        settings = design.settings
        self.params = settings.vehicle
        self.sample_time_s = settings.dynamic.sample_time_s
        self.outer_every = sample_time_ratio(settings)
        kin_point = dyn_point = None
        if operating_point is not None:
            v, omega = operating_point
            kin_point = (v, omega, 0.0)
            dyn_point = (v, settings.dynamic.sigma_offset)  # straight: delta = 0
            self.name = "lqr"
        self.kinematic = KinematicLPV(design.kinematic.schedule(), kin_point)
        self.dynamic = DynamicLPV(
            design.dynamic.schedule(), self.params, settings.dynamic.filter_gain,
            settings.dynamic.sigma_offset, self.sample_time_s, dyn_point,
        )
        self.reset(VehicleState())

    def follow(self, path) -> None:
        """The cascade needs only the reference points, not the path."""

    @property
    def saturation_count(self) -> int:
        return self.dynamic.saturation_count

    @property
    def scheduling_clamped_count(self) -> int:
        return self.kinematic.schedule.clamped_count + self.dynamic.schedule.clamped_count

    def reset(self, state: VehicleState) -> None:
        self.dynamic.reset()
        self._calls = 0
        self._feedback = (0.0, 0.0, 0.0)
        self.v_cmd = state.speed
        self.omega_cmd = state.yaw_rate

    def step(self, state: VehicleState, reference: ReferencePoint) -> Actuation:
        if self._calls % self.outer_every == 0:
            self._feedback = self.kinematic.feedback(state, reference)
        self._calls += 1
        fb_v, fb_omega, theta_e = self._feedback
        hold = reference.speed <= 0.0 and reference.accel <= 0.0 and state.speed < HOLD_BELOW
        self.v_cmd = 0.0 if hold else max(0.0, reference.speed * math.cos(theta_e) + fb_v)
        self.omega_cmd = reference.yaw_rate + fb_omega
        return Actuation(
            *self.dynamic.step(state, self.v_cmd, self.omega_cmd, reference.accel, hold)
        )
