"""The controller interface every simulator drives, and its output type."""

from __future__ import annotations

import math
from typing import NamedTuple, Protocol

from numba import njit

from sumo_lpv.planning.reference import ReferencePoint
from sumo_lpv.vehicle.model import VehicleState


class Actuation(NamedTuple):
    """Commands to the plant: rear force [N] (negative brakes) and front steering [rad]."""

    force: float
    steer: float


class Controller(Protocol):
    """Called once per inner sample (``sample_time_s``) with the measured state."""

    name: str
    sample_time_s: float
    saturation_count: int

    def follow(self, path) -> None:
        """The path being tracked (``planning.Path``); geometric trackers steer from it."""

    def reset(self, state: VehicleState) -> None:
        """Forget all internal state and start from ``state``."""

    def step(self, state: VehicleState, reference: ReferencePoint) -> Actuation:
        """Commands to hold until the next call."""


@njit(cache=True)
def wrap_angle(angle: float) -> float:
    """Angle wrapped to [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True)
def pose_errors(x: float, y: float, yaw: float, x_ref: float, y_ref: float,
                yaw_ref: float) -> tuple[float, float, float]:
    """(x_e, y_e, theta_e) of the paper's eq. 9: the world error rotated into the frame ``yaw``."""
    dx, dy = x_ref - x, y_ref - y
    c, s = math.cos(yaw), math.sin(yaw)
    return c * dx + s * dy, -s * dx + c * dy, wrap_angle(yaw_ref - yaw)


def body_frame_errors(
    x: float, y: float, yaw: float, reference: ReferencePoint
) -> tuple[float, float, float]:
    """``pose_errors`` towards a reference point."""
    return pose_errors(x, y, yaw, reference.x, reference.y, reference.yaw)
