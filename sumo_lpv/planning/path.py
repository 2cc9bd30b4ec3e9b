"""Arc-length parameterised planar paths (world frame, metres, radians)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numba import njit

from sumo_lpv.jit import bind
from sumo_lpv.planning.slip import RELAXATION_LENGTH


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


class ArcPath:
    """Samples s (arc length), x, y, heading and curvature along a curve; ``at(s)`` interpolates.

    ``slip_curvature`` is the curvature lagged over RELAXATION_LENGTH m of path, the one the
    car's sideslip builds up to (``sumo_lpv.planning.slip``).
    """

    def __init__(self, s, x, y, heading, curvature) -> None:
        self.s = np.asarray(s, dtype=float)
        self.x = np.asarray(x, dtype=float)
        self.y = np.asarray(y, dtype=float)
        self.heading = np.asarray(heading, dtype=float)
        self.curvature = np.asarray(curvature, dtype=float)
        if not np.all(np.diff(self.s) > 0):
            raise ValueError("path arc length must increase strictly")
        self.slip_curvature = relaxed(self.s, self.curvature, RELAXATION_LENGTH)  # 1/m
        self.table = np.column_stack((self.x, self.y, self.heading, self.curvature,
                                      self.slip_curvature))
        self._project: Callable[..., float] | None = None  # bound on first use (``jit``)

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
    ) -> ArcPath:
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
        """(x, y, heading, curvature, slip curvature) at arc length ``s`` (clamped)."""
        return path_point(self.s, self.table, s)

    def project(self, x: float, y: float, s_hint: float, window: float = 30.0) -> float:
        """Arc length of the point of the path nearest to (x, y), searched near ``s_hint``."""
        if self._project is None:
            self._project = bind(project_point, self.s, self.x, self.y,
                                 per_call=(0.0, 0.0, 0.0, 0.0))
        return self._project(x, y, s_hint, window)


def relaxed(s: np.ndarray, u: np.ndarray, length: float) -> np.ndarray:
    """``u`` (sampled at arc lengths ``s`` [m]) through the first-order lag
    dx/ds = (u - x) / ``length``, exact for ``u`` linear between samples; x(s0) = u(s0)."""
    x = np.empty_like(u)
    x[0] = u[0]
    decay = np.exp(-np.diff(s) / length)
    slope = np.diff(u) / np.diff(s)
    for i in range(1, len(u)):
        e = decay[i - 1]
        x[i] = u[i] + e * (x[i - 1] - u[i - 1]) - length * slope[i - 1] * (1.0 - e)
    return x


@njit(cache=True, inline="always")
def path_point(grid, table, s):
    """Row of ``table`` (x, y, heading, curvature, slip curvature per sample of ``grid``)
    interpolated linearly at arc length ``s`` (clamped to the path)."""
    s = min(max(s, grid[0]), grid[-1])
    i = min(max(np.searchsorted(grid, s, side="right") - 1, 0), len(grid) - 2)
    w = (s - grid[i]) / (grid[i + 1] - grid[i])
    p, q = table[i], table[i + 1]
    return (p[0] + w * (q[0] - p[0]), p[1] + w * (q[1] - p[1]), p[2] + w * (q[2] - p[2]),
            p[3] + w * (q[3] - p[3]), p[4] + w * (q[4] - p[4]))


@njit(cache=True)
def project_point(grid, px, py, x, y, s_hint, window):
    """Arc length of the point of the polyline (px, py) at ``grid`` nearest to (x, y),
    searched within ``window`` m of ``s_hint``."""
    n = len(grid)
    lo = min(max(np.searchsorted(grid, s_hint - window), 0), n - 1)
    hi = min(max(np.searchsorted(grid, s_hint + window), 0), n - 1) + 1
    i, best_d = lo, np.inf
    for k in range(lo, hi):
        d = (px[k] - x) ** 2 + (py[k] - y) ** 2
        if d < best_d:
            i, best_d = k, d
    best_s = grid[i]
    j = min(max(i, 1), n - 2)
    # refine on the segment before or after the nearest sample
    for a in (j - 1, j):
        vx, vy = px[a + 1] - px[a], py[a + 1] - py[a]
        t = min(max(((x - px[a]) * vx + (y - py[a]) * vy) / (vx * vx + vy * vy), 0.0), 1.0)
        d = (px[a] + t * vx - x) ** 2 + (py[a] + t * vy - y) ** 2
        if d < best_d:
            best_s, best_d = grid[a] + t * (grid[a + 1] - grid[a]), d
    return best_s


@njit(cache=True)
def nearest_on_polyline(px, py, lx, ly):
    """(along, distance): for each point (``px[i]``, ``py[i]``) [m], the arc length [m] of
    the nearest point of the polyline through (``lx``, ``ly``) along it, and its distance
    [m] from it; the first of equally near segments, as shapely's ``line_locate_point`` and
    ``distance`` (GEOS), which cost 7 to 20 times as much per call on the short arrays of
    a junction (``sumo.junctions``: a sixth of a fleet's loop)."""
    m = len(lx)
    run = np.zeros(m)  # m along the polyline at each vertex
    for k in range(m - 1):
        run[k + 1] = run[k] + math.hypot(lx[k + 1] - lx[k], ly[k + 1] - ly[k])
    along, distance = np.empty(len(px)), np.empty(len(px))
    for i in range(len(px)):
        best, at = np.inf, 0.0
        for k in range(m - 1):
            dx, dy = lx[k + 1] - lx[k], ly[k + 1] - ly[k]
            length2 = dx * dx + dy * dy
            t = 0.0
            if length2 > 0.0:
                t = min(max(((px[i] - lx[k]) * dx + (py[i] - ly[k]) * dy) / length2, 0.0), 1.0)
            qx, qy = lx[k] + t * dx - px[i], ly[k] + t * dy - py[i]
            d2 = qx * qx + qy * qy
            if d2 < best:
                best, at = d2, run[k] + t * (run[k + 1] - run[k])
        along[i], distance[i] = at, math.sqrt(best)
    return along, distance
