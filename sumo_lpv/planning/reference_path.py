"""A route's centre-line as a smooth arc-length path with per-position lane data.

Arc length comes from the shape itself (SUMO's lane ``length`` attribute can differ from
the drawn shape by 5-15 %). The points are smoothed with a Gaussian of ``smoothing`` m,
which rounds the small heading kinks where lanes and junction lanes meet, and the heading
and curvature are taken from the smoothed line.
"""

from __future__ import annotations

import bisect
import itertools
import math
from collections.abc import Callable
from functools import cache
from typing import NamedTuple

import clarabel
import numpy as np
from scipy.ndimage import gaussian_filter1d

from sumo_lpv.planning.path import ArcPath
from sumo_lpv.vehicle.params import BodyGeometry

# where the line is sharper than the steering allows, it is smoothed more, in small steps
# (the window grows by SHARP_GROWTH a pass) so that it ends close to the limit rather than
# far below it: every extra metre of window cuts the corner further
SHARP_PASSES = 30
SHARP_GROWTH = 1.1

# where smoothing alone cuts a corner by more than CORNER_CUT m, the corner is rounded by
# the least sideways offset instead (``_round_corners``), to CORNER_SHARE of the limit
# (the smoothing after it rounds the rest), within CORNER_WINDOW m of the cut,
# relinearised up to CORNER_ITERATIONS times until the curvature is within
# CORNER_ACCURACY of the target. Only there: a path at its curvature limit is harder to
# track than a smoothed one (measured on barcelona_grid: rounding every corner raised
# the lateral RMSE from 0.009 to 0.012 m). CORNER_CUT is the rounding's own bound
# (CORNER_MAX_OFFSET): a cut of 2.35 m left to the smoothing put the front bumper 2.02 m
# from its lane (netgenerate --rand seed 2, two lanes, route of seed 4)
CORNER_CUT = 2.0  # m
CORNER_SHARE = 0.9
CORNER_WINDOW = 25.0  # m
CORNER_ITERATIONS = 3
CORNER_ACCURACY = 1.05
# the corner's offset keeps the CoG within the road of the ego's own direction (``room``,
# from the SUMO boundary: the lanes it runs on, the turn's lanes and the junction; the
# other lanes of its direction only where the corner cannot be rounded without them;
# never the oncoming lane) and within CORNER_MAX_OFFSET of the lane's centre where the road is wider
# (the bumper within 2 m of the lane SUMO reports). Inside that road by ROAD_MARGIN, half
# the car's width (all of the car on it), as far as the corner allows: each metre the
# corner needs beyond it costs ROAD_PENALTY metres of offset, down to ROAD_MIN_MARGIN.
# Tight corners on roads with one lane each way need that (a 119 deg turn of about 3 m
# radius in netgenerate's spider networks is not drivable with 0.8 m, but is with
# 0.4 m): there the body crosses the centre line by up to 0.6 m, which leaves 0.2 m to an
# oncoming car as wide centred in its 3.2 m lane, and the front bumper, where SUMO places
# the car, stays 0.2 m inside its own lane (on the kerb side the body may overhang the
# road's edge as much)
CORNER_MAX_OFFSET = 2.0  # m
# m of it left to the smoothing after the rounding where the corner fits without, which
# moves the line a little further out (at the 135 deg test corner, held near its lane's
# centre where it may stand: 2.05 m from the road rounded to the full 2 m, 1.97 m so)
SMOOTHING_ALLOWANCE = 0.1
ROAD_MARGIN = BodyGeometry().width / 2  # m
ROAD_MIN_MARGIN = 0.2  # m
ROAD_PENALTY = 10.0
CORNER_SMOOTHNESS = 400.0  # m^3 per (1/m^2)^2 m: weight of the curvature rate against offset
# where the car may stand at a junction's entry (for a light, a foe or a queue: the CoG
# within STAND_LENGTH m before the junction, the body up to its line), a rounded corner
# keeps the line within STAND_OFFSET m of its lane's centre (a 1.6 m car within 2.6 m) as
# far as the corner allows: each metre beyond it costs STAND_PENALTY metres of offset (the
# turn then swings out inside the junction and after it instead). SUMO has every car on
# one lane, and one standing across two is seen by the cars of one only (barcelona_grid,
# density 120, fleet share 0.1, seed 5, R5w6 at 273.6 s: stopped for the light while
# swinging out 1.6 m towards lane 1 for the 135 deg right turn behind it, the ego was
# rear-ended by a car on lane 0, onto which SUMO had just mapped it). Measured on
# bench_corner_room's 240 routes: 27 with the standing body over 0.3 m beyond its lane
# against 57 (most of those left: two-lane moves on the Diagonal's 16 m chamfers,
# ``lane_change``'s known weakness), for 15 against 9 with the moving body over 0.3 m into
# a lane beside (0.31-0.42 m where it came)
STAND_LENGTH = 7.0  # m
STAND_OFFSET = 0.5  # m
STAND_PENALTY = 10.0  # m of offset per m beyond STAND_OFFSET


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
                 max_curvature: float = float("inf"), spacing: float = 0.25,
                 room: Callable[[bool], np.ndarray] | None = None,
                 in_junction: np.ndarray | None = None) -> None:
        """``signals`` (per point) index ``lights`` (signal ID, link index) from each stop
        line on, -1 elsewhere. ``room(beside)`` gives (per point, left and right, m) how far
        the road of the ego's direction reaches beside the point (within the lanes the line
        runs on; with ``beside`` also over the other lanes of its direction), the width a
        sharp corner is rounded in (``_round_corners``); called only when a corner needs
        it; None: no room, corners are only smoothed. ``in_junction`` (per point): it lies
        in a junction, where the stretches before are kept in lane (STAND_LENGTH)."""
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
        xs, ys, s_smooth, heading, curvature = _fit(x, y, s, smoothing, max_curvature)
        cut = np.hypot(xs - x, ys - y)
        if cut.max() > CORNER_CUT and room is not None:  # round them within the road

            @cache
            def road(beside: bool) -> np.ndarray:
                width = np.asarray(room(beside), dtype=float)[keep]
                return np.column_stack([np.interp(s, s_raw, side) for side in width.T])

            stand = np.zeros(n, dtype=bool) if in_junction is None else _before_junctions(
                s, np.interp(s, s_raw, np.asarray(in_junction, dtype=float)[keep]) > 0.5)
            x, y = _round_corners(x, y, s, cut > CORNER_CUT, CORNER_SHARE * max_curvature,
                                  road, stand)
            xs, ys, s_smooth, heading, curvature = _fit(x, y, s, smoothing, max_curvature)
        nearest = np.clip(np.searchsorted(s_raw, s), 0, len(s_raw) - 1)
        # a stop line is the last point before a run of points carrying a signal
        marks = (-1,) * len(s_all) if signals is None else signals
        stop_lines: list[StopLine] = []
        for j, mark in enumerate(marks):
            if mark >= 0 and (j == 0 or marks[j - 1] != mark):
                at = float(np.interp(s_all[max(j - 1, 0)], s, s_smooth))
                stop_lines.append(StopLine(at, *lights[mark]))
        self._hold(ArcPath(s_smooth, xs, ys, heading, curvature), limits[nearest],
                   [(edges[idx[i]], lanes[idx[i]]) for i in nearest], stop_lines)

    def _hold(self, path: ArcPath, speed_limits: np.ndarray, labels: list[tuple[str, int]],
              stop_lines: list[StopLine]) -> None:
        self.path = path
        self.length = path.length  # m
        self._s = path.s.tolist()  # for the per-step label lookups
        self.speed_limits = speed_limits
        self._labels = labels
        self.stop_lines = stop_lines
        self._stop_s = [line.s for line in stop_lines]

    def joined(self, s: float, tail: ReferencePath) -> ReferencePath:
        """This path up to arc length ``s`` [m], then ``tail`` (which starts where this
        path is at ``s``): the same arc lengths, labels and stop lines up to ``s``."""
        p, q = self.path, tail.path
        i = int(np.searchsorted(p.s, s, side="left"))  # samples kept: p.s < s
        turns = round((p.at(s)[2] - q.heading[0]) / (2 * math.pi))  # unwrap the heading
        joined = ArcPath(np.concatenate((p.s[:i], s + q.s)), np.concatenate((p.x[:i], q.x)),
                         np.concatenate((p.y[:i], q.y)),
                         np.concatenate((p.heading[:i], q.heading + 2 * math.pi * turns)),
                         np.concatenate((p.curvature[:i], q.curvature)))
        lines = [line for line in self.stop_lines if line.s < s] + [
            line._replace(s=line.s + s) for line in tail.stop_lines]
        out = object.__new__(ReferencePath)
        out._hold(joined, np.concatenate((self.speed_limits[:i], tail.speed_limits)),
                  self._labels[:i] + tail._labels, lines)
        return out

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

    def labels_at(self, s: np.ndarray) -> list[tuple[str, int]]:
        """``label`` at each of the arc lengths ``s`` [m] (one array lookup)."""
        at = np.minimum(np.searchsorted(self.path.s, s, side="left"), len(self._s) - 1)
        return [self._labels[i] for i in at.tolist()]

    def project(self, x: float, y: float, s_hint: float, window: float = 30.0) -> float:
        """Arc length of the path point nearest to (x, y), searched near ``s_hint``."""
        return self.path.project(x, y, s_hint, window)


