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
    ds = np.diff(s)
    for i in range(len(v2) - 2, -1, -1):
        v2[i] = min(v2[i], v2[i + 1] + 2.0 * decel * ds[i])
    for i in range(1, len(v2)):
        v2[i] = min(v2[i], v2[i - 1] + 2.0 * accel * ds[i - 1])
    return np.sqrt(v2)


def follow_envelope(
    s_grid: np.ndarray, envelope: np.ndarray, limits: SpeedLimits, dt: float,
    dwell_s: float = 0.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Jerk-limited motion from rest that tracks ``envelope(s)``; returns t, s, v, a arrays.

    a_des = a_env(s_p) + speed_gain (v_env(s_p) - v), clipped to the accel limits and
    reached with at most ``max_jerk``; a_env = d(v_env^2)/ds / 2 is scaled by v / v_env when
    braking, since a car below the envelope needs to brake less. The envelope is read at the
    preview point s_p = s + v t_p, t_p = (max_accel + max_decel) / (2 max_jerk), the time
    the jerk limit needs to turn acceleration into braking. Near the end, once the constant
    deceleration that stops exactly there, v^2 / (2 d_rest), exceeds half of ``max_decel``,
    it takes over, so the car comes to rest at the end of the grid. The arrays end
    ``dwell_s`` seconds after that.
    """
    dv2 = np.gradient(envelope**2, s_grid)
    s, v, a = float(s_grid[0]), 0.0, 0.0
    end = float(s_grid[-1])
    djerk = limits.max_jerk * dt
    preview = (limits.max_accel + limits.max_decel) / (2.0 * limits.max_jerk)
    ss, vs, acc = [], [], []
    stopped_for = -1.0  # negative until the car rests at the end
    while stopped_for < dwell_s:
        ss.append(s)
        vs.append(v)
        acc.append(a)
        if len(ss) > 10**7:
            raise RuntimeError("speed profile does not reach the end of the path")
        s_p = s + v * preview
        v_env = float(np.interp(s_p, s_grid, envelope))
        a_env = 0.5 * float(np.interp(s_p, s_grid, dv2))
        if a_env < 0.0 and v_env > 1e-3:
            a_env *= min(v / v_env, 1.0)
        a_des = a_env + limits.speed_gain * (v_env - v)
        rest = end - s
        if rest > 1e-6 and v * v / (2.0 * rest) >= 0.5 * limits.max_decel:
            a_des = -v * v / (2.0 * rest)
        a_des = min(max(a_des, -limits.max_decel), limits.max_accel)
        a += min(max(a_des - a, -djerk), djerk)
        v_next = v + a * dt
        if v_next <= 0.0 or (rest < 0.01 and v_next < 0.05):  # rest rather than reverse
            v_next, a = 0.0, 0.0
        s = min(s + 0.5 * (v + v_next) * dt, end)
        v = v_next
        if v == 0.0 and end - s < 0.05:
            stopped_for = max(stopped_for, 0.0) + dt
    ss.append(s)
    vs.append(v)
    acc.append(a)
    t = dt * np.arange(len(ss))
    return t, np.array(ss), np.array(vs), np.array(acc)
