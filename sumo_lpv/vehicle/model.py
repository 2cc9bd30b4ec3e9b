"""Nonlinear dynamic bicycle model of the paper (Section 2) with a low-speed regime, and RK4.

State (world frame W, CoG): x, y [m], yaw theta [rad, counter-clockwise from x],
speed v [m/s, magnitude of the CoG velocity], slip alpha [rad, velocity direction minus yaw],
yaw rate omega [rad/s]. Inputs: rear force F_xR [N, negative brakes], steering delta [rad].

Above ``params.dynamic_above`` the derivatives are the paper's:
    v'     = (F cos a + F_yF sin(a - d) + F_yR sin a - F_df) / M
    alpha' = (-F sin a + F_yF cos(a - d) + F_yR cos a) / (M v) - omega
    omega' = (a F_yF cos d - b F_yR) / I
    F_yF = Cx (d - alpha - a omega / v),  F_yR = Cx (-alpha + b omega / v)
and x' = v cos(theta + alpha), y' = v sin(theta + alpha), theta' = omega.
That model is singular at v = 0, so below ``params.kinematic_below`` slip and yaw rate relax
(time constant ``kinematic_lag``) to the kinematic bicycle's values
    alpha_k = atan(b tan d / L),  omega_k = v cos(alpha_k) tan d / L,
with a smooth blend in between. Friction fades out at standstill and brakes cannot reverse
the car, so it can stop, stand still with finite states, and start again.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

from sumo_lpv.vehicle.params import VehicleParams

Derivative = Callable[
    [float, float, float, float, float, float, float, float],
    tuple[float, float, float, float, float, float],
]


class VehicleState(NamedTuple):
    """Plant state at the CoG in the world frame (SI units, radians)."""

    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0
    speed: float = 0.0
    slip: float = 0.0
    yaw_rate: float = 0.0

    @property
    def course(self) -> float:
        """Direction of the CoG velocity, yaw + slip, in rad."""
        return self.yaw + self.slip


def make_derivative(p: VehicleParams) -> Derivative:
    """Return f(x, y, yaw, v, alpha, omega, force, steer) -> state derivative (6 floats)."""
    M, I, a, b, Cx = p.mass, p.yaw_inertia, p.a, p.b, p.cornering_stiffness
    L = p.wheelbase
    k_drag, f_fric, v_fade = p.drag_factor, p.friction_force, p.friction_fade_speed
    v_lo, v_hi, inv_lag = p.kinematic_below, p.dynamic_above, 1.0 / p.kinematic_lag
    sin, cos, atan, tan = math.sin, math.cos, math.atan, math.tan

    def f(x, y, yaw, v, alpha, omega, force, steer):
        if v < 0.0:
            v = 0.0
        resistance = k_drag * v * v + (f_fric if v >= v_fade else f_fric * v / v_fade)
        if v >= v_lo:
            vd = v
            fyf = Cx * (steer - alpha - a * omega / vd)
            fyr = Cx * (-alpha + b * omega / vd)
            ca, sa = cos(alpha), sin(alpha)
            dv = (force * ca + fyf * sin(alpha - steer) + fyr * sa - resistance) / M
            dalpha = (-force * sa + fyf * cos(alpha - steer) + fyr * ca) / (M * vd) - omega
            domega = (a * fyf * cos(steer) - b * fyr) / I
        if v < v_hi:
            alpha_k = atan(b * tan(steer) / L)
            omega_k = v * cos(alpha_k) * tan(steer) / L
            dv_k = (force - resistance) / M
            dalpha_k = (alpha_k - alpha) * inv_lag
            domega_k = (omega_k - omega) * inv_lag
            if v < v_lo:
                dv, dalpha, domega = dv_k, dalpha_k, domega_k
            else:
                s = (v - v_lo) / (v_hi - v_lo)
                w = s * s * (3.0 - 2.0 * s)  # smoothstep: 0 at v_lo, 1 at v_hi
                dv = w * dv + (1.0 - w) * dv_k
                dalpha = w * dalpha + (1.0 - w) * dalpha_k
                domega = w * domega + (1.0 - w) * domega_k
        if v <= 0.0 and dv < 0.0:
            dv = 0.0  # brakes hold the car; they do not reverse it
        heading = yaw + alpha
        return v * cos(heading), v * sin(heading), omega, dv, dalpha, domega

    return f


def derivatives(
    params: VehicleParams, state: VehicleState, force: float, steer: float
) -> VehicleState:
    """State derivative of the plant at ``state`` for rear force [N] and steering [rad]."""
    return VehicleState(*make_derivative(params)(*state, force, steer))


class BicyclePlant:
    """The nonlinear plant with saturated actuators, integrated by fixed-step RK4."""

    def __init__(
        self, params: VehicleParams, state: VehicleState | None = None, substeps: int = 1
    ) -> None:
        if substeps < 1:
            raise ValueError("substeps must be >= 1")
        self.params = params
        self.state = state or VehicleState()
        self.substeps = substeps
        self._f = make_derivative(params)

    def saturate(self, force: float, steer: float) -> tuple[float, float]:
        """Clip the commands to the actuator limits (N, rad)."""
        p = self.params
        force = min(max(force, p.min_force), p.max_force)
        steer = min(max(steer, -p.max_steer), p.max_steer)
        return force, steer

    def step(self, force: float, steer: float, dt: float) -> VehicleState:
        """Advance ``dt`` seconds with constant (saturated) inputs; return the new state."""
        force, steer = self.saturate(force, steer)
        f = self._f
        h = dt / self.substeps
        x, y, th, v, al, om = self.state
        for _ in range(self.substeps):
            k1 = f(x, y, th, v, al, om, force, steer)
            k2 = f(x + 0.5 * h * k1[0], y + 0.5 * h * k1[1], th + 0.5 * h * k1[2],
                   v + 0.5 * h * k1[3], al + 0.5 * h * k1[4], om + 0.5 * h * k1[5], force, steer)
            k3 = f(x + 0.5 * h * k2[0], y + 0.5 * h * k2[1], th + 0.5 * h * k2[2],
                   v + 0.5 * h * k2[3], al + 0.5 * h * k2[4], om + 0.5 * h * k2[5], force, steer)
            k4 = f(x + h * k3[0], y + h * k3[1], th + h * k3[2],
                   v + h * k3[3], al + h * k3[4], om + h * k3[5], force, steer)
            c = h / 6.0
            x += c * (k1[0] + 2.0 * (k2[0] + k3[0]) + k4[0])
            y += c * (k1[1] + 2.0 * (k2[1] + k3[1]) + k4[1])
            th += c * (k1[2] + 2.0 * (k2[2] + k3[2]) + k4[2])
            v += c * (k1[3] + 2.0 * (k2[3] + k3[3]) + k4[3])
            al += c * (k1[4] + 2.0 * (k2[4] + k3[4]) + k4[4])
            om += c * (k1[5] + 2.0 * (k2[5] + k3[5]) + k4[5])
            if v < 0.0:
                v = 0.0
        self.state = VehicleState(x, y, th, v, al, om)
        return self.state
