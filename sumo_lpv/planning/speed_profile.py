"""Speed profiles along a path: limits, curvature, acceleration and jerk."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sumo_lpv.planning.path import Path


@dataclass(frozen=True)
class SpeedLimits:
    """Limits of the reference (SI units)."""

    max_speed: float = 8.33  # m/s
    max_lateral_accel: float = 1.5  # m/s^2, on curves: v <= sqrt(a_lat / |kappa|)
    max_accel: float = 1.0  # m/s^2
    max_decel: float = 1.5  # m/s^2, the envelope is planned with 80 % of it
    max_jerk: float = 1.5  # m/s^3
    speed_gain: float = 1.5  # 1/s, how fast the profile closes on the envelope


def speed_limit(path: Path, limits: SpeedLimits) -> np.ndarray:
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


def limit_backward(s: np.ndarray, v2: np.ndarray, decel: float) -> np.ndarray:
    """v^2 lowered so that every point can slow down with ``decel`` for all that follows:
    v2_i = min over j >= i of (v2_j + 2 decel (s_j - s_i)), a reversed running minimum."""
    shifted = v2 + 2.0 * decel * s
    return np.minimum.accumulate(shifted[::-1])[::-1] - 2.0 * decel * s


def limit_forward(s: np.ndarray, v2: np.ndarray, accel: float) -> np.ndarray:
    """v^2 lowered so that no point needs more than ``accel`` to reach from the one before."""
    shifted = v2 - 2.0 * accel * s
    return np.minimum.accumulate(shifted) + 2.0 * accel * s


STOP_ENGAGE = 0.25
"""Share of the braking limit at which a reference starts gliding to a stop point."""


def advance(s: float, v: float, a: float, v_env: float, a_env: float, rest: float,
            limits: SpeedLimits, dt: float, max_decel: float | None = None,
            ) -> tuple[float, float, float]:
    """One jerk-limited step of a reference that tracks an envelope; returns (s, v, a).

    a_des = a_env + speed_gain (v_env - v), with a_env (the envelope's own acceleration,
    read ahead by the caller) scaled by v / v_env when braking, since a car below the
    envelope needs to brake less. When ``rest`` (m to a point where the car must stand) is
    finite and the constant deceleration that stops exactly there, v^2 / (2 rest), exceeds
    ``STOP_ENGAGE`` of the braking limit, that deceleration is used instead (or less
    acceleration, never more), so the car glides to rest at the point instead of speeding
    towards it and braking late. ``max_decel`` overrides ``limits.max_decel`` (emergency braking).
    """
    decel = limits.max_decel if max_decel is None else max_decel
    if a_env < 0.0 and v_env > 1e-3:
        a_env *= min(v / v_env, 1.0)
    a_des = a_env + limits.speed_gain * (v_env - v)
    if rest > 1e-6 and v * v / (2.0 * rest) >= STOP_ENGAGE * limits.max_decel:
        a_des = min(a_des, -v * v / (2.0 * rest))
    a_des = min(max(a_des, -decel), limits.max_accel)
    step = limits.max_jerk * dt
    a += min(max(a_des - a, -step), step)
    v_next = v + a * dt
    if v_next <= 0.0 or (rest < 0.01 and v_next < 0.05):  # rest rather than reverse
        v_next, a = 0.0, 0.0
    s_next = s + 0.5 * (v + v_next) * dt
    if s_next >= s + rest:  # reached the point where it must stand
        return s + max(rest, 0.0), 0.0, 0.0
    return s_next, v_next, a


def read_envelope(grid: np.ndarray, envelope: np.ndarray, accel: np.ndarray, s: float,
                  s_preview: float) -> tuple[float, float]:
    """(v_env, a_env): the lowest envelope speed between ``s`` and ``s_preview`` and the
    envelope's acceleration there. Reading the minimum, not the value at the preview
    point, keeps a car in a tight curve from speeding up for the straight after it."""
    lo = int(np.searchsorted(grid, s))
    hi = int(np.searchsorted(grid, s_preview, side="right"))
    v_here = float(np.interp(s, grid, envelope))
    a_here = float(np.interp(s, grid, accel))
    if hi <= lo:
        v_p = float(np.interp(s_preview, grid, envelope))
        return (v_p, float(np.interp(s_preview, grid, accel))) if v_p < v_here \
            else (v_here, a_here)
    k = lo + int(np.argmin(envelope[lo:hi]))
    v_p = float(np.interp(s_preview, grid, envelope))
    best = min((v_here, a_here), (float(envelope[k]), float(accel[k])),
               (v_p, float(np.interp(s_preview, grid, accel))))
    return best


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
    accel = 0.5 * np.gradient(envelope**2, s_grid)
    s, v, a = float(s_grid[0]), 0.0, 0.0
    end = float(s_grid[-1])
    preview = preview_time(limits)
    ss, vs, acc = [s], [v], [a]
    stopped_for = -1.0  # negative until the car rests at the end
    while stopped_for < dwell_s:
        if len(ss) > 10**7:
            raise RuntimeError("speed profile does not reach the end of the path")
        v_env, a_env = read_envelope(s_grid, envelope, accel, s, s + v * preview)
        s, v, a = advance(s, v, a, v_env, a_env, end - s, limits, dt)
        s = min(s, end)
        if v == 0.0 and end - s < 0.05:
            stopped_for = max(stopped_for, 0.0) + dt
        ss.append(s)
        vs.append(v)
        acc.append(a)
    t = dt * np.arange(len(ss))
    return t, np.array(ss), np.array(vs), np.array(acc)
