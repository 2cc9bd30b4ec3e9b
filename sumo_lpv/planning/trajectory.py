"""A time-parameterised reference along a path: ``reference(t)`` for the controllers.

The path is the desired CoG path; the reference yaw and yaw rate account for the car's
steady-state sideslip (``sumo_lpv.planning.slip``).
"""

from __future__ import annotations

import numpy as np

from sumo_lpv.planning.path import ArcPath
from sumo_lpv.planning.reference import ReferencePoint, reference_at
from sumo_lpv.planning.slip import SteadySlip
from sumo_lpv.planning.speed_profile import (
    SpeedLimits,
    follow_envelope,
    speed_envelope,
    speed_limit,
)


class Trajectory:
    """s(t), v(t), a(t) sampled every ``dt`` s along ``path``; references are CoG poses."""

    def __init__(self, path: ArcPath, t: np.ndarray, s: np.ndarray, v: np.ndarray,
                 a: np.ndarray, slip: SteadySlip | None = None) -> None:
        self.path = path
        self.slip = slip
        self.t = np.asarray(t, dtype=float)
        self.s = np.asarray(s, dtype=float)
        self.v = np.asarray(v, dtype=float)
        self.a = np.asarray(a, dtype=float)
        self.dt = float(self.t[1] - self.t[0])

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    @classmethod
    def plan(cls, path: ArcPath, limits: SpeedLimits, slip: SteadySlip | None = None,
             dt: float = 0.01, dwell_s: float = 3.0, iterations: int = 10) -> Trajectory:
        """Start and end at rest; ``dwell_s`` seconds standing still at the end.

        The envelope is planned with 80 % of the braking limit so that the jerk-limited
        profile that follows it has room to round off its corners. Where the profile still
        overshoots the speed or curvature limit, the cap is lowered there and the profile
        is planned again.
        """
        limit = speed_limit(path, limits)
        cap = limit.copy()
        for _ in range(iterations):
            envelope = speed_envelope(path.s, cap, limits.max_accel, 0.8 * limits.max_decel)
            t, s, v, a = follow_envelope(path.s, envelope, limits, dt, dwell_s=dwell_s)
            allowed = np.interp(s, path.s, limit)
            over = np.flatnonzero(v > allowed * 1.001)
            if over.size == 0:
                break
            for k in over:
                i = int(np.searchsorted(path.s, s[k]))
                cap[max(i - 1, 0):i + 1] *= allowed[k] / v[k]
        return cls(path, t, s, v, a, slip)

    def reference(self, time_s: float) -> ReferencePoint:
        """Reference at ``time_s`` (held at the last sample after the end)."""
        k = min(max(time_s / self.dt, 0.0), len(self.t) - 1.000001)
        i = int(k)
        w = k - i
        s = float(self.s[i] + w * (self.s[i + 1] - self.s[i]))
        v = float(self.v[i] + w * (self.v[i + 1] - self.v[i]))
        a = float(self.a[i] + w * (self.a[i + 1] - self.a[i]))
        return reference_at(self.path, s, v, a, self.slip)

