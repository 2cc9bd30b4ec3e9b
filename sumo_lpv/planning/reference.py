"""Reference points: the desired CoG pose and motion handed to the controllers."""

from __future__ import annotations

from typing import NamedTuple

from numba import njit

from sumo_lpv.planning.path import ArcPath, path_point
from sumo_lpv.planning.slip import (
    NO_SLIP,
    RELAXATION_LENGTH,
    SteadySlip,
    steady_slip,
    steady_slip_rate,
)


class ReferencePoint(NamedTuple):
    """Desired CoG pose and motion at one instant (world frame, SI units, radians)."""

    x: float
    y: float
    yaw: float
    speed: float
    yaw_rate: float
    accel: float = 0.0
    curvature: float = 0.0  # 1/m, of the path
    sideslip: float = 0.0  # rad, path heading minus yaw: the sideslip the yaw assumes
    slip_curvature: float = 0.0  # 1/m, the lagged curvature that sideslip is built on


@njit(cache=True, inline="always")
def reference_point(grid, table, s, v, a, slip):
    """``reference_at`` on a path's arrays (``ArcPath.s``, ``ArcPath.table``)."""
    x, y, heading, kappa, kappa_slip = path_point(grid, table, s)
    alpha = steady_slip(slip, v, kappa_slip)
    build_up = (kappa - kappa_slip) / RELAXATION_LENGTH  # d(kappa_slip)/ds, 1/m^2
    return ReferencePoint(x, y, heading - alpha, v,
                          v * kappa - steady_slip_rate(slip, v, a, kappa_slip, build_up), a,
                          kappa, alpha, kappa_slip)


def reference_at(path: ArcPath, s: float, v: float, a: float,
                 slip: SteadySlip | None) -> ReferencePoint:
    """The reference at arc length ``s`` with speed ``v``, acceleration ``a``.

    With a slip model the yaw is the path heading minus the sideslip, built up over
    RELAXATION_LENGTH m towards the steady state, and the yaw rate is the derivative of that
    yaw (``sumo_lpv.planning.slip``); without one, the path heading and v kappa.
    """
    return reference_point(path.s, path.table, s, v, a, slip or NO_SLIP)
