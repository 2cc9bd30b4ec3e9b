"""Arc-length parameterised planar paths (world frame, metres, radians)."""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CurvatureSegment:
    """A piece of path whose curvature goes linearly from ``start`` to ``end`` [1/m].

    Constant curvature is a straight line or an arc; a linear change is a clothoid.
    """

    length: float  # m
    start: float = 0.0
    end: float | None = None

    @property
    def end_curvature(self) -> float:
        return self.start if self.end is None else self.end


def turn(angle: float, radius: float, transition: float) -> list[CurvatureSegment]:
    """Turn by ``angle`` rad (positive left) on ``radius`` m, clothoids of ``transition`` m."""
    kappa = math.copysign(1.0 / radius, angle)
    arc = abs(angle) * radius - transition
    if arc < 0:
        raise ValueError("transition too long for this turn")
    return [
        CurvatureSegment(transition, 0.0, kappa),
        CurvatureSegment(arc, kappa),
        CurvatureSegment(transition, kappa, 0.0),
    ]


class Path:
    """Samples s (arc length), x, y, heading and curvature along a curve; ``at(s)`` interpolates."""

    def __init__(self, s, x, y, heading, curvature) -> None:
        self.s = np.asarray(s, dtype=float)
        self.x = np.asarray(x, dtype=float)
        self.y = np.asarray(y, dtype=float)
        self.heading = np.asarray(heading, dtype=float)
        self.curvature = np.asarray(curvature, dtype=float)
        if not np.all(np.diff(self.s) > 0):
            raise ValueError("path arc length must increase strictly")
        self.curvature_rate = np.gradient(self.curvature, self.s)  # dkappa/ds, 1/m^2
        # plain lists for the per-step lookups (numpy scalars are slow one at a time)
        self._rows = list(zip(self.x.tolist(), self.y.tolist(), self.heading.tolist(),
                              self.curvature.tolist(), self.curvature_rate.tolist(),
                              strict=True))
        self._s = self.s.tolist()

    @property
    def length(self) -> float:
        return float(self.s[-1] - self.s[0])

    @classmethod
    def from_segments(
        cls,
        segments: list[CurvatureSegment],
        x0: float = 0.0,
        y0: float = 0.0,
        heading0: float = 0.0,
        ds: float = 0.05,
    ) -> Path:
        """Integrate the curvature profile (exact heading, midpoint positions)."""
        s_parts, k_parts, offset = [np.zeros(1)], [np.array([segments[0].start])], 0.0
        for seg in segments:
            n = max(1, math.ceil(seg.length / ds))
            local = np.linspace(0.0, seg.length, n + 1)[1:]
            s_parts.append(offset + local)
            k_parts.append(seg.start + (seg.end_curvature - seg.start) * local / seg.length)
            offset += seg.length
        s = np.concatenate(s_parts)
        kappa = np.concatenate(k_parts)
        dsv = np.diff(s)
        heading = heading0 + np.concatenate(([0.0], np.cumsum(0.5 * (kappa[1:] + kappa[:-1])
                                                              * dsv)))
        mid = 0.5 * (heading[1:] + heading[:-1])
        x = x0 + np.concatenate(([0.0], np.cumsum(np.cos(mid) * dsv)))
        y = y0 + np.concatenate(([0.0], np.cumsum(np.sin(mid) * dsv)))
        return cls(s, x, y, heading, kappa)

    def at(self, s: float) -> tuple[float, float, float, float, float]:
        """(x, y, heading, curvature, dcurvature/ds) at arc length ``s`` (clamped)."""
        grid = self._s
        s = min(max(s, grid[0]), grid[-1])
        i = min(max(bisect.bisect_right(grid, s) - 1, 0), len(grid) - 2)
        w = (s - grid[i]) / (grid[i + 1] - grid[i])
        a, b = self._rows[i], self._rows[i + 1]
        return tuple(p + w * (q - p) for p, q in zip(a, b, strict=True))

    def project(self, x: float, y: float, s_hint: float, window: float = 30.0) -> float:
        """Arc length of the point of the path nearest to (x, y), searched near ``s_hint``."""
        lo = int(np.clip(np.searchsorted(self.s, s_hint - window), 0, len(self.s) - 1))
        hi = int(np.clip(np.searchsorted(self.s, s_hint + window), 0, len(self.s) - 1)) + 1
        d2 = (self.x[lo:hi] - x) ** 2 + (self.y[lo:hi] - y) ** 2
        i = lo + int(np.argmin(d2))
        j = min(max(i, 1), len(self.s) - 2)
        # refine on the segment before or after the nearest sample
        best_s, best_d = self.s[i], d2[i - lo]
        for a in (j - 1, j):
            ax, ay = self.x[a], self.y[a]
            bx, by = self.x[a + 1], self.y[a + 1]
            vx, vy = bx - ax, by - ay
            t = min(max(((x - ax) * vx + (y - ay) * vy) / (vx * vx + vy * vy), 0.0), 1.0)
            d = (ax + t * vx - x) ** 2 + (ay + t * vy - y) ** 2
            if d < best_d:
                best_s, best_d = self.s[a] + t * (self.s[a + 1] - self.s[a]), d
        return float(best_s)
