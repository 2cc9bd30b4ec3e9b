"""The paper's LPV control-oriented models (Section 3), with the alpha row corrected.

Kinematic error model (body frame, eq. 10-11), state x_C = (x_e, y_e, theta_e), input
u_C = (v, omega):
    x_C' = A(v_d, omega, theta_e) x_C + B u_C - B r_C,  r_C = (v_d cos theta_e, omega_d)

Dynamic model with the Apkarian filter and the yaw-rate integral, state
x_D = (v, alpha, omega, F_xR, delta, i_p), input u_f = (u_F, u_delta):
    x_D' = A(v, sigma) x_D + B u_f,   i_p' = -omega (omega_ref - omega when running).
The scheduling coordinate is sigma = delta + eps (eps = 30 deg); A is evaluated at
delta = sigma - eps, and the state holds delta itself.

The alpha row. From alpha' = (-F sin a + F_yF cos(a - d) + F_yR cos a)/(M v) - omega with
small alpha (sin a ~ a ~ 0 next to F_yF, cos(a - d) ~ cos d, cos a ~ 1), substituting
F_yF = Cx(d - a - a w/v) and F_yR = Cx(-a + b w/v):
    alpha' = -Cx (cos d + 1)/(M v) alpha + (Cx (b - a cos d)/(M v^2) - 1) omega
             + Cx cos d/(M v) d.
The paper prints the three coefficients with the opposite sign of the tyre terms
(A22 = Cx(cos d - 1)/(M v), ...), which contradicts its own nonlinear model.
The v and omega rows are the paper's: the same substitution reproduces them.
"""

from __future__ import annotations

import math

import numpy as np

from sumo_lpv.vehicle.params import VehicleParams

KINEMATIC_B = np.array([[-1.0, 0.0], [0.0, 0.0], [0.0, -1.0]])
"""Input matrix of the kinematic error model (input (v, omega))."""

DEFAULT_SIGMA_OFFSET = math.radians(30.0)
"""eps in sigma = delta + eps (rad)."""


def sinc(x: float) -> float:
    """sin(x)/x, equal to 1 at x = 0."""
    return 1.0 - x * x / 6.0 if abs(x) < 1e-4 else math.sin(x) / x


def kinematic_A(v_d: float, omega: float, theta_e: float) -> np.ndarray:
    """A(v_d [m/s], omega [rad/s], theta_e [rad]) of the kinematic error model, 3x3."""
    return np.array(
        [[0.0, omega, 0.0], [-omega, 0.0, v_d * sinc(theta_e)], [0.0, 0.0, 0.0]]
    )


def vehicle_A(p: VehicleParams, v: float, delta: float) -> np.ndarray:
    """3x3 A(delta, v) of the (v, alpha, omega) model, consistent alpha row."""
    M, I, a, b, Cx = p.mass, p.yaw_inertia, p.a, p.b, p.cornering_stiffness
    c, s = math.cos(delta), math.sin(delta)
    return np.array(
        [
            [-p.resistance(v) / (M * v), Cx * s / M, Cx * a * s / (M * v)],
            [0.0, -Cx * (c + 1.0) / (M * v), Cx * (b - a * c) / (M * v * v) - 1.0],
            [0.0, Cx * (b - a * c) / I, -Cx * (b * b + a * a * c) / (I * v)],
        ]
    )


def vehicle_B(p: VehicleParams, v: float, delta: float) -> np.ndarray:
    """3x2 input matrix multiplying (F_xR, delta) in the (v, alpha, omega) model."""
    M, I, a, Cx = p.mass, p.yaw_inertia, p.a, p.cornering_stiffness
    c, s = math.cos(delta), math.sin(delta)
    return np.array([[1.0 / M, -Cx * s / M], [0.0, Cx * c / (M * v)], [0.0, Cx * a * c / I]])


def filtered_A(p: VehicleParams, v: float, delta: float, filter_gain: float) -> np.ndarray:
    """5x5 A of the model augmented with the filter, state (v, alpha, omega, F_xR, delta)."""
    A = np.zeros((5, 5))
    A[:3, :3] = vehicle_A(p, v, delta)
    A[:3, 3:] = vehicle_B(p, v, delta)
    A[3, 3] = A[4, 4] = -filter_gain
    return A


def filtered_B(filter_gain: float) -> np.ndarray:
    """5x2 B of the filtered model, input (u_F, u_delta)."""
    B = np.zeros((5, 2))
    B[3, 0] = B[4, 1] = filter_gain
    return B


def dynamic_A(
    p: VehicleParams,
    v: float,
    sigma: float,
    filter_gain: float,
    sigma_offset: float = DEFAULT_SIGMA_OFFSET,
) -> np.ndarray:
    """6x6 A(sigma, v) with the yaw-rate integral i_p' = -omega; delta = sigma - offset."""
    A = np.zeros((6, 6))
    A[:5, :5] = filtered_A(p, v, sigma - sigma_offset, filter_gain)
    A[5, 2] = -1.0
    return A


def dynamic_B(filter_gain: float) -> np.ndarray:
    """6x2 B of the dynamic LPV model."""
    B = np.zeros((6, 2))
    B[:5] = filtered_B(filter_gain)
    return B


TRACKED_OUTPUTS = np.array([[1.0, 0, 0, 0, 0], [0, 0, 1.0, 0, 0]])
"""C selecting (v, omega) from the 5-state filtered model, for the feedforward N_ff."""


def feedforward_gain(A5: np.ndarray, B5: np.ndarray, K5: np.ndarray) -> np.ndarray:
    """N_ff = [C (-A - B K)^-1 B]^-1 (2x2) so that (v, omega) settle at (v_ref, omega_ref).

    ``K5`` is the dynamic gain without its integral column (u = K x convention). Stacks
    of A5 and K5 (leading axes) give a stack of N_ff.
    """
    dc_gain = TRACKED_OUTPUTS @ np.linalg.solve(-(A5 + B5 @ K5), B5)
    return np.linalg.inv(dc_gain)
