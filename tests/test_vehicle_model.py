"""Analytic checks of the nonlinear plant and its low-speed regime."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sumo_lpv.vehicle import (
    BicyclePlant,
    BodyGeometry,
    VehicleParams,
    VehicleState,
    derivatives,
)

P = VehicleParams()


def test_a_body_sized_to_another_length_keeps_its_front():
    """``BodyGeometry.sized``: SUMO's 5 m, 1.8 m wide car around the plant's axles, the
    CoG to front bumper unchanged, the rest behind; shorter than the front and the axles,
    no rear overhang."""
    params, body = VehicleParams(), BodyGeometry()
    long = body.sized(params, 5.0, 1.8)
    assert long.length(params) == pytest.approx(5.0) and long.width == 1.8
    assert long.cog_to_front(params) == body.cog_to_front(params)
    assert long.cog_to_front(params) + long.cog_to_rear(params) == pytest.approx(5.0)
    assert body.sized(params, 2.0, 1.6).rear_overhang == 0.0


def test_straight_line_force_balances_drag_and_friction():
    """The resistance the planner and the baselines assume is what the plant feels."""
    v = 12.0
    force = P.resistance(v)
    assert force > P.resistance(6.0) > P.resistance(0.5) > 0.0  # drag grows with speed
    d = derivatives(P, VehicleState(speed=v), force, 0.0)
    assert d.speed == pytest.approx(0.0, abs=1e-12)
    plant = BicyclePlant(P, VehicleState(speed=v))
    for _ in range(1000):
        plant.step(force, 0.0, 0.01)
    assert plant.state.speed == pytest.approx(v, abs=1e-9)
    assert plant.state.x == pytest.approx(v * 10.0, rel=1e-9)
    assert plant.state.y == pytest.approx(0.0, abs=1e-12)


def test_steady_cornering_lateral_acceleration_is_v_times_omega():
    steer = math.radians(3.0)
    plant = BicyclePlant(P, VehicleState(speed=8.0))
    # hold the speed near 8 m/s with a simple force law, then let everything settle
    for _ in range(3000):
        s = plant.state
        force = P.resistance(s.speed) + 3000.0 * (8.0 - s.speed)
        plant.step(force, steer, 0.01)
    s = plant.state
    d = derivatives(P, s, P.resistance(s.speed) + 3000.0 * (8.0 - s.speed), steer)
    assert abs(d.yaw_rate) < 1e-6 and abs(d.slip) < 1e-6  # settled
    # the CoG's course turns at omega when the slip is steady, so the path is a circle of
    # radius v / omega: its centripetal acceleration, measured from the positions, is v omega
    positions = []
    for _ in range(200):
        plant.step(P.resistance(plant.state.speed)
                   + 3000.0 * (8.0 - plant.state.speed), steer, 0.01)
        positions.append((plant.state.x, plant.state.y))
    xy = np.array(positions)
    vel = np.gradient(xy, 0.01, axis=0)[5:-5]
    acc = np.gradient(np.gradient(xy, 0.01, axis=0), 0.01, axis=0)[5:-5]
    measured = np.abs(vel[:, 0] * acc[:, 1] - vel[:, 1] * acc[:, 0]) / np.linalg.norm(vel, axis=1)
    assert measured.mean() == pytest.approx(s.speed * s.yaw_rate, rel=1e-3)


def test_braking_limits_allow_comfortable_and_emergency_stops():
    assert P.min_force < 0
    assert P.max_deceleration() >= 6.0
    plant = BicyclePlant(P, VehicleState(speed=10.0))
    plant.step(P.min_force, 0.0, 0.1)
    assert (10.0 - plant.state.speed) / 0.1 >= 6.0
    comfortable = BicyclePlant(P, VehicleState(speed=10.0))
    comfortable.step(-3.0 * P.mass + P.resistance(10.0), 0.0, 0.1)
    assert (10.0 - comfortable.state.speed) / 0.1 == pytest.approx(3.0, rel=0.02)


def test_stop_stand_and_go_stays_finite():
    plant = BicyclePlant(P, VehicleState(speed=6.0, yaw_rate=0.1, slip=0.01))
    steer = 0.2
    while plant.state.speed > 0.0:
        plant.step(P.min_force, steer, 0.01)
    stop_x = plant.state.x
    for _ in range(500):  # stand 5 s with steering and a light brake
        plant.step(-200.0, steer, 0.01)
        assert plant.state.speed == 0.0
        assert np.isfinite(plant.state).all()
    assert plant.state.x == pytest.approx(stop_x, abs=1e-9)
    assert abs(plant.state.yaw_rate) < 1e-9  # no yaw at standstill
    plant.step(50.0, 0.0, 0.01)  # no friction at standstill: any force starts it
    assert plant.state.speed > 0.0
    for _ in range(500):  # and a force above rolling friction accelerates it
        plant.step(1000.0, 0.0, 0.01)
        assert np.isfinite(plant.state).all()
    assert plant.state.speed > 2.0


def test_low_speed_blend_is_continuous():
    for v in (P.kinematic_below, P.dynamic_above):
        below = derivatives(P, VehicleState(speed=v - 1e-7, slip=0.02, yaw_rate=0.05), 400, 0.1)
        above = derivatives(P, VehicleState(speed=v + 1e-7, slip=0.02, yaw_rate=0.05), 400, 0.1)
        assert np.allclose(below, above, atol=1e-4)


def test_actuators_are_saturated():
    plant = BicyclePlant(P)
    assert plant.saturate(1e6, 1.0) == (P.max_force, P.max_steer)
    assert plant.saturate(-1e6, -1.0) == (P.min_force, -P.max_steer)
