"""The inner loop's feedforward N_ff(v, sigma), tabulated for the hot path.

N_ff = [C (-A - B K)^-1 B]^-1 depends on the scheduling point only (A(v, delta) and the
interpolated K(v, sigma)), so it is evaluated exactly on a grid once and interpolated
bilinearly at run time (two small solves per 0.01 s step would cost more than the rest of
the controller and the plant together).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from sumo_lpv.lpv import models
from sumo_lpv.lpv.gain_schedule import GainSchedule
from sumo_lpv.vehicle.params import VehicleParams


def exact_feedforward(
    params: VehicleParams, schedule: GainSchedule, filter_gain: float, sigma_offset: float,
    v: float, sigma: float,
) -> np.ndarray:
    """N_ff (2x2) at scheduling point (v [m/s], sigma [rad])."""
    K = schedule.gain((v, sigma))
    A5 = models.filtered_A(params, v, sigma - sigma_offset, filter_gain)
    return models.feedforward_gain(A5, models.filtered_B(filter_gain), K[:, :5])


class FeedforwardGrid(NamedTuple):
    """N_ff on a regular (v, sigma) grid, as compiled code reads it."""

    table: np.ndarray  # (n_v, n_sigma, 4): N11, N12, N21, N22
    v_lo: float  # m/s
    inv_dv: float  # 1 / grid step in v
    s_lo: float  # rad
    inv_ds: float  # 1 / grid step in sigma


@njit(cache=True)
def feedforward_at(grid, v, sigma):
    """(N11, N12, N21, N22) at (v [m/s], sigma [rad]), bilinear, clamped to the grid."""
    n_v, n_s = grid.table.shape[0], grid.table.shape[1]
    fv = min(max((v - grid.v_lo) * grid.inv_dv, 0.0), n_v - 1.000001)
    fs = min(max((sigma - grid.s_lo) * grid.inv_ds, 0.0), n_s - 1.000001)
    i, j = int(fv), int(fs)
    a, b = fv - i, fs - j
    q00, q01 = grid.table[i, j], grid.table[i, j + 1]
    q10, q11 = grid.table[i + 1, j], grid.table[i + 1, j + 1]
    w00, w01, w10, w11 = (1 - a) * (1 - b), (1 - a) * b, a * (1 - b), a * b
    return (w00 * q00[0] + w01 * q01[0] + w10 * q10[0] + w11 * q11[0],
            w00 * q00[1] + w01 * q01[1] + w10 * q10[1] + w11 * q11[1],
            w00 * q00[2] + w01 * q01[2] + w10 * q10[2] + w11 * q11[2],
            w00 * q00[3] + w01 * q01[3] + w10 * q10[3] + w11 * q11[3])


def feedforward_grid(
    params: VehicleParams, schedule: GainSchedule, filter_gain: float, sigma_offset: float,
    v_step: float = 0.1, sigma_points: int = 25,
) -> FeedforwardGrid:
    """N_ff evaluated exactly on a regular grid over the polytope (``v_step`` m/s apart)."""
    (v_lo, s_lo), (v_hi, s_hi) = schedule.polytope.lower, schedule.polytope.upper
    n_v = max(2, round((v_hi - v_lo) / v_step) + 1)
    probe = GainSchedule(schedule.polytope, schedule.gains)  # keeps the caller's counter
    points = [(v, s) for v in np.linspace(v_lo, v_hi, n_v)
              for s in np.linspace(s_lo, s_hi, sigma_points)]
    A5 = np.array([models.filtered_A(params, v, s - sigma_offset, filter_gain)
                   for v, s in points])
    K5 = np.array([probe.gain(point)[:, :5] for point in points])
    N = models.feedforward_gain(A5, models.filtered_B(filter_gain), K5)  # all points at once
    table = N.reshape(n_v, sigma_points, 4)
    return FeedforwardGrid(table, v_lo, (n_v - 1) / (v_hi - v_lo), s_lo,
                           (sigma_points - 1) / (s_hi - s_lo))
