"""Geometric path trackers on the same plant: pure pursuit and the Stanley controller.

Both steer from the reference path (set with ``follow(path)``) and use ``SpeedPI`` for
the rear force; the reference point gives the speed and acceleration to track.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod

from sumo_lpv.control.base import Actuation, wrap_angle
from sumo_lpv.control.speed_pi import SpeedPI
from sumo_lpv.planning.path import ArcPath
from sumo_lpv.planning.reference import ReferencePoint
from sumo_lpv.vehicle.model import VehicleState
from sumo_lpv.vehicle.params import VehicleParams


class _PathTracker(ABC):
    """Steering from the path (``steer``), rear force from ``SpeedPI``."""

    name = ""
    sample_time_s = 0.01
    design_key = None
    scheduling_clamped_count = 0

    def __init__(self, params: VehicleParams) -> None:
        self.params = params
        self.speed = SpeedPI(params, self.sample_time_s)
        self.path: ArcPath | None = None
        self._s = 0.0

    @property
    def saturation_count(self) -> int:
        return self.speed.saturation_count

    def follow(self, path: ArcPath) -> None:
        self.path = path

    def reset(self, state: VehicleState) -> None:
        self.speed.reset()
        self._s = self.path.project(state.x, state.y, 0.0, 50.0) if self.path else 0.0

    def step(self, state: VehicleState, reference: ReferencePoint) -> Actuation:
        steer = self.steer(state, self.path) if self.path is not None else 0.0
        limit = self.params.max_steer
        return Actuation(self.speed.force(state.speed, reference.speed, reference.accel),
                         min(max(steer, -limit), limit))

    @abstractmethod
    def steer(self, state: VehicleState, path: ArcPath) -> float:
        """Steering angle [rad] towards ``path`` (before the limit)."""


class PurePursuit(_PathTracker):
    """delta = atan(2 L sin(eta) / l_d), l_d = max(min_lookahead, gain * v), from the rear
    axle to the path point l_d ahead."""

    name = "pure-pursuit"

    def __init__(self, params: VehicleParams, lookahead_gain: float = 0.8,
                 min_lookahead: float = 4.0) -> None:
        super().__init__(params)
        self.gain, self.min_lookahead = lookahead_gain, min_lookahead

    def steer(self, state: VehicleState, path: ArcPath) -> float:
        p = self.params
        rx = state.x - p.b * math.cos(state.yaw)
        ry = state.y - p.b * math.sin(state.yaw)
        self._s = path.project(rx, ry, self._s, 3.0)
        lookahead = max(self.min_lookahead, self.gain * state.speed)
        tx, ty, *_ = path.at(self._s + lookahead)
        eta = wrap_angle(math.atan2(ty - ry, tx - rx) - state.yaw)
        distance = max(math.hypot(tx - rx, ty - ry), 1e-3)
        return math.atan2(2.0 * p.wheelbase * math.sin(eta), distance)


class Stanley(_PathTracker):
    """delta = heading error + atan(k e / (k_soft + v)) at the front axle."""

    name = "stanley"

    def __init__(self, params: VehicleParams, gain: float = 1.5, softening: float = 1.0) -> None:
        super().__init__(params)
        self.gain, self.softening = gain, softening

    def steer(self, state: VehicleState, path: ArcPath) -> float:
        p = self.params
        fx = state.x + p.a * math.cos(state.yaw)
        fy = state.y + p.a * math.sin(state.yaw)
        self._s = path.project(fx, fy, self._s, 3.0)
        px, py, heading, *_ = path.at(self._s)
        # cross-track error, positive when the path is to the left of the front axle
        e = -math.sin(heading) * (px - fx) + math.cos(heading) * (py - fy)
        return wrap_angle(heading - state.yaw) + math.atan2(self.gain * e,
                                                            self.softening + state.speed)
