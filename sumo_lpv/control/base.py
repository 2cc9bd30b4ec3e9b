"""The controller interface every simulator drives, and its output type."""

from __future__ import annotations

import math
from typing import NamedTuple, Protocol

from numba import njit

from sumo_lpv.planning.path import ArcPath
from sumo_lpv.planning.reference import ReferencePoint
from sumo_lpv.vehicle.model import VehicleState
from sumo_lpv.vehicle.params import VehicleParams


class Actuation(NamedTuple):
    """Commands to the plant: rear force [N] (negative brakes) and front steering [rad]."""

    force: float
    steer: float


HOLD_BELOW = 0.5
"""Speed [m/s] below which a car whose reference stands is braked and held."""
HOLD_FORCE = 500.0
"""Brake force [N] that holds the car at a standstill."""


class Controller(Protocol):
    """Called once per inner sample (``sample_time_s``) with the measured state."""

    @property
    def name(self) -> str:
        """The controller's name in scenarios (``control.registry.NAMES``)."""

    @property
    def params(self) -> VehicleParams:
        """The vehicle it is designed for (and that its plant is built from)."""

    @property
    def sample_time_s(self) -> float:
        """Inner sample time, s."""

    @property
    def saturation_count(self) -> int:
        """Samples whose commands hit an actuator limit so far."""

    @property
    def scheduling_clamped_count(self) -> int:
        """Samples whose scheduling point lay outside the design polytope (0 unscheduled)."""

    @property
    def design_key(self) -> str | None:
        """Key of the LMI design it runs (``DesignSettings.key``), None for no design."""

    def follow(self, path: ArcPath) -> None:
        """The path being tracked; geometric trackers steer from it."""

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
