"""The paper's cascade: kinematic LPV outer loop (0.1 s) around a dynamic LPV inner loop."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit

from sumo_lpv.control.base import HOLD_BELOW, Actuation, ReferencePoint
from sumo_lpv.control.delay import DelayPredictor, delay_predictor, predict, record
from sumo_lpv.control.dynamic import DynamicGains, DynamicLPV, dynamic_step
from sumo_lpv.control.kinematic import KinematicGains, KinematicLPV, kinematic_feedback
from sumo_lpv.lpv.design import Design, load_design, paper_design, sample_time_ratio
from sumo_lpv.planning.path import ArcPath
from sumo_lpv.vehicle.model import VehicleState, derivative

MAX_EXCESS_SLIP = 0.05
"""rad: the largest sideslip beyond the model's that the yaw is corrected for (a plant with
half the cornering stiffness and 1.5 times the mass has 0.035 rad at 1.5 m/s^2)."""


class CascadeParts(NamedTuple):
    """Both loops as the compiled step reads them, and the cascade's own state."""

    kinematic: KinematicGains
    dynamic: DynamicGains
    outer_every: int  # inner samples per outer sample
    slip_blend: float  # per-sample gain of the excess-slip low-pass (0: no correction)
    smooth_blend: float  # per-sample gain of the feedback smoothing (1: held, the paper's)
    predictor: DelayPredictor
    memory: np.ndarray  # (10,): see MEMORY


MEMORY = ("inner calls", "K_C x_C v [m/s]", "K_C x_C omega [rad/s]", "theta_e [rad]",
          "v_cmd [m/s]", "omega_cmd [rad/s]", "excess slip [rad]", "smoothed K_C x_C v",
          "smoothed K_C x_C omega", "model sideslip [rad]")


@njit(cache=True)
def _advance_model_slip(parts, state):
    """One Euler step of the model's sideslip alpha_m (memory[9]) driven by the measured
    speed and yaw rate and the latest commands to act; alpha_m = alpha below v_min."""
    m = parts.memory
    if state.speed < parts.dynamic.v_min:
        m[9] = state.slip
        return
    pred, last = parts.predictor, parts.dynamic.memory
    horizon = max(pred.n_force, pred.n_steer)
    force = pred.sent[horizon - pred.n_force, 0] if pred.n_force else last[0]
    steer = pred.sent[horizon - pred.n_steer, 1] if pred.n_steer else last[1]
    rate = derivative(state.x, state.y, state.yaw, state.speed, m[9], state.yaw_rate,
                      force, steer, pred.model)[4]
    m[9] += parts.dynamic.sample_time_s * rate


@njit(cache=True)
def _outer(parts, state, ref):
    """Kinematic feedback, with the yaw offset by the low-passed sideslip the model does not
    expect (``excess``): the measured sideslip minus the one the model's own sideslip
    equation gives for the measured speed, yaw rate and steering (``_advance_model_slip``).
    The reference yaw assumed the model's tyres; with other tyres (a wet road) the car then
    still points where its true sideslip carries it along the path. On the model itself the
    excess is nil, whatever the reference: the comparison with the reference's own sideslip
    instead would act on every mismatch of a SUMO path's curvature and heading too (it
    doubled the lateral RMSE of the default run)."""
    m = parts.memory
    if parts.slip_blend > 0.0:
        excess = 0.0
        if state.speed >= parts.dynamic.v_min:
            excess = min(max(state.slip - m[9], -MAX_EXCESS_SLIP), MAX_EXCESS_SLIP)
        m[6] += parts.slip_blend * (excess - m[6])
        _advance_model_slip(parts, state)
    seen = VehicleState(state.x, state.y, state.yaw + m[6], state.speed, state.slip,
                        state.yaw_rate)
    if int(m[0]) % parts.outer_every == 0:
        m[1], m[2], m[3] = kinematic_feedback(parts.kinematic, seen, ref.x, ref.y, ref.yaw,
                                              ref.speed)
    m[0] += 1.0
    m[7] += parts.smooth_blend * (m[1] - m[7])
    m[8] += parts.smooth_blend * (m[2] - m[8])


