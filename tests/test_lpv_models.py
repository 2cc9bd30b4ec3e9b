"""The LPV models against the nonlinear model they come from."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sumo_lpv.lpv import models
from sumo_lpv.vehicle import VehicleParams, VehicleState, derivatives

P = VehicleParams()


def alpha_dot(v, alpha, omega, delta, force=0.0):
    return derivatives(P, VehicleState(speed=v, slip=alpha, yaw_rate=omega), force, delta).slip


def omega_dot(v, alpha, omega, delta):
    return derivatives(P, VehicleState(speed=v, slip=alpha, yaw_rate=omega), 0.0, delta).yaw_rate


@pytest.mark.parametrize("v", [1.5, 5.0, 18.0])
@pytest.mark.parametrize("delta", [-0.4, -0.1, 0.0, 0.2, 0.43])
def test_alpha_row_matches_the_nonlinear_model(v, delta):
    A = models.vehicle_A(P, v, delta)
    B = models.vehicle_B(P, v, delta)
    h = 1e-6
    # d alpha'/d omega at alpha = 0: the exact Jacobian, for every delta
    jac_omega = (alpha_dot(v, 0, h, delta) - alpha_dot(v, 0, -h, delta)) / (2 * h)
    assert A[1, 2] == pytest.approx(jac_omega, rel=1e-6)
    # the delta column is the exact secant at alpha = omega = 0
    assert B[1, 1] * delta == pytest.approx(alpha_dot(v, 0, 0, delta), abs=1e-9)
    # omega row: exact Jacobians and secant as well
    assert A[2, 1] == pytest.approx((omega_dot(v, h, 0, delta) - omega_dot(v, -h, 0, delta))
                                    / (2 * h), rel=1e-6)
    assert A[2, 2] == pytest.approx((omega_dot(v, 0, h, delta) - omega_dot(v, 0, -h, delta))
                                    / (2 * h), rel=1e-6)
    assert B[2, 1] * delta == pytest.approx(omega_dot(v, 0, 0, delta), abs=1e-9)


@pytest.mark.parametrize("v", [1.5, 5.0, 18.0])
def test_alpha_row_is_the_jacobian_at_zero_steering(v):
    """At delta = 0 and zero force the whole linearised alpha row is the Jacobian."""
    h = 1e-6
    A = models.vehicle_A(P, v, 0.0)
    jac_alpha = (alpha_dot(v, h, 0, 0.0) - alpha_dot(v, -h, 0, 0.0)) / (2 * h)
    assert A[1, 1] == pytest.approx(jac_alpha, rel=1e-6)
    # the paper's printed A22 = Cx (cos d - 1) / (M v) is 0 here: the sign error
    paper_a22 = P.cornering_stiffness * (math.cos(0.0) - 1) / (P.mass * v)
    assert abs(paper_a22 - jac_alpha) > 0.5 * abs(jac_alpha)


def test_sinc_is_defined_at_zero():
    assert models.sinc(0.0) == 1.0
    assert models.sinc(1e-5) == pytest.approx(math.sin(1e-5) / 1e-5, rel=1e-12)
    assert models.sinc(0.139) == pytest.approx(math.sin(0.139) / 0.139, rel=1e-12)


def test_kinematic_error_model_matches_the_rotated_error_dynamics():
    """x_e' from eq. 10 equals A x + B u - B r for random values."""
    rng = np.random.default_rng(1)
    for _ in range(20):
        xe, ye, te, omega, vd, v, wd = rng.uniform(-1, 1, 7)
        vd = 5 + vd
        lhs = np.array([omega * ye + vd * math.cos(te) - v, -omega * xe + vd * math.sin(te),
                        wd - omega])
        A = models.kinematic_A(vd, omega, te)
        B = models.KINEMATIC_B
        rhs = A @ [xe, ye, te] + B @ [v, omega] - B @ [vd * math.cos(te), wd]
        assert np.allclose(lhs, rhs, atol=1e-12)


def test_dynamic_model_shape_and_integrator():
    A = models.dynamic_A(P, 5.0, 0.6, 10.0)
    B = models.dynamic_B(10.0)
    assert A.shape == (6, 6) and B.shape == (6, 2)
    assert A[5, 2] == -1.0 and A[3, 3] == A[4, 4] == -10.0
    assert np.allclose(A[:3, 4], models.vehicle_B(P, 5.0, 0.6 - models.DEFAULT_SIGMA_OFFSET)[:, 1])


def test_feedforward_gives_unit_dc_gain(shipped_design):
    K = shipped_design.dynamic.schedule().gain((7.0, 0.7))
    A5 = models.filtered_A(P, 7.0, 0.7 - models.DEFAULT_SIGMA_OFFSET, 10.0)
    B5 = models.filtered_B(10.0)
    N = models.feedforward_gain(A5, B5, K[:, :5])
    x_ss = np.linalg.solve(-(A5 + B5 @ K[:, :5]), B5 @ N @ [6.0, 0.2])
    assert x_ss[[0, 2]] == pytest.approx([6.0, 0.2], rel=1e-9)


def test_tabulated_feedforward_matches_the_exact_solve(shipped_design):
    from sumo_lpv.lpv.feedforward import exact_feedforward, feedforward_at, feedforward_grid

    d = shipped_design.settings.dynamic
    schedule = shipped_design.dynamic.schedule()
    grid = feedforward_grid(P, schedule, d.filter_gain, d.sigma_offset)
    rng = np.random.default_rng(5)
    worst = 0.0
    for v, sigma in zip(rng.uniform(*d.v_bounds, 200), rng.uniform(*d.sigma_bounds, 200),
                        strict=True):
        exact = exact_feedforward(P, schedule, d.filter_gain, d.sigma_offset, v, sigma)
        worst = max(worst, np.abs(np.array(feedforward_at(grid, v, sigma)) - exact.ravel()).max()
                    / np.abs(exact).max())
    assert worst < 5e-3
