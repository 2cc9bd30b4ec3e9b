"""Steady-state sideslip of the bicycle model, to turn a path into yaw references.

A car with sideslip does not point along its path: in steady cornering the CoG velocity is
alpha_ss = kappa (b - M a v^2 / (L Cx)) off the yaw (moment balance a F_yF = b F_yR and
F_yF + F_yR = M v^2 kappa with F_yR = Cx (b kappa - alpha)). A reference yaw equal to the
path heading would ask for a lateral offset in every curve, and a reference yaw rate v kappa
would contradict the reference yaw wherever the slip changes. So the references are
    yaw_d = heading - alpha_ss,   omega_d = v kappa - d(alpha_ss)/dt.
"""

from __future__ import annotations

from dataclasses import dataclass

from sumo_lpv.vehicle.params import VehicleParams


@dataclass(frozen=True)
class SteadySlip:
    """alpha_ss(v, kappa) = kappa (b - c v^2); b in m, c in s^2/m."""

    b: float
    c: float

    @classmethod
    def of(cls, params: VehicleParams) -> SteadySlip:
        return cls(params.b, params.mass * params.a / (params.wheelbase
                                                      * params.cornering_stiffness))

    def slip(self, speed: float, curvature: float) -> float:
        """alpha_ss in rad at ``speed`` m/s on ``curvature`` 1/m."""
        return curvature * (self.b - self.c * speed * speed)

    def slip_rate(self, speed: float, accel: float, curvature: float,
                  curvature_rate: float) -> float:
        """d(alpha_ss)/dt in rad/s, with dkappa/dt = v dkappa/ds."""
        return (speed * curvature_rate * (self.b - self.c * speed * speed)
                - 2.0 * self.c * speed * accel * curvature)