@njit(cache=True)
def cascade_step(parts, state, ref):
    """One inner sample of the cascade at the plant ``state`` towards the ``ReferencePoint``
    ``ref``; returns (force [N], steer [rad]). The outer loop runs every ``outer_every``."""
    m = parts.memory
    _outer(parts, state, ref)
    hold = ref.speed <= 0.0 and ref.accel <= 0.0 and state.speed < HOLD_BELOW
    m[4] = 0.0 if hold else max(0.0, ref.speed * math.cos(m[3]) + m[7])
    m[5] = ref.yaw_rate + m[8]
    # below v_min the steering barely turns the car: nothing to predict, and the
    # low-speed model's fast sideslip would make the prediction ring
    ahead = predict(parts.predictor, state) if state.speed >= parts.dynamic.v_min else state
    force, steer = dynamic_step(parts.dynamic, ahead, m[4], m[5], ref.accel, hold)
    record(parts.predictor, force, steer)
    return force, steer


@dataclass(frozen=True)
class Refinements:
    """Our departures from the paper's cascade (``PAPER``: none of them).

    - ``low_speed_force``: the resistance the linear model misses below v_min
      (``sumo_lpv.control.dynamic``).
    - ``slip_time_constant_s``: the yaw is offset by the low-passed excess of the measured
      sideslip over the model's (``_outer``), so that a plant with other tyres still drives
      along the path (None: off).
    - ``smoothing_time_constant_s``: the pose feedback K_C x_C, which changes every 0.1 s,
      reaches the inner loop through a first-order low-pass instead of as a staircase
      (None: held, the paper's zero-order hold).
    - ``delay_prediction``: the inner loop acts on the state predicted over the known
      actuator delays (``sumo_lpv.control.delay``).
    """

    low_speed_force: bool = True
    slip_time_constant_s: float | None = 0.1
    smoothing_time_constant_s: float | None = 0.05
    delay_prediction: bool = True


PAPER = Refinements(False, None, None, False)


def _blend(time_constant_s: float | None, sample_time_s: float, off: float) -> float:
    """Per-sample gain 1 - exp(-h / tau) of a first-order low-pass; ``off`` without tau."""
    return off if time_constant_s is None else 1.0 - math.exp(-sample_time_s / time_constant_s)


class LPVCascade:
    """Drive ``step()`` every inner sample; the outer loop runs every ``outer_every`` calls.

    Between outer samples the pose feedback K_C x_C and theta_e are held (``PAPER``) or
    low-passed (``Refinements``) while the reference feedforward r_C = (v_d cos theta_e,
    omega_d) follows the reference at the inner rate. Speed commands are never negative:
    the car brakes to a stop, it does not reverse.

    The reference acceleration reaches the inner loop as a force M a_ref (our addition).
    When the reference stands still and the car is slower than ``HOLD_BELOW`` the car is
    braked to a stop and held, rather than crept towards a residual position error.

    The loops run compiled (``cascade_step`` over ``parts``), so that a simulator loop
    that is compiled too can call them without Python in between.
    """

    name = "lpv"

    def __init__(self, design: Design | None = None,
                 operating_point: tuple[float, float] | None = None,
                 refinements: Refinements = Refinements(),
                 delays_s: tuple[float, float] = (0.0, 0.0)) -> None:
        """``operating_point`` (v [m/s], omega [rad/s]) freezes both loops' gains at that
        point: the fixed-gain baseline that shows what the scheduling adds. ``delays_s``
        (force, steering) are the actuators' known delays [s]."""
        design = design or load_design()
        self.design = design
        self.refinements = refinements
        settings = design.settings
        self.params = settings.vehicle
        h = self.sample_time_s = settings.dynamic.sample_time_s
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
            settings.dynamic.sigma_offset, h, dyn_point, refinements.low_speed_force,
        )
        delays = delays_s if refinements.delay_prediction else (0.0, 0.0)
        self.parts = CascadeParts(
            self.kinematic.gains, self.dynamic.gains, self.outer_every,
            _blend(refinements.slip_time_constant_s, h, 0.0),
            _blend(refinements.smoothing_time_constant_s, h, 1.0),
            delay_predictor(self.params, *delays, h), np.zeros(len(MEMORY)))

    @classmethod
    def paper(cls) -> LPVCascade:
        """The paper's cascade: the filter-gain-10 design without our refinements."""
        cascade = cls(paper_design(), refinements=PAPER)
        cascade.name = "lpv-paper"
        return cascade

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
        self.parts.predictor.sent[:] = 0.0

    def step(self, state: VehicleState, reference: ReferencePoint) -> Actuation:
        return Actuation(*cascade_step(self.parts, state, reference))
