"""The paper's cascade: kinematic LPV outer loop (0.1 s) around a dynamic LPV inner loop."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from sumo_lpv.control.base import HOLD_BELOW, Actuation, ReferencePoint
from sumo_lpv.control.dynamic import DynamicGains, DynamicLPV, dynamic_step
from sumo_lpv.control.kinematic import KinematicGains, KinematicLPV, kinematic_feedback
from sumo_lpv.lpv.design import Design, load_design, sample_time_ratio
from sumo_lpv.planning.path import ArcPath
from sumo_lpv.vehicle.model import VehicleState


class CascadeParts(NamedTuple):
    """Both loops as the compiled step reads them, and the cascade's own state."""

    kinematic: KinematicGains
    dynamic: DynamicGains
    outer_every: int  # inner samples per outer sample
    memory: np.ndarray  # (6,): inner calls, held K_C x_C (2) and theta_e, v_cmd, omega_cmd


@njit(cache=True)
def cascade_step(parts, state, ref):
    """One inner sample of the cascade at the plant ``state`` towards the ``ReferencePoint``
    ``ref``; returns (force [N], steer [rad]). The outer loop runs every ``outer_every``."""
    m = parts.memory
    if int(m[0]) % parts.outer_every == 0:
        m[1], m[2], m[3] = kinematic_feedback(parts.kinematic, state, ref.x, ref.y, ref.yaw,
                                              ref.speed)
    m[0] += 1.0
    hold = ref.speed <= 0.0 and ref.accel <= 0.0 and state.speed < HOLD_BELOW
    m[4] = 0.0 if hold else max(0.0, ref.speed * math.cos(m[3]) + m[1])
    m[5] = ref.yaw_rate + m[2]
    return dynamic_step(parts.dynamic, state, m[4], m[5], ref.accel, hold)


class LPVCascade:
    """Drive ``step()`` every inner sample; the outer loop runs every ``outer_every`` calls.

    Between outer samples the pose feedback K_C x_C and theta_e are held while the
    reference feedforward r_C = (v_d cos theta_e, omega_d) follows the reference at the
    inner rate. Speed commands are never negative: the car brakes to a stop, it does not
    reverse.

    The reference acceleration reaches the inner loop as a force M a_ref (our addition).
    When the reference stands still and the car is slower than ``HOLD_BELOW`` the car is
    braked to a stop and held, rather than crept towards a residual position error.

    The loops run compiled (``cascade_step`` over ``parts``), so that a simulator loop
    that is compiled too can call them without Python in between.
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
        self.parts = CascadeParts(self.kinematic.gains, self.dynamic.gains, self.outer_every,
                                  np.zeros(6))

    def follow(self, path: ArcPath) -> None:
        """The cascade needs only the reference points, not the path."""

    @property
    def design_key(self) -> str:
        return self.design.settings.key()

    @property
    def saturation_count(self) -> int:
        return self.dynamic.saturation_count

    @property
    def scheduling_clamped_count(self) -> int:
        return self.kinematic.clamped_count + self.dynamic.clamped_count

    @property
    def v_cmd(self) -> float:
        """The speed command [m/s] the inner loop got last."""
        return float(self.parts.memory[4])

    @property
    def omega_cmd(self) -> float:
        """The yaw-rate command [rad/s] the inner loop got last."""
        return float(self.parts.memory[5])

    def reset(self, state: VehicleState) -> None:
        self.dynamic.reset()
        self.parts.memory[:] = 0.0

    def step(self, state: VehicleState, reference: ReferencePoint) -> Actuation:
        return Actuation(*cascade_step(self.parts, state, reference))
