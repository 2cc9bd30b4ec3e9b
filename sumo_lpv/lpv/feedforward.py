"""The inner loop's feedforward N_ff(v, sigma), tabulated for the hot path.

N_ff = [C (-A - B K)^-1 B]^-1 depends on the scheduling point only (A(v, delta) and the
interpolated K(v, sigma)), so it is evaluated exactly on a grid once and interpolated
bilinearly at run time (two small solves per 0.01 s step would cost more than the rest of
the controller and the plant together).
"""

from __future__ import annotations

import numpy as np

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


class FeedforwardTable:
    """N_ff on a regular (v, sigma) grid over the polytope, bilinear in between."""

    def __init__(
        self, params: VehicleParams, schedule: GainSchedule, filter_gain: float,
        sigma_offset: float, v_step: float = 0.1, sigma_points: int = 25,
    ) -> None:
        (v_lo, s_lo), (v_hi, s_hi) = schedule.polytope.lower, schedule.polytope.upper
        n_v = max(2, round((v_hi - v_lo) / v_step) + 1)
        self._v = np.linspace(v_lo, v_hi, n_v)
        self._s = np.linspace(s_lo, s_hi, sigma_points)
        probe = GainSchedule(schedule.polytope, schedule.gains)  # keeps the caller's counter
        table = np.array([[exact_feedforward(params, probe, filter_gain, sigma_offset, v, s)
                           .ravel() for s in self._s] for v in self._v])
        self._table = table.tolist()
        self._v_lo, self._s_lo = v_lo, s_lo
        self._inv_dv = (n_v - 1) / (v_hi - v_lo)
        self._inv_ds = (sigma_points - 1) / (s_hi - s_lo)
        self._fv_max, self._fs_max = n_v - 1.000001, sigma_points - 1.000001

    def __call__(self, v: float, sigma: float) -> list[float]:
        """[N11, N12, N21, N22] at (v, sigma), clamped to the grid."""
        fv = (v - self._v_lo) * self._inv_dv
        fv = 0.0 if fv < 0.0 else (self._fv_max if fv > self._fv_max else fv)
        fs = (sigma - self._s_lo) * self._inv_ds
        fs = 0.0 if fs < 0.0 else (self._fs_max if fs > self._fs_max else fs)
        i, j = int(fv), int(fs)
        a, b = fv - i, fs - j
        row0, row1 = self._table[i], self._table[i + 1]
        q00, q01, q10, q11 = row0[j], row0[j + 1], row1[j], row1[j + 1]
        w00, w01, w10, w11 = (1 - a) * (1 - b), (1 - a) * b, a * (1 - b), a * b
        return [
            w00 * q00[0] + w01 * q01[0] + w10 * q10[0] + w11 * q11[0],
            w00 * q00[1] + w01 * q01[1] + w10 * q10[1] + w11 * q11[1],
            w00 * q00[2] + w01 * q01[2] + w10 * q10[2] + w11 * q11[2],
            w00 * q00[3] + w01 * q01[3] + w10 * q10[3] + w11 * q11[3],
        ]
