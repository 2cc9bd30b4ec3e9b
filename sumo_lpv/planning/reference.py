"""Reference points: the desired CoG pose and motion handed to the controllers."""

from __future__ import annotations

from typing import NamedTuple

from sumo_lpv.planning.path import Path
from sumo_lpv.planning.slip import SteadySlip


class ReferencePoint(NamedTuple):
    """Desired CoG pose and motion at one instant (world frame, SI units, radians)."""

    x: float
    y: float
    yaw: float
    speed: float
    yaw_rate: float
    accel: float = 0.0
    curvature: float = 0.0


def reference_at(path: Path, s: float, v: float, a: float,
                 slip: SteadySlip | None) -> ReferencePoint:
    """The reference at arc length ``s`` with speed ``v``, acceleration ``a``.

    With a slip model the yaw is the path heading minus the steady-state sideslip and the
    yaw rate is the derivative of that yaw (``sumo_lpv.planning.slip``).
    """
    x, y, heading, kappa, dkappa = path.at(s)
    yaw, yaw_rate = heading, v * kappa
    if slip is not None:
        yaw -= slip.slip(v, kappa)
        yaw_rate -= slip.slip_rate(v, a, kappa, dkappa)
    return ReferencePoint(x, y, yaw, v, yaw_rate, a, kappa)
