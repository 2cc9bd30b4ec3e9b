"""Arc-length parameterised planar paths (world frame, metres, radians)."""

from __future__ import annotations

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
        s = min(max(s, self.s[0]), self.s[-1])
        i = int(np.searchsorted(self.s, s, side="right")) - 1
        i = min(max(i, 0), len(self.s) - 2)
        w = (s - self.s[i]) / (self.s[i + 1] - self.s[i])
        return (
            float(self.x[i] + w * (self.x[i + 1] - self.x[i])),
            float(self.y[i] + w * (self.y[i + 1] - self.y[i])),
            float(self.heading[i] + w * (self.heading[i + 1] - self.heading[i])),
            float(self.curvature[i] + w * (self.curvature[i + 1] - self.curvature[i])),
            float(self.curvature_rate[i] + w * (self.curvature_rate[i + 1]
                                                - self.curvature_rate[i])),
        )
