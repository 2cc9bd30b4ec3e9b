"""A route's centre-line as a smooth arc-length path with per-position lane data.

Arc length comes from the shape itself (SUMO's lane ``length`` attribute can differ from
the drawn shape by 5-15 %). The points are smoothed with a Gaussian of ``smoothing`` m,
which rounds the small heading kinks where lanes and junction lanes meet, and the heading
and curvature are taken from the smoothed line.
"""

from __future__ import annotations

import bisect
import math
from typing import NamedTuple

import numpy as np
from scipy.ndimage import gaussian_filter1d

from sumo_lpv.planning.path import ArcPath

# where the line is sharper than the steering allows, it is smoothed more, in small steps
# (the window grows by SHARP_GROWTH a pass) so that it ends close to the limit rather than
# far below it: every extra metre of window cuts the corner further
SHARP_PASSES = 30
SHARP_GROWTH = 1.1


class StopLine(NamedTuple):
    """Where the path meets a traffic signal: arc length [m], signal ID and link index."""

    s: float
    signal: str
    link: int


class ReferencePath:
    """An ``ArcPath`` plus, per sample, the speed limit [m/s] and a label (edge ID, lane
    index), and the stop lines of the signals it passes.

    Where the smoothed line still bends more sharply than ``max_curvature`` [1/m] (the
    car's steering limit), it is smoothed more there, repeatedly, until it does not.
    """

    def __init__(self, points: np.ndarray, speed_limits: np.ndarray, edges: tuple[str, ...],
                 lanes: tuple[int, ...], signals: tuple[int, ...] | None = None,
                 lights: tuple[tuple[str, int], ...] = (), smoothing: float = 2.0,
                 max_curvature: float = float("inf"), spacing: float = 0.25) -> None:
        """``signals`` (per point) index ``lights`` (signal ID, link index) from each stop
        line on, -1 elsewhere."""
        pts = np.asarray(points, dtype=float)
        seg_all = np.hypot(*np.diff(pts, axis=0).T)
        s_all = np.concatenate(([0.0], np.cumsum(seg_all)))  # of every point given
        keep = np.concatenate(([True], seg_all > 1e-9))
        pts, limits = pts[keep], np.asarray(speed_limits, dtype=float)[keep]
        idx = np.flatnonzero(keep)
        s_raw = s_all[keep]
        n = max(2, math.ceil(s_raw[-1] / spacing) + 1)
        s = np.linspace(0.0, s_raw[-1], n)
        x = np.interp(s, s_raw, pts[:, 0])
        y = np.interp(s, s_raw, pts[:, 1])
        ds = s[1] - s[0]
        sigma = smoothing / ds
        # keep the ends where they are: blend the smoothing in over 2 sigma from each end
        ramp = np.clip(np.minimum(s, s[-1] - s) / (2 * smoothing), 0.0, 1.0)
        xs, ys, heading, curvature = _smooth(x, y, s, sigma, ramp)
        for _ in range(SHARP_PASSES):
            sharp = np.abs(curvature) > max_curvature
            if not sharp.any():
                break
            sigma *= SHARP_GROWTH
            weight = np.clip(gaussian_filter1d(sharp.astype(float), sigma) * 4.0, 0.0, 1.0)
            xw, yw, _, _ = _smooth(x, y, s, sigma, ramp)
            x, y = weight * xw + (1 - weight) * xs, weight * yw + (1 - weight) * ys
            xs, ys, heading, curvature = _smooth(x, y, s, smoothing / ds, ramp)
        # arc length of the smoothed line itself
        s_smooth = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(xs), np.diff(ys)))))
        self.path = ArcPath(s_smooth, xs, ys, heading, curvature)
        self.length = self.path.length  # m
        self._s = s_smooth.tolist()  # for the per-step label lookups
        nearest = np.clip(np.searchsorted(s_raw, s), 0, len(s_raw) - 1)
        self.speed_limits = limits[nearest]
        self._labels = [(edges[idx[i]], lanes[idx[i]]) for i in nearest]
        # a stop line is the last point before a run of points carrying a signal
        marks = (-1,) * len(s_all) if signals is None else signals
        self.stop_lines: list[StopLine] = []
        for j, mark in enumerate(marks):
            if mark >= 0 and (j == 0 or marks[j - 1] != mark):
                at = float(np.interp(s_all[max(j - 1, 0)], s, s_smooth))
                self.stop_lines.append(StopLine(at, *lights[mark]))
        self._stop_s = [line.s for line in self.stop_lines]

    def stop_line_after(self, s: float) -> StopLine | None:
        """The first stop line beyond arc length ``s``, if any."""
        i = bisect.bisect_right(self._stop_s, s)
        return self.stop_lines[i] if i < len(self.stop_lines) else None

    def sharpest(self) -> tuple[float, float]:
        """(arc length [m], |curvature| [1/m]) of the sharpest point of the path."""
        i = int(np.argmax(np.abs(self.path.curvature)))
        return float(self.path.s[i]), float(abs(self.path.curvature[i]))

    def stop_lines_within(self, s: float, distance: float) -> list[StopLine]:
        """The stop lines beyond arc length ``s`` and no more than ``distance`` m after it,
        nearest first."""
        lo = bisect.bisect_right(self._stop_s, s)
        hi = bisect.bisect_right(self._stop_s, s + distance)
        return self.stop_lines[lo:hi]

    def label(self, s: float) -> tuple[str, int]:
        """(edge ID, lane index) at arc length ``s``."""
        return self._labels[min(bisect.bisect_left(self._s, s), len(self._s) - 1)]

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
