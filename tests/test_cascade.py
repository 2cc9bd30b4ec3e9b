"""The LPV cascade on the nonlinear plant, on synthetic references (no SUMO)."""

from __future__ import annotations

import numpy as np
import pytest

from sumo_lpv.closed_loop import simulate, tracking_metrics
from sumo_lpv.control.base import ReferencePoint
from sumo_lpv.control.cascade import LPVCascade, slip_gradient
from sumo_lpv.planning.slip import SteadySlip
from sumo_lpv.planning.speed_profile import SpeedLimits, speed_limit
from sumo_lpv.planning.synthetic import constant_curvature, paper_circuit, straight
from sumo_lpv.planning.trajectory import Trajectory
from sumo_lpv.plant_io import Robustness
from sumo_lpv.vehicle import VehicleParams, VehicleState
from sumo_lpv.vehicle.disturbances import PlantScale

P = VehicleParams()


def run(path, **kw):
    trajectory = Trajectory.plan(path, SpeedLimits(), SteadySlip.of(P), **kw)
    controller = LPVCascade()
    log = simulate(controller, trajectory, P)
    return trajectory, log, tracking_metrics(log, controller.saturation_count,
                                             controller.scheduling_clamped_count)


def test_cascade_beats_the_paper_rmse_on_the_circuit():
    _, log, m = run(paper_circuit())
    assert m.rmse_speed_mps <= 0.045
    assert m.rmse_yaw_rate_radps <= 0.0077
    assert m.rmse_lat_m <= 0.0177
    assert m.saturated_steps == 0 and m.scheduling_clamped_steps == 0
    assert log["speed_mps"][-1] == 0.0  # stopped at the end


def test_reference_respects_its_limits():
    path = paper_circuit()
    limits = SpeedLimits()
    trajectory = Trajectory.plan(path, limits)
    allowed = np.interp(trajectory.s, path.s, speed_limit(path, limits))
    assert (trajectory.v <= allowed * 1.001 + 1e-9).all()
    assert trajectory.a.max() <= limits.max_accel + 1e-9
    assert trajectory.a.min() >= -limits.max_decel - 1e-9
    assert trajectory.s[-1] == pytest.approx(path.length, abs=0.05)
    moving = trajectory.v > 0
    jerk = np.diff(trajectory.a)[moving[1:] & moving[:-1]] / trajectory.dt
    assert np.abs(jerk).max() <= limits.max_jerk + 1e-6


def test_straight_line_has_no_lateral_error():
    _, _, m = run(straight(150.0))
    assert m.max_abs_lat_m < 1e-4
    assert m.rmse_speed_mps < 0.045


def test_constant_curvature_lateral_error_settles():
    _, log, _ = run(constant_curvature(radius=30.0))
    on_arc = log["time_s"] > 20.0
    assert np.abs(log["err_lat_m"][on_arc]).max() < 0.05


class TwoLegs:
    """Drive one trajectory to a stop, stand, then the next one from where it ended."""

    def __init__(self, first: Trajectory, second: Trajectory) -> None:
        self.first, self.second = first, second
        self.duration = first.duration + second.duration
        self.path = first.path  # what follow() gets; the cascade steers from references

    def reference(self, t: float):
        if t < self.first.duration:
            return self.first.reference(t)
        return self.second.reference(t - self.first.duration)


def test_stop_and_go_through_zero_speed_stays_finite():
    from sumo_lpv.planning.path import ArcPath, CurvatureSegment

    first = Trajectory.plan(straight(40.0), SpeedLimits(), SteadySlip.of(P), dwell_s=5.0)
    x, y, heading, _, _ = first.path.at(first.path.length)
    second_path = ArcPath.from_segments([CurvatureSegment(10.0), CurvatureSegment(40.0, 1 / 30)],
                                     x0=x, y0=y, heading0=heading)
    second = Trajectory.plan(second_path, SpeedLimits(), SteadySlip.of(P))
    controller = LPVCascade()
    log = simulate(controller, TwoLegs(first, second), P)
    assert np.isfinite(np.column_stack(list(log.values()))).all()
    standing = (log["time_s"] > first.duration - 4.0) & (log["time_s"] < first.duration - 0.5)
    assert np.abs(log["speed_mps"][standing]).max() < 0.01
    assert log["speed_mps"].max() > 4.0 and log["time_s"][-1] > first.duration + 10
    assert np.abs(log["err_lat_m"]).max() < 0.05
    assert np.abs(log["err_long_m"]).max() < 0.5


@pytest.mark.parametrize("stiffness", [1.0, 0.5])
def test_the_slip_gradient_is_learnt_from_cornering(stiffness):
    """The plant's c = M a / (L Cx) of alpha_ss = kappa (b - c v^2), fitted over a lap."""
    trajectory = Trajectory.plan(paper_circuit(), SpeedLimits(), SteadySlip.of(P))
    controller = LPVCascade()
    wet = Robustness(plant=PlantScale(cornering_stiffness=stiffness))
    simulate(controller, trajectory, P, robustness=wet)
    assert slip_gradient(controller.parts) == pytest.approx(SteadySlip.of(P).c / stiffness,
                                                            rel=0.05)


def test_a_step_of_the_reference_yaw_rate_teaches_no_grip():
    """A new path may step the reference yaw rate; the car's yaw does not accelerate so."""
    controller = LPVCascade()
    state = VehicleState(0.0, 0.0, 0.0, 5.0, -0.005, 0.2)
    ref = ReferencePoint(0.0, 0.0, 0.0, 5.0, 0.2, 0.0, 0.04, 0.0, 0.04)
    for _ in range(300):
        controller.step(state, ref)
    learnt = slip_gradient(controller.parts)
    controller.step(state, ref._replace(yaw_rate=0.5))
    assert slip_gradient(controller.parts) == pytest.approx(learnt, rel=1e-3)