def _fit(x: np.ndarray, y: np.ndarray, s: np.ndarray, smoothing: float,
         max_curvature: float) -> tuple[np.ndarray, ...]:
    """(x, y, arc length, heading, curvature) of the line smoothed with a Gaussian of ``smoothing``
    m, and more where it stays sharper than ``max_curvature`` (see ``ReferencePath``)."""
    ds = s[1] - s[0]
    sigma = smoothing / ds
    # keep the ends where they are: blend the smoothing in over 2 sigma from each end
    ramp = np.clip(np.minimum(s, s[-1] - s) / (2 * smoothing), 0.0, 1.0)
    xs, ys, arc, heading, curvature = _smooth(x, y, sigma, ramp)
    for _ in range(SHARP_PASSES):
        sharp = np.abs(curvature) > max_curvature
        if not sharp.any():
            break
        sigma *= SHARP_GROWTH
        weight = np.clip(gaussian_filter1d(sharp.astype(float), sigma) * 4.0, 0.0, 1.0)
        xw, yw, _, _, _ = _smooth(x, y, sigma, ramp)
        x, y = weight * xw + (1 - weight) * xs, weight * yw + (1 - weight) * ys
        xs, ys, arc, heading, curvature = _smooth(x, y, smoothing / ds, ramp)
    return xs, ys, arc, heading, curvature


