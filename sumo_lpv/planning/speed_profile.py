"""Speed profiles along a path: limits, curvature, acceleration and jerk."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from sumo_lpv.planning.path import ArcPath


class SpeedLimits(NamedTuple):
    """Limits of the reference (SI units)."""

    max_speed: float = 8.33  # m/s
    max_lateral_accel: float = 1.5  # m/s^2, on curves: v <= sqrt(a_lat / |kappa|)
    max_accel: float = 1.0  # m/s^2
    max_decel: float = 1.5  # m/s^2, the envelope is planned with 80 % of it
    max_jerk: float = 1.5  # m/s^3
    emergency_jerk: float = 20.0  # m/s^3, when braking beyond max_decel
    speed_gain: float = 1.5  # 1/s, how fast the profile closes on the envelope


def speed_limit(path: ArcPath, limits: SpeedLimits) -> np.ndarray:
    """Speed limit and curvature limit sqrt(a_lat / |kappa|) at each path sample, m/s."""
    kappa = np.maximum(np.abs(path.curvature), 1e-9)
    return np.minimum(limits.max_speed, np.sqrt(limits.max_lateral_accel / kappa))


def speed_envelope(s: np.ndarray, cap: np.ndarray, accel: float, decel: float,
                   v_end: float = 0.0) -> np.ndarray:
    """Largest speed under ``cap`` [m/s] that can still slow down (``decel``) for what follows.

    Forward with ``accel`` (where the car comes from does not matter for the backward part;
    the forward part removes steps a follower could not climb), backward with ``decel``.
    """
    v2 = np.array(cap, dtype=float) ** 2
    v2[-1] = min(v2[-1], v_end**2)
    return np.sqrt(limit_forward(s, limit_backward(s, v2, decel), accel))


@njit(cache=True)
def limit_backward(s: np.ndarray, v2: np.ndarray, decel: float) -> np.ndarray:
    """v^2 lowered so that every point can slow down with ``decel`` for all that follows:
    v2_i = min over j >= i of (v2_j + 2 decel (s_j - s_i)), a reversed running minimum."""
    out = np.empty(len(v2))
    lowest = np.inf
    for i in range(len(v2) - 1, -1, -1):
        lowest = min(lowest, v2[i] + 2.0 * decel * s[i])
        out[i] = lowest - 2.0 * decel * s[i]
    return out


def limit_forward(s: np.ndarray, v2: np.ndarray, accel: float) -> np.ndarray:
    """v^2 lowered so that no point needs more than ``accel`` to reach from the one before."""
    shifted = v2 - 2.0 * accel * s
    return np.minimum.accumulate(shifted) + 2.0 * accel * s


@njit(cache=True)
def time_to_reach(grid: np.ndarray, cap: np.ndarray, s: float, v: float, x: float,
                  accel: float, decel: float) -> float:
    """Time [s] a car at ``s`` [m] with speed ``v`` [m/s] takes to reach ``x`` [m] along a
    path whose speed cap [m/s] is ``cap`` at ``grid``: at each point the lower of the
    speed it can reach accelerating with ``accel`` [m/s^2] and the cap as it must slow
    down for it with ``decel`` (``limit_backward``; from the lower of ``v`` and that
    envelope at ``s``: a car above it brakes down to it), the speed taken to change
    linearly in time between points. Neither jerk nor traffic is counted: about the
    least time in which the car, driving the cap, gets there."""
    if x <= s:
        return 0.0
    lo = max(np.searchsorted(grid, s) - 1, 0)
    hi = min(np.searchsorted(grid, x) + 1, len(grid))
    part = grid[lo:hi]
    v2 = limit_backward(part, cap[lo:hi] ** 2, decel)
    time, at, speed = 0.0, s, min(v, envelope_at(part, v2, s)[0])
    for i in range(len(part) + 1):
        point = part[i] if i < len(part) else x
        if point <= at:
            continue
        point = min(point, x)
        reach = math.sqrt(v * v + 2.0 * accel * (point - s))
        ahead = min(reach, envelope_at(part, v2, point)[0])
        if speed + ahead <= 1e-9:
            return np.inf
        time += 2.0 * (point - at) / (speed + ahead)
        at, speed = point, ahead
        if at >= x:
            break
    return time


STOP_ENGAGE = 0.25
"""Share of the braking limit at which a reference starts gliding to a stop point."""


@njit(cache=True)
def advance(s: float, v: float, a: float, v_env: float, a_env: float, rest: float,
            limits: SpeedLimits, dt: float, decel: float,
            glide: float) -> tuple[float, float, float]:
    """One jerk-limited step of a reference that tracks an envelope; returns (s, v, a).

    a_des = a_env + speed_gain (v_env - v), with a_env (the envelope's own acceleration,
    read ahead by the caller) scaled by v / v_env when braking, since a car below the
    envelope needs to brake less. The car does not pass ``rest`` (m to a point where it
    must stand). When ``glide`` (m to the point it glides to rest at: ``rest``, or farther
    where the stop at ``rest`` may yet be lifted, as a lane change's wait) is finite and
    the constant deceleration that stops exactly there, v^2 / (2 glide), exceeds
    ``STOP_ENGAGE`` of the braking limit, that deceleration is used instead (or less
    acceleration, never more), so the car glides to rest at the point instead of speeding
    towards it and braking late. ``decel`` [m/s^2] bounds the braking: ``limits.max_decel``,
    or more in an emergency, where the braking also builds up at ``limits.emergency_jerk``:
    SUMO inserts cars as fast as its driver can still stop for a red light at 4.5 m/s^2
    without a jerk limit, which the comfortable jerk's ramp (1 s to 3 m/s^2) cannot
    match (barcelona_grid, density 40, a fleet of share 1.0: 17 cars inserted on 16 m
    edges ran the red light they joined in front of).
    """
    if a_env < 0.0 and v_env > 1e-3:
        a_env *= min(v / v_env, 1.0)
    a_des = a_env + limits.speed_gain * (v_env - v)
    if glide > 1e-6 and v * v / (2.0 * glide) >= STOP_ENGAGE * limits.max_decel:
        a_des = min(a_des, -v * v / (2.0 * glide))
    a_des = min(max(a_des, -decel), limits.max_accel)
    step = (limits.max_jerk if decel <= limits.max_decel else limits.emergency_jerk) * dt
    a += min(max(a_des - a, -step), step)
    v_next = v + a * dt
    if v_next <= 0.0 or (rest < 0.01 and v_next < 0.05):  # rest rather than reverse
        v_next, a = 0.0, 0.0
    s_next = s + 0.5 * (v + v_next) * dt
    if s_next >= s + rest:  # reached the point where it must stand
        return s + max(rest, 0.0), 0.0, 0.0
    return s_next, v_next, a


@njit(cache=True)
def _speed_accel_at(grid, v2, i):
    """Envelope speed sqrt(v2) [m/s] and its acceleration d(v^2/2)/ds [m/s^2] at sample i
    (the derivative as ``numpy.gradient`` takes it: second order inside, first at the ends)."""
    n = len(grid)
    if n < 2:
        return math.sqrt(v2[i]), 0.0
    if i == 0:
        slope = (v2[1] - v2[0]) / (grid[1] - grid[0])
    elif i == n - 1:
        slope = (v2[n - 1] - v2[n - 2]) / (grid[n - 1] - grid[n - 2])
    else:
        h1, h2 = grid[i] - grid[i - 1], grid[i + 1] - grid[i]
        slope = (-h2 / (h1 * (h1 + h2)) * v2[i - 1] + (h2 - h1) / (h1 * h2) * v2[i]
                 + h1 / (h2 * (h1 + h2)) * v2[i + 1])
    return math.sqrt(v2[i]), 0.5 * slope


@njit(cache=True)
def envelope_at(grid, v2, s):
    """(speed [m/s], acceleration [m/s^2]) of the envelope given as v^2 at ``grid``,
    interpolated linearly at ``s`` (held beyond the ends); see ``_speed_accel_at``."""
    n = len(grid)
    if s <= grid[0]:
        return _speed_accel_at(grid, v2, 0)
    if s >= grid[n - 1]:
        return _speed_accel_at(grid, v2, n - 1)
    j = np.searchsorted(grid, s, side="right") - 1
    w = (s - grid[j]) / (grid[j + 1] - grid[j])
    v0, a0 = _speed_accel_at(grid, v2, j)
    v1, a1 = _speed_accel_at(grid, v2, j + 1)
    return v0 + w * (v1 - v0), a0 + w * (a1 - a0)


@njit(cache=True)
def read_envelope(grid: np.ndarray, v2: np.ndarray, s: float,
                  s_preview: float) -> tuple[float, float]:
    """(v_env, a_env) of the envelope given as v^2 [m^2/s^2] at ``grid``: the lowest
    envelope speed between ``s`` and ``s_preview`` and the envelope's acceleration
    d(v^2/2)/ds there. Reading the minimum, not the value at the preview point, keeps a car
    in a tight curve from speeding up for the straight after it."""
    lo = np.searchsorted(grid, s)
    hi = np.searchsorted(grid, s_preview, side="right")
    v, a = envelope_at(grid, v2, s)
    v_p, a_p = envelope_at(grid, v2, s_preview)
    if hi <= lo:
        return (v_p, a_p) if v_p < v else (v, a)
    v_k, a_k = _speed_accel_at(grid, v2, lo + np.argmin(v2[lo:hi]))
    if v_k < v or (v_k == v and a_k < a):
        v, a = v_k, a_k
    if v_p < v or (v_p == v and a_p < a):
        v, a = v_p, a_p
    return v, a


@njit(cache=True)
def preview_time(limits: SpeedLimits) -> float:
    """t_p = (max_accel + max_decel) / (2 max_jerk): the time the jerk limit needs to turn
    acceleration into braking; envelopes are read v t_p ahead."""
    return (limits.max_accel + limits.max_decel) / (2.0 * limits.max_jerk)


def follow_envelope(
    s_grid: np.ndarray, envelope: np.ndarray, limits: SpeedLimits, dt: float,
    dwell_s: float = 0.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Jerk-limited motion from rest along ``envelope(s)`` (see ``advance``) to a stop at
    the end of the grid; returns t, s, v, a arrays ending ``dwell_s`` seconds after it."""
    v2 = envelope**2
    s, v, a = float(s_grid[0]), 0.0, 0.0
    end = float(s_grid[-1])
    preview = preview_time(limits)
    ss, vs, acc = [s], [v], [a]
    stopped_for = -1.0  # negative until the car rests at the end
    while stopped_for < dwell_s:
        if len(ss) > 10**7:
            raise RuntimeError("speed profile does not reach the end of the path")
        v_env, a_env = read_envelope(s_grid, v2, s, s + v * preview)
        s, v, a = advance(s, v, a, v_env, a_env, end - s, limits, dt, limits.max_decel,
                          end - s)
        s = min(s, end)
        if v == 0.0 and end - s < 0.05:
            stopped_for = max(stopped_for, 0.0) + dt
        ss.append(s)
        vs.append(v)
        acc.append(a)
    t = dt * np.arange(len(ss))
    return t, np.array(ss), np.array(vs), np.array(acc)
