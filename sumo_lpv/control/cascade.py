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
from sumo_lpv.planning.slip import SteadySlip, steady_slip
from sumo_lpv.vehicle.model import VehicleState

MAX_EXCESS_SLIP = 0.05
"""rad: the largest sideslip beyond the model's that the yaw is corrected for (a plant with
half the cornering stiffness and 1.5 times the mass has 0.035 rad at 1.5 m/s^2)."""
SLIP_EVIDENCE_ACCEL = 0.2
"""m/s^2: the model's slip gradient counts as much as this lateral acceleration held over
the estimate's time constant, and samples below it count less; the rear slip it brings
(0.002 rad at nominal grip) is that of the estimator's error under the noise set (0.0017
rad RMS)."""


class CascadeParts(NamedTuple):
    """Both loops as the compiled step reads them, and the cascade's own state."""

    kinematic: KinematicGains
    dynamic: DynamicGains
    outer_every: int  # inner samples per outer sample
    slip: SteadySlip  # the model's steady-state sideslip
    yaw_arm: float  # I / (a M) [m]: yaw acceleration the rear force balance takes away
    max_yaw_accel: float  # rad/s^2: Cx delta_max a / I, beyond it the reference jumped
    slip_blend: float  # per-sample gain of the slip-gradient estimate (0: no correction)
    smooth_blend: float  # per-sample gain of the feedback smoothing (1: held, the paper's)
    predictor: DelayPredictor
    memory: np.ndarray  # (11,): see MEMORY


MEMORY = ("inner calls", "K_C x_C v [m/s]", "K_C x_C omega [rad/s]", "theta_e [rad]",
          "v_cmd [m/s]", "omega_cmd [rad/s]", "rear slip x rear accel [rad m/s^2]",
          "rear accel^2 [m^2/s^4]", "smoothed K_C x_C v", "smoothed K_C x_C omega",
          "last reference yaw rate [rad/s]")


@njit(cache=True, inline="always")
def _learn_slip_gradient(parts, state, ref):
    """One sample of the least-squares fit of the rear tyre slip s_R = b omega / v - alpha
    to its steady state c a_R: memory[6] and memory[7] low-pass s_R a_R and a_R^2.

    a_R = v omega - (I / a M) omega_ref' is the lateral acceleration the rear axle carries
    (F_yR = (a M v omega - I omega') / L), with the reference's yaw acceleration: the
    measured one would be the derivative of a noisy yaw rate. Each sample counts as much
    as a_R^2 / SLIP_EVIDENCE_ACCEL^2 (at most 1): on a straight the fit is held, not
    forgotten."""
    m = parts.memory
    yaw_accel = (ref.yaw_rate - m[10]) / parts.dynamic.sample_time_s
    m[10] = ref.yaw_rate
    if state.speed < parts.dynamic.v_min or abs(yaw_accel) > parts.max_yaw_accel:
        return
    accel = state.speed * state.yaw_rate - parts.yaw_arm * yaw_accel
    rear_slip = parts.slip.b * state.yaw_rate / state.speed - state.slip
    blend = parts.slip_blend * min(1.0, (accel / SLIP_EVIDENCE_ACCEL) ** 2)
    m[6] += blend * (rear_slip * accel - m[6])
    m[7] += blend * (accel * accel - m[7])


@njit(cache=True, inline="always")
def slip_gradient(parts):
    """The plant's c [s^2/m] in alpha_ss = kappa (b - c v^2) as fitted so far: the
    model's M a / (L Cx) until cornering has shown another (``_learn_slip_gradient``)."""
    prior = SLIP_EVIDENCE_ACCEL * SLIP_EVIDENCE_ACCEL
    m = parts.memory
    return (m[6] + parts.slip.c * prior) / (m[7] + prior)