def _before_junctions(s: np.ndarray, in_junction: np.ndarray) -> np.ndarray:
    """Per arc length ``s`` [m]: within STAND_LENGTH m before a junction the line enters
    (``in_junction`` per point), not in it."""
    entries = np.append(s[1:][in_junction[1:] & ~in_junction[:-1]], np.inf)
    to_entry = entries[np.searchsorted(entries, s, side="left")] - s  # the next one's
    return (to_entry <= STAND_LENGTH) & ~in_junction


def _round_corners(x: np.ndarray, y: np.ndarray, s: np.ndarray, cut: np.ndarray,
                   max_curvature: float, road: Callable[[bool], np.ndarray],
                   stand: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The line (x, y) at arc lengths ``s`` moved sideways near the places ``cut`` (where
    smoothing alone would cut the corner by more than CORNER_CUT m), as little as it can
    be (``_least_offset``) for a curvature within ``max_curvature`` [1/m], within the road
    ``road(False)`` (per point, m to its edge on the left and on the right; the lanes the
    line runs on): the way a driver uses the width of the road, outside before a corner
    and inside at its apex. Where that does not fit, within ``road(True)`` (with the lanes
    of its direction beside them). Not to the smoothing alone: such a corner was cut by up
    to 3.4 m, off the road, where SUMO had the car on no lane and it saw no leader
    (barcelona_grid, share 1.0, density 40, seed 1: Dsw5 to C2n2 from lane 0); nor to a
    sharper rounding within its own lanes (to the limit itself it fits there, but across
    the inside of the kerb, the front bumper 2.8 m off the lanes). Places it cannot round
    either way are left as they are (the smoothing after it, or the drivability check,
    deals with them). Within each road, first within CORNER_MAX_OFFSET less
    SMOOTHING_ALLOWANCE, then, where that does not fit, all of it. Where the car may stand
    before a junction (``stand``, per point), the line is held near where it was
    (STAND_OFFSET)."""
    from scipy.ndimage import binary_dilation, label

    x, y = x.copy(), y.copy()
    ds = s[1] - s[0]
    near = binary_dilation(cut, iterations=max(1, round(CORNER_WINDOW / ds)))
    regions, count = label(near)
    for k in range(1, count + 1):
        idx = np.flatnonzero(regions == k)
        lo, hi = idx[0], idx[-1] + 1
        if hi - lo < 8:
            continue
        for beside, bound in itertools.product((False, True), (
                CORNER_MAX_OFFSET - SMOOTHING_ALLOWANCE, CORNER_MAX_OFFSET)):
            rounded = _least_offset(x[lo:hi], y[lo:hi], max_curvature, road(beside)[lo:hi],
                                    stand[lo:hi], bound)
            if rounded is not None:
                x[lo:hi], y[lo:hi] = rounded
                break
    return x, y


def _least_offset(x: np.ndarray, y: np.ndarray, max_curvature: float, road: np.ndarray,
                  stand: np.ndarray | None = None, bound: float = CORNER_MAX_OFFSET
                  ) -> tuple[np.ndarray, np.ndarray] | None:
    """(x, y) (evenly spaced) moved along its normals n by offsets d [m], zero with zero
    slope at both ends, minimising max |d| such that the curvature stays within
    ``max_curvature``: the bend n . p'' of the moved points against max_curvature h'^2,
    h' = h (1 - kappa0 d) the spacing the offset makes, both to first order in d (a
    quadratic program, ``_offset_program``); relinearised on the result until the measured
    curvature agrees. The moved line stays on the ``road`` (per point, m to its edge on the
    left and on the right of the line given) as the margins above say, never farther
    than ``bound`` [m] from it, and near it where ``stand`` (per point, STAND_OFFSET).
    None when infeasible (a turn the road is too narrow for)."""
    inner = np.clip(road - ROAD_MARGIN, 0.0, bound)  # m, left and right
    outer = np.clip(road - ROAD_MIN_MARGIN, 0.0, bound)
    held = np.zeros(len(x), dtype=bool) if stand is None else stand
    origin = np.column_stack((x, y))
    tx, ty = np.gradient(x), np.gradient(y)
    normal0 = np.column_stack((-ty, tx)) / np.hypot(tx, ty)[:, None]
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    for _ in range(CORNER_ITERATIONS):
        nearest, moved = _offset_from(origin, normal0, np.column_stack((x, y)))
        tx, ty = np.gradient(x), np.gradient(y)
        norm = np.hypot(tx, ty)
        nx, ny = -ty / norm, tx / norm
        program = _offset_program(x, y, nx, ny, max_curvature, moved, inner[nearest],
                                  outer[nearest], held[nearest])
        solution = clarabel.DefaultSolver(*program, settings).solve()
        if str(solution.status) not in ("Solved", "AlmostSolved"):
            return None
        d = np.asarray(solution.x[:len(x)])
        x, y = _even(x + d * nx, y + d * ny)
        if _curvature(x, y).max() <= CORNER_ACCURACY * max_curvature:
            break
    return x, y


def _offset_program(x: np.ndarray, y: np.ndarray, nx: np.ndarray, ny: np.ndarray,
                    max_curvature: float, moved: np.ndarray, inner: np.ndarray,
                    outer: np.ndarray, stand: np.ndarray) -> tuple:
    """Clarabel's (P, q, A, b, cones) of one linearisation of ``_least_offset`` at the
    points (x, y) with unit normals (nx, ny); ``moved``: their offsets [m] from the line
    first given, ``inner``/``outer`` (per point, left and right, m): how far from that
    line the road's margins allow; ``stand`` (per point): held within STAND_OFFSET of it.

    Variables z = (d, t, u, w, r): the offsets d [m] (n), t >= |d|, u >= the largest offset
    beyond ``inner`` (the two sides cannot both be passed: each is >= 0), w >= the largest
    beyond STAND_OFFSET where ``stand`` (>= 0; a variable apart from u, which would
    otherwise let the corner use the road as far as a stand could not be kept), and the
    curvature rate r [1/m^2] (n - 3) = diff(bend) / h^3, a variable of its own so that the
    quadratic cost stays well scaled (as the same cost of d alone, Clarabel stopped short
    of the optimum, 0.3 m away). Minimised: t + |d|^2 / n + ROAD_PENALTY u +
    STAND_PENALTY w + CORNER_SMOOTHNESS h |r|^2. Built here rather than by cvxpy, whose
    canonicalisation took about 90 ms a solve (profiled), three times Clarabel's own, and
    whose import took 1.5-3.5 s of every run with a corner to round: the 69 corners of
    bench_corner_room's networks (20 routes each) took 12.3 s, now 3.3 s, to the same
    optimum within 1e-5 m and the same ones infeasible."""
    from scipy import sparse

    n, m = len(x), len(x) - 3
    h = float(np.hypot(np.diff(x), np.diff(y)).mean())
    # the bend's coefficients of d[i - 1], d[i], d[i + 1]: n_i . n_(i-1), -2, n_i . n_(i+1)
    diagonals = [nx[1:-1] * nx[:-2] + ny[1:-1] * ny[:-2], -2.0 * (nx[1:-1]**2 + ny[1:-1]**2),
                 nx[1:-1] * nx[2:] + ny[1:-1] * ny[2:]]
    bend = sparse.diags(diagonals, [0, 1, 2], shape=(n - 2, n))
    bend0 = nx[1:-1] * np.diff(x, 2) + ny[1:-1] * np.diff(y, 2)  # m, at d = 0
    c = max_curvature * h * h
    # |bend| <= c (1 - 2 kappa0 d): the limit's part in d, kappa0 = bend0 / h^2
    spacing = sparse.diags(2.0 * max_curvature * bend0, 1, shape=(n - 2, n))
    diff = sparse.diags([-np.ones(m), np.ones(m)], [0, 1], shape=(m, n - 2))
    rate = (diff @ bend) / h**3
    t, u, w, r = n, n + 1, n + 2, np.arange(n + 3, n + 3 + m)
    blocks = []  # (coefficients of d, of t, of u, of w, of r, right-hand side), row blocks

    def rows(of_d, rhs, t_coef=0.0, u_coef=0.0, w_coef=0.0, r_coef=0.0) -> None:
        blocks.append((sparse.coo_array(of_d), t_coef, u_coef, w_coef, r_coef,
                       np.asarray(rhs)))

    eye, ends = sparse.eye(n), np.array([0, 1, n - 2, n - 1])
    rows(sparse.coo_array((np.ones(4), (np.arange(4), ends)), shape=(4, n)), np.zeros(4))
    rows(-rate, diff @ bend0 / h**3, r_coef=1.0)  # r - rate d = rate0
    zero_rows = 4 + m
    rows(eye, np.zeros(n), t_coef=-1.0)
    rows(-eye, np.zeros(n), t_coef=-1.0)
    rows(eye, inner[:, 0] - moved, u_coef=-1.0)
    rows(-eye, inner[:, 1] + moved, u_coef=-1.0)
    rows(sparse.coo_array((1, n)), [0.0], u_coef=-1.0)
    held = sparse.eye(n, format="csr")[np.flatnonzero(stand)]
    rows(held, STAND_OFFSET - moved[stand], w_coef=-1.0)
    rows(-held, STAND_OFFSET + moved[stand], w_coef=-1.0)
    rows(sparse.coo_array((1, n)), [0.0], w_coef=-1.0)
    rows(bend + spacing, c - bend0)
    rows(-bend + spacing, c + bend0)
    rows(eye, outer[:, 0] - moved)
    rows(-eye, outer[:, 1] + moved)
    i, j, v, b = [], [], [], []
    top = 0
    for of_d, t_coef, u_coef, w_coef, r_coef, rhs in blocks:
        k = len(rhs)
        i.append(top + of_d.row)
        j.append(of_d.col)
        v.append(of_d.data)
        for column, coef in ((t, t_coef), (u, u_coef), (w, w_coef)):
            if coef:
                i.append(top + np.arange(k))
                j.append(np.full(k, column))
                v.append(np.full(k, coef))
        if r_coef:
            i.append(top + np.arange(k))
            j.append(r)
            v.append(np.full(k, r_coef))
        b.append(rhs)
        top += k
    size = n + 3 + m
    A = sparse.csc_matrix((np.concatenate(v), (np.concatenate(i), np.concatenate(j))),
                          shape=(top, size))
    weights = np.concatenate((np.full(n, 2.0 / n), [0.0, 0.0, 0.0],
                              np.full(m, 2.0 * CORNER_SMOOTHNESS * h)))
    P = sparse.diags(weights).tocsc()
    q = np.zeros(size)
    q[t], q[u], q[w] = 1.0, ROAD_PENALTY, STAND_PENALTY
    cones = [clarabel.ZeroConeT(zero_rows), clarabel.NonnegativeConeT(top - zero_rows)]
    return P, q, A, np.concatenate(b), cones


def _offset_from(origin: np.ndarray, normals: np.ndarray,
                 points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per point (M, 2): the index of the nearest of the ``origin`` points (N, 2) and its
    offset [m] from there along that point's unit normal (``normals``, N x 2, to the left)."""
    gap = points[:, None, :] - origin[None, :, :]
    nearest = np.argmin(np.einsum("mnk,mnk->mn", gap, gap), axis=1)
    rows = np.arange(len(points))
    return nearest, np.einsum("mk,mk->m", gap[rows, nearest], normals[nearest])


