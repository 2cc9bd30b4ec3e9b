"""Vehicle parameters of the paper's Table 2, plus actuator limits and low-speed settings."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class VehicleParams:
    """Physical parameters (SI units) of the two-wheel bicycle model.

    The first ten fields are the paper's Table 2 (a, b, M, I, Cd, Ar, rho, mu, Cx) and g.
    The actuator limits are ours: the paper bounds steering through its sigma interval
    (delta in +-25 deg) and has no brakes; here a negative rear force is braking.
    """

    a: float = 0.758  # m, CoG to front axle
    b: float = 1.036  # m, CoG to rear axle
    mass: float = 683.0  # kg (M)
    yaw_inertia: float = 560.94  # kg m^2 (I)
    drag_coefficient: float = 0.36  # - (Cd)
    frontal_area: float = 1.91  # m^2 (Ar)
    air_density: float = 1.184  # kg/m^3 (rho)
    friction_coefficient: float = 0.09  # - (mu), rolling friction
    cornering_stiffness: float = 25000.0  # N/rad (Cx), both axles
    gravity: float = 9.81  # m/s^2 (g)
    max_steer: float = math.radians(25.0)  # rad, |delta| limit
    max_force: float = 2500.0  # N, largest traction force at the rear wheels
    min_force: float = -4500.0  # N, strongest braking force (negative)
    kinematic_below: float = 0.5  # m/s, pure kinematic bicycle below this speed
    dynamic_above: float = 1.0  # m/s, pure dynamic model above this speed
    kinematic_lag: float = 0.01  # s, relaxation of slip and yaw rate in the kinematic regime
    friction_fade_speed: float = 0.1  # m/s, rolling friction fades linearly to 0 below this

    @property
    def wheelbase(self) -> float:
        """Axle distance a + b in m."""
        return self.a + self.b

    @property
    def friction_force(self) -> float:
        """Rolling friction mu*M*g in N (about 603 N) when moving."""
        return self.friction_coefficient * self.mass * self.gravity

    @property
    def drag_factor(self) -> float:
        """k in F_drag = k v^2, N s^2/m^2."""
        return 0.5 * self.drag_coefficient * self.air_density * self.frontal_area

    def resistance(self, speed: float) -> float:
        """Drag plus friction F_df in N at ``speed`` m/s (the paper's F_df when moving)."""
        friction = self.friction_force * min(1.0, max(speed, 0.0) / self.friction_fade_speed)
        return self.drag_factor * speed * speed + friction

    def max_deceleration(self) -> float:
        """Strongest deceleration in m/s^2 at low speed: full brake plus friction."""
        return (-self.min_force + self.friction_force) / self.mass


@dataclass(frozen=True)
class BodyGeometry:
    """Outer dimensions, for placing the car in traffic (not part of the dynamics)."""

    front_overhang: float = 0.6  # m, front axle to front bumper
    rear_overhang: float = 0.6  # m, rear axle to rear bumper
    width: float = 1.6  # m

    def length(self, params: VehicleParams) -> float:
        """Bumper to bumper, m."""
        return self.front_overhang + params.wheelbase + self.rear_overhang

    def cog_to_front(self, params: VehicleParams) -> float:
        """CoG to front bumper, m."""
        return params.a + self.front_overhang

    def cog_to_rear(self, params: VehicleParams) -> float:
        """CoG to rear bumper, m."""
        return params.b + self.rear_overhang

    def sized(self, params: VehicleParams, length: float, width: float) -> BodyGeometry:
        """This geometry as a body ``length`` m long (bumper to bumper) and ``width`` m
        wide: the same front (CoG to front bumper), the rear overhang what is left (none
        when the length is shorter than the front overhang and the wheelbase)."""
        rear = max(length - self.front_overhang - params.wheelbase, 0.0)
        return BodyGeometry(self.front_overhang, rear, width)