@njit(cache=True, inline="always")
def _excess_slip(parts, ref):
    """Sideslip [rad] the plant has beyond the reference's: kappa (c - c_plant) v^2 on the
    reference's speed and the lagged curvature its sideslip is built on."""
    extra = SteadySlip(0.0, slip_gradient(parts) - parts.slip.c)
    excess = steady_slip(extra, ref.speed, ref.slip_curvature)
    return min(max(excess, -MAX_EXCESS_SLIP), MAX_EXCESS_SLIP)


@njit(cache=True, inline="always")
def _outer(parts, state, ref):
    """Kinematic feedback towards the reference yaw less the plant's excess sideslip."""
    m = parts.memory
    excess = 0.0
    if parts.slip_blend > 0.0:
        _learn_slip_gradient(parts, state, ref)
        excess = _excess_slip(parts, ref)
    if int(m[0]) % parts.outer_every == 0:
        m[1], m[2], m[3] = kinematic_feedback(parts.kinematic, state, ref.x, ref.y,
                                              ref.yaw - excess, ref.speed)
    m[0] += 1.0
    m[8] += parts.smooth_blend * (m[1] - m[8])
    m[9] += parts.smooth_blend * (m[2] - m[9])


@njit(cache=True, inline="always")
def cascade_step(parts, state, ref):
    """One inner sample of the cascade at the plant ``state`` towards the ``ReferencePoint``
    ``ref``; returns (force [N], steer [rad]). The outer loop runs every ``outer_every``."""
    m = parts.memory
    _outer(parts, state, ref)
    hold = ref.speed <= 0.0 and ref.accel <= 0.0 and state.speed < HOLD_BELOW
    m[4] = 0.0 if hold else max(0.0, ref.speed * math.cos(m[3]) + m[8])
    m[5] = ref.yaw_rate + m[9]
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
    - ``slip_time_constant_s``: the reference yaw assumes the model's steady sideslip
      kappa (b - c v^2) (``planning.slip``); a plant with other tyres or load has another
      slip gradient c = M a / (L Cx), a property of tyres and road that changes slowly. It
      is fitted over this time constant from the measured rear tyre slip
      (``_learn_slip_gradient``), and the yaw reference is offset by the sideslip the
      fitted c adds on the reference's own curvature and speed (``_excess_slip``), so the
      car still points where its sideslip carries it along the path (None: off). The
      correction is a feedforward: it does not feed the measured sideslip, noisy and
      answering the steering within 0.1 s, back into the yaw. (The earlier correction by
      the low-passed measured sideslip minus the model's, both at the same steering, did:
      it put the estimator's sideslip error (0.7 mrad RMS at 0.2-10 Hz) into the yaw
      under noise, and it over-corrected low grip by L / (2 a) = 1.18, as the two
      sideslips at equal steering differ by half the whole lateral force's, not by the
      rear axle's share of it.) 2 s: longer than a corner's entry (where the force
      balance behind the fit leaves out the sideslip's own transient), shorter than a
      corner, so the first corner teaches the grip. The yaw-rate reference is not offset
      by the excess's rate: the plant's sideslip builds up at its own pace, which the
      outer loop follows; fed forward it turned the car in ahead of its sideslip (wet
      circuit lateral RMSE 0.0055 m against 0.0026 m).
    - ``smoothing_time_constant_s``: the pose feedback K_C x_C, which changes every 0.1 s,
      reaches the inner loop through a first-order low-pass instead of as a staircase
      (None: held, the paper's zero-order hold).
    - ``delay_prediction``: the inner loop acts on the state predicted over the known
      actuator delays (``sumo_lpv.control.delay``).
    """

    low_speed_force: bool = True
    slip_time_constant_s: float | None = 2.0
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
        p = self.params
        self.parts = CascadeParts(
            self.kinematic.gains, self.dynamic.gains, self.outer_every,
            SteadySlip.of(p), p.yaw_inertia / (p.a * p.mass),
            p.cornering_stiffness * p.max_steer * p.a / p.yaw_inertia,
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