def _even(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The same number of points, evenly spaced along the line (x, y)."""
    s = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))))
    t = np.linspace(0.0, s[-1], len(x))
    return np.interp(t, s, x), np.interp(t, s, y)


def _curvature(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """|curvature| [1/m] of a polyline of evenly spaced points (turning angle / spacing)."""
    heading = np.unwrap(np.arctan2(np.diff(y), np.diff(x)))
    h = np.hypot(np.diff(x), np.diff(y)).mean()
    return np.abs(np.diff(heading)) / h


def _smooth(x, y, sigma, ramp):
    """The points (x, y) smoothed with a Gaussian of ``sigma`` samples (blended by
    ``ramp``), the arc length of the smoothed line, its heading (the line's own tangent:
    smoothing the heading once more made it lean off the line where the curvature changes,
    the paper circuit in SUMO 0.0029 -> 0.0051 m lateral RMSE) and the curvature as that
    heading's derivative along that arc length, so that the curvature integrates to the
    heading (a corner shortens the line: measured along the unsmoothed line's arc length,
    a 3.5 m-radius corner looked like a 6 m one)."""
    xs = ramp * gaussian_filter1d(x, sigma, mode="nearest") + (1 - ramp) * x
    ys = ramp * gaussian_filter1d(y, sigma, mode="nearest") + (1 - ramp) * y
    arc = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(xs), np.diff(ys)))))
    heading = np.unwrap(np.arctan2(np.gradient(ys), np.gradient(xs)))
    return xs, ys, arc, heading, np.gradient(heading, arc)
