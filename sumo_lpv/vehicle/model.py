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

``derivative`` and ``rk4_step`` are compiled with numba (cached on disk after the first
use), so that compiled loops (``sumo_lpv.inner_loop``) run the plant without Python.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from sumo_lpv.vehicle.params import VehicleParams


class VehicleState(NamedTuple):
    """Plant state at the CoG in the world frame (SI units, radians)."""

    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0
    speed: float = 0.0
    slip: float = 0.0
    yaw_rate: float = 0.0


class PlantConstants(NamedTuple):
    """What the compiled model needs of ``VehicleParams`` (SI units), as plain floats."""

    mass: float
    yaw_inertia: float
    a: float
    b: float
    cornering_stiffness: float
    wheelbase: float
    drag_factor: float
    friction_force: float
    friction_fade_speed: float
    kinematic_below: float
    dynamic_above: float
    kinematic_lag: float
    min_force: float
    max_force: float
    max_steer: float

    @classmethod
    def of(cls, p: VehicleParams) -> PlantConstants:
        return cls(p.mass, p.yaw_inertia, p.a, p.b, p.cornering_stiffness, p.wheelbase,
                   p.drag_factor, p.friction_force, p.friction_fade_speed, p.kinematic_below,
                   p.dynamic_above, p.kinematic_lag, p.min_force, p.max_force, p.max_steer)


@njit(cache=True)
def derivative(x, y, yaw, v, alpha, omega, force, steer, c):
    """State derivative (6 floats) at (x, y, yaw, v, alpha, omega) for ``PlantConstants`` c."""
    return _derivative(x, y, yaw, v, alpha, omega, force, steer, math.cos(steer),
                       math.sin(steer), math.tan(steer), c)


@njit(cache=True)
def _derivative(x, y, yaw, v, alpha, omega, force, steer, cos_d, sin_d, tan_d, c):
    """``derivative`` with the steering's cosine, sine and tangent given (an RK4 step
    holds the steering, so they are taken once per step)."""
    if v < 0.0:
        v = 0.0
    M, a, b, Cx, L = c.mass, c.a, c.b, c.cornering_stiffness, c.wheelbase
    fade = c.friction_force if v >= c.friction_fade_speed else \
        c.friction_force * v / c.friction_fade_speed
    resistance = c.drag_factor * v * v + fade
    dv = dalpha = domega = 0.0
    if v >= c.kinematic_below:
        fyf = Cx * (steer - alpha - a * omega / v)
        fyr = Cx * (-alpha + b * omega / v)
        ca, sa = math.cos(alpha), math.sin(alpha)
        sin_ad = sa * cos_d - ca * sin_d  # sin(alpha - delta)
        cos_ad = ca * cos_d + sa * sin_d  # cos(alpha - delta)
        dv = (force * ca + fyf * sin_ad + fyr * sa - resistance) / M
        dalpha = (-force * sa + fyf * cos_ad + fyr * ca) / (M * v) - omega
        domega = (a * fyf * cos_d - b * fyr) / c.yaw_inertia
    if v < c.dynamic_above:
        alpha_k = math.atan(b * tan_d / L)
        omega_k = v * math.cos(alpha_k) * tan_d / L
        dv_k = (force - resistance) / M
        dalpha_k = (alpha_k - alpha) / c.kinematic_lag
        domega_k = (omega_k - omega) / c.kinematic_lag
        if v < c.kinematic_below:
            dv, dalpha, domega = dv_k, dalpha_k, domega_k
        else:
            s = (v - c.kinematic_below) / (c.dynamic_above - c.kinematic_below)
            w = s * s * (3.0 - 2.0 * s)  # smoothstep: 0 at kinematic_below, 1 at dynamic_above
            dv = w * dv + (1.0 - w) * dv_k
            dalpha = w * dalpha + (1.0 - w) * dalpha_k
            domega = w * domega + (1.0 - w) * domega_k
    if v <= 0.0 and dv < 0.0:
        dv = 0.0  # brakes hold the car; they do not reverse it
    heading = yaw + alpha
    return v * math.cos(heading), v * math.sin(heading), omega, dv, dalpha, domega


@njit(cache=True)
def saturate(force, steer, c):
    """The commands clipped to the actuator limits (N, rad)."""
    return (min(max(force, c.min_force), c.max_force),
            min(max(steer, -c.max_steer), c.max_steer))


@njit(cache=True)
def rk4_step(x, force, steer, dt, substeps, c):
    """Advance the state array ``x`` (6,) in place by ``dt`` s with constant, saturated inputs."""
    force, steer = saturate(force, steer, c)
    d = (steer, math.cos(steer), math.sin(steer), math.tan(steer))
    h = dt / substeps
    for _ in range(substeps):
        k1 = _derivative(x[0], x[1], x[2], x[3], x[4], x[5], force, *d, c)
        k2 = _derivative(x[0] + 0.5 * h * k1[0], x[1] + 0.5 * h * k1[1],
                         x[2] + 0.5 * h * k1[2], x[3] + 0.5 * h * k1[3],
                         x[4] + 0.5 * h * k1[4], x[5] + 0.5 * h * k1[5], force, *d, c)
        k3 = _derivative(x[0] + 0.5 * h * k2[0], x[1] + 0.5 * h * k2[1],
                         x[2] + 0.5 * h * k2[2], x[3] + 0.5 * h * k2[3],
                         x[4] + 0.5 * h * k2[4], x[5] + 0.5 * h * k2[5], force, *d, c)
        k4 = _derivative(x[0] + h * k3[0], x[1] + h * k3[1], x[2] + h * k3[2],
                         x[3] + h * k3[3], x[4] + h * k3[4], x[5] + h * k3[5], force, *d, c)
        for i in range(6):
            x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i])
        if x[3] < 0.0:
            x[3] = 0.0


def derivatives(
    params: VehicleParams, state: VehicleState, force: float, steer: float
) -> VehicleState:
    """State derivative of the plant at ``state`` for rear force [N] and steering [rad]."""
    return VehicleState(*derivative(*state, force, steer, PlantConstants.of(params)))


class BicyclePlant:
    """The nonlinear plant with saturated actuators, integrated by fixed-step RK4.

    The state lives in the float array ``x`` (x, y, yaw, v, alpha, omega), which compiled
    loops advance in place; ``state`` is its ``VehicleState`` view.
    """

    def __init__(
        self, params: VehicleParams, state: VehicleState | None = None, substeps: int = 1
    ) -> None:
        if substeps < 1:
            raise ValueError("substeps must be >= 1")
        self.params = params
        self.constants = PlantConstants.of(params)
        self.x = np.array(state or VehicleState(), dtype=float)
        self.substeps = substeps

    @property
    def state(self) -> VehicleState:
        return VehicleState(*self.x.tolist())

    @state.setter
    def state(self, value: VehicleState) -> None:
        self.x[:] = value

    def saturate(self, force: float, steer: float) -> tuple[float, float]:
        """Clip the commands to the actuator limits (N, rad)."""
        return saturate(force, steer, self.constants)

    def step(self, force: float, steer: float, dt: float) -> VehicleState:
        """Advance ``dt`` seconds with constant (saturated) inputs; return the new state."""
        rk4_step(self.x, force, steer, dt, self.substeps, self.constants)
        return self.state
