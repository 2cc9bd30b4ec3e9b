"""Steady-state sideslip of the bicycle model, to turn a path into yaw references.

A car with sideslip does not point along its path: in steady cornering the CoG velocity is
alpha_ss = kappa (b - M a v^2 / (L Cx)) off the yaw (moment balance a F_yF = b F_yR and
F_yF + F_yR = M v^2 kappa with F_yR = Cx (b kappa - alpha)). A reference yaw equal to the
path heading would ask for a lateral offset in every curve, and a reference yaw rate v kappa
would contradict the reference yaw wherever the slip changes. So the references are
    yaw_d = heading - alpha_ss,   omega_d = v kappa - d(alpha_ss)/dt.
alpha_ss is taken on the path's curvature lagged over RELAXATION_LENGTH m (``ArcPath``), as
tyres build up slip: with the curvature itself, d(alpha_ss)/dt, and so omega_d, would jump
wherever dkappa/ds does (at every clothoid end).
"""

from __future__ import annotations

from typing import NamedTuple

from numba import njit

from sumo_lpv.vehicle.params import VehicleParams

RELAXATION_LENGTH = 0.7  # m of path over which the reference sideslip builds up


class SteadySlip(NamedTuple):
    """alpha_ss(v, kappa) = kappa (b - c v^2); b in m, c in s^2/m."""

    b: float
    c: float

    @classmethod
    def of(cls, params: VehicleParams) -> SteadySlip:
        return cls(params.b, params.mass * params.a / (params.wheelbase
                                                      * params.cornering_stiffness))


NO_SLIP = SteadySlip(0.0, 0.0)
"""References along the path heading, with yaw rate v kappa."""


@njit(cache=True)
def steady_slip(slip, speed, curvature):
    """alpha_ss in rad at ``speed`` m/s on ``curvature`` 1/m."""
    return curvature * (slip.b - slip.c * speed * speed)


@njit(cache=True)
def steady_slip_rate(slip, speed, accel, curvature, curvature_rate):
    """d(alpha_ss)/dt in rad/s, with dkappa/dt = v dkappa/ds."""
    return (speed * curvature_rate * (slip.b - slip.c * speed * speed)
            - 2.0 * slip.c * speed * accel * curvature)
