"""A route's centre-line as a smooth arc-length path with per-position lane data.

Arc length comes from the shape itself (SUMO's lane ``length`` attribute can differ from
the drawn shape by 5-15 %). The points are smoothed with a Gaussian of ``smoothing`` m,
which rounds the small heading kinks where lanes and junction lanes meet, and the heading
and curvature are taken from the smoothed line.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.ndimage import gaussian_filter1d

from sumo_lpv.planning.path import Path


class ReferencePath:
    """Path plus, per sample, the speed limit [m/s], a label (edge ID, lane index) and the
    junction it crosses ("" outside junctions).

    Where the smoothed line still bends more sharply than ``max_curvature`` [1/m] (the
    car's steering limit), it is smoothed more there, repeatedly, until it does not.
    """

    def __init__(self, points: np.ndarray, speed_limits: np.ndarray, edges: tuple[str, ...],
                 lanes: tuple[int, ...], junctions: tuple[str, ...] | None = None,
                 smoothing: float = 2.0, max_curvature: float = float("inf"),
                 spacing: float = 0.25) -> None:
        pts = np.asarray(points, dtype=float)
        seg = np.hypot(*np.diff(pts, axis=0).T)
        keep = np.concatenate(([True], seg > 1e-9))
        pts, limits = pts[keep], np.asarray(speed_limits, dtype=float)[keep]
        idx = np.flatnonzero(keep)
        s_raw = np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))))
        n = max(2, math.ceil(s_raw[-1] / spacing) + 1)
        s = np.linspace(0.0, s_raw[-1], n)
        x = np.interp(s, s_raw, pts[:, 0])
        y = np.interp(s, s_raw, pts[:, 1])
        ds = s[1] - s[0]
        sigma = smoothing / ds
        # keep the ends where they are: blend the smoothing in over 2 sigma from each end
        ramp = np.clip(np.minimum(s, s[-1] - s) / (2 * smoothing), 0.0, 1.0)
        xs, ys, heading, curvature = _smooth(x, y, s, sigma, ramp)
        for _ in range(8):
            sharp = np.abs(curvature) > max_curvature
            if not sharp.any():
                break
            sigma *= 1.5
            weight = np.clip(gaussian_filter1d(sharp.astype(float), sigma) * 4.0, 0.0, 1.0)
            xw, yw, _, _ = _smooth(x, y, s, sigma, ramp)
            x, y = weight * xw + (1 - weight) * xs, weight * yw + (1 - weight) * ys
            xs, ys, heading, curvature = _smooth(x, y, s, smoothing / ds, ramp)
        # arc length of the smoothed line itself
        s_smooth = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(xs), np.diff(ys)))))
        self.path = Path(s_smooth, xs, ys, heading, curvature)
        nearest = np.clip(np.searchsorted(s_raw, s), 0, len(s_raw) - 1)
        self.speed_limits = limits[nearest]
        self._edges = [edges[idx[i]] for i in nearest]
        self._lanes = [lanes[idx[i]] for i in nearest]
        marks = junctions or ("",) * len(edges)
        self._junctions = [marks[idx[i]] for i in nearest]
        self._junction_entries = []
        previous = ""
        for k, i in enumerate(nearest):
            junction = marks[idx[i]]
            if junction and junction != previous:
                self._junction_entries.append((float(s_smooth[k]), junction))
            previous = junction

    def junction_at(self, s: float) -> str:
        """The junction the path crosses at ``s``, "" outside junctions."""
        return self._junctions[self._index(s)]

    def junction_entry(self, junction: str, after: float) -> float | None:
        """Arc length where the path enters ``junction`` (its stop line) after ``after``."""
        for s, name in self._junction_entries:
            if s > after and name == junction:
                return s
        return None

    @property
    def length(self) -> float:
        return self.path.length

    def _index(self, s: float) -> int:
        return int(np.clip(np.searchsorted(self.path.s, s), 0, len(self.path.s) - 1))

    def label(self, s: float) -> tuple[str, int]:
        """(edge ID, lane index) at arc length ``s``."""
        i = self._index(s)
        return self._edges[i], self._lanes[i]

    def project(self, x: float, y: float, s_hint: float, window: float = 30.0) -> float:
        """Arc length of the path point nearest to (x, y), searched near ``s_hint``."""
        return self.path.project(x, y, s_hint, window)

def _smooth(x, y, s, sigma, ramp):
    xs = ramp * gaussian_filter1d(x, sigma, mode="nearest") + (1 - ramp) * x
    ys = ramp * gaussian_filter1d(y, sigma, mode="nearest") + (1 - ramp) * y
    dx, dy = np.gradient(xs, s), np.gradient(ys, s)
    heading = np.unwrap(np.arctan2(dy, dx))
    curvature = gaussian_filter1d(np.gradient(heading, s), sigma / 2, mode="nearest")
    return xs, ys, heading, curvature
