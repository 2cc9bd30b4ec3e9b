"""The local planner: pose, speed and yaw-rate references that respect traffic.

At the kinematic rate (every ``update``) it turns what the ego sees into an envelope over
the next ``horizon`` metres of its path: the lane speed limits, a lateral-acceleration
limit on curvature, the leader (safe gap and time headway), the traffic light ahead (stop
at the stop line on red, and on amber when it can stop comfortably) and the end of the
route. A virtual reference car then follows that envelope with acceleration and jerk
limits (``speed_profile.advance``) at the inner rate, reading the envelope as it was at
the last update; its pose on the path, with the steady-state sideslip, is the reference.
Positions are arc lengths of the ego's CoG path.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sumo_lpv.planning.reference import ReferencePoint, reference_at
from sumo_lpv.planning.reference_path import ReferencePath
from sumo_lpv.planning.slip import SteadySlip
from sumo_lpv.planning.speed_profile import (
    SpeedLimits,
    advance,
    limit_backward,
    preview_time,
    read_envelope,
    speed_limit,
)

RESYNC_DISTANCE = 5.0  # m: a reference this far from the car starts again from the car


@dataclass(frozen=True)
class Traffic:
    """What constrains the ego at one kinematic step (distances from the ego's CoG)."""

    leader_gap: float = float("inf")  # m, ego front bumper to leader rear bumper
    leader_speed: float = 0.0  # m/s
    light_distance: float = float("inf")  # m, ego front bumper to the next stop line
    light_state: str = ""  # SUMO link state of that light: r, y, G, g, ...
    light_id: str = ""
    side_gap: float = float("inf")  # m, to the leader on the lane the path changes to
    side_speed: float = 0.0  # m/s
    yield_distance: float = float("inf")  # m, front bumper to a conflict it must yield at


@dataclass(frozen=True)
class PlannerLimits:
    speed: SpeedLimits
    emergency_decel: float
    min_gap: float
    time_headway: float
    stop_line_margin: float
    horizon: float
    end_margin: float = 1.0  # m before the end of the path


class LocalPlanner:
    """Owns the virtual reference car (s, v, a) along ``path``."""

    def __init__(self, path: ReferencePath, limits: PlannerLimits, slip: SteadySlip | None,
                 dt: float, s0: float = 0.0) -> None:
        self.path = path
        self.limits = limits
        self.slip = slip
        self.dt = dt
        self.s, self.v, self.a = s0, 0.0, 0.0
        self._cap = np.minimum(path.speed_limits, speed_limit(path.path, limits.speed))
        self._s_grid = path.path.s
        self._stop_for_light = ""  # light we decided to stop for
        self._target = (0.0, 0.0)  # (v_env, a_env) read at the last update
        self.stop_at = float("inf")
        self.emergency = False

    @property
    def end(self) -> float:
        return self.path.length - self.limits.end_margin

    def update(self, s_ego: float, v_ego: float, traffic: Traffic) -> None:
        """Replan the envelope for the next kinematic period."""
        lim = self.limits
        if abs(self.s - s_ego) > RESYNC_DISTANCE:
            self.s, self.v, self.a = s_ego, v_ego, 0.0
        stops = [self.end]
        # traffic light: stop on red; on amber only when a comfortable stop is possible
        if traffic.light_distance < float("inf"):
            line = s_ego + traffic.light_distance - lim.stop_line_margin
            state = traffic.light_state
            rest = max(line - self.s, 0.0)
            comfortable = self.v * self.v <= 2.0 * lim.speed.max_decel * max(rest, 1e-3)
            possible = self.v * self.v <= 2.0 * lim.emergency_decel * max(rest, 1e-3)
            decided = self._stop_for_light == traffic.light_id
            if (state in "rR" and (possible or decided)) or (
                    state in "yY" and (comfortable or decided)):
                self._stop_for_light = traffic.light_id
                stops.append(line)
            else:
                self._stop_for_light = ""
        # a junction conflict where a priority foe comes: wait before it if braking can
        if traffic.yield_distance < float("inf"):
            line = s_ego + traffic.yield_distance - lim.stop_line_margin
            if self.v * self.v <= 2.0 * lim.emergency_decel * max(line - self.s, 1e-3):
                stops.append(line)
        # leaders (ahead, and on the lane changed to, so the change merges behind them):
        # reach their speed at gap min_gap + T v_leader; a standing leader is a stop
        followed = []
        for gap, speed in ((traffic.leader_gap, traffic.leader_speed),
                           (traffic.side_gap, traffic.side_speed)):
            if gap < float("inf"):
                followed.append((s_ego + gap - lim.min_gap - lim.time_headway * speed, speed))
                if speed < 0.1:
                    stops.append(s_ego + gap - lim.min_gap)
        self.stop_at = min(stops)
        lo = np.searchsorted(self._s_grid, self.s) - 1
        hi = np.searchsorted(self._s_grid, self.s + lim.horizon) + 1
        grid = self._s_grid[max(lo, 0):hi]
        cap = self._cap[max(lo, 0):hi].copy()
        cap[grid >= self.stop_at] = 0.0
        decel = 0.8 * lim.speed.max_decel
        for target, speed in followed:
            follow2 = speed**2 + 2.0 * decel * (target - grid)
            cap = np.minimum(cap, np.sqrt(np.maximum(follow2, 0.0)))
        v2 = np.maximum(limit_backward(grid, cap * cap, decel), 0.0)
        envelope = np.sqrt(v2)
        accel = 0.5 * np.gradient(v2, grid) if len(grid) > 1 else np.zeros_like(grid)
        # the envelope as the reference car will read it for the next kinematic period
        self._target = read_envelope(grid, envelope, accel, self.s,
                                     self.s + self.v * preview_time(lim.speed))
        # emergency: the reference is already faster than the envelope allows here
        self.emergency = self.v > float(np.interp(self.s, grid, envelope)) + 0.5

    def step(self) -> ReferencePoint:
        """The reference now; then advance the reference car by one inner period."""
        now = self.reference()
        v_env, a_env = self._target
        decel = self.limits.emergency_decel if self.emergency else None
        self.s, self.v, self.a = advance(self.s, self.v, self.a, v_env, a_env,
                                         self.stop_at - self.s, self.limits.speed, self.dt,
                                         decel)
        return now

    def reference(self) -> ReferencePoint:
        return reference_at(self.path.path, self.s, self.v, self.a, self.slip)
