"""Run-time interpolation of vertex gains: K(theta) = sum_i mu_i(theta) K_i."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from sumo_lpv.lpv.polytope import BoxPolytope


class GainTable(NamedTuple):
    """Vertex gains as compiled code reads them: box bounds (n,), row-major gains (2^n, m)."""

    lower: np.ndarray
    upper: np.ndarray
    flat: np.ndarray


@njit(cache=True)
def _fraction(table, point, k):
    """Position of ``point[k]`` in the box along axis k, in [0, 1] (clamped)."""
    lo, hi = table.lower[k], table.upper[k]
    return (min(max(point[k], lo), hi) - lo) / (hi - lo)  # exactly 0 or 1 at the bounds


@njit(cache=True)
def interpolate_gain(table, point, out):
    """``out`` (m,) = sum_i mu_i(point) K_i, the point clamped into the box; True if clamped.

    Vertex i takes variable k at its upper bound when bit (n-1-k) of i is set (the
    ``BoxPolytope`` order); mu_i is the product of (1 - s_k) or s_k, s_k in [0, 1].
    """
    n = table.lower.shape[0]
    clamped = False
    for k in range(n):
        clamped = clamped or point[k] < table.lower[k] or point[k] > table.upper[k]
    out[:] = 0.0
    for i in range(table.flat.shape[0]):
        w = 1.0
        for k in range(n):
            s = _fraction(table, point, k)
            w *= s if (i >> (n - 1 - k)) & 1 else 1.0 - s
        if w != 0.0:
            for j in range(out.shape[0]):
                out[j] += w * table.flat[i, j]
    return clamped


class GainSchedule:
    """Vertex gains on a box polytope, interpolated with the multilinear weights.

    Scheduling values outside the box are clamped to it; ``clamped_count`` counts the calls
    of ``flat_gain``/``gain`` that needed it. ``table`` is the form compiled loops take.
    """

    def __init__(self, polytope: BoxPolytope, gains: np.ndarray) -> None:
        gains = np.asarray(gains, dtype=float)
        n_vertices = 2**polytope.dimension
        if gains.ndim != 3 or gains.shape[0] != n_vertices:
            raise ValueError(f"need {n_vertices} vertex gains, got shape {gains.shape}")
        self.polytope = polytope
        self.gains = gains
        self.clamped_count = 0
        self.table = GainTable(np.array(polytope.lower, dtype=float),
                               np.array(polytope.upper, dtype=float),
                               np.ascontiguousarray(gains.reshape(n_vertices, -1)))
        self._shape = gains.shape[1:]

    def _interpolate(self, point: tuple[float, ...]) -> np.ndarray:
        out = np.empty(self.table.flat.shape[1])
        if interpolate_gain(self.table, np.asarray(point, dtype=float), out):
            self.clamped_count += 1
        return out

    def flat_gain(self, point: tuple[float, ...]) -> list[float]:
        """Interpolated gain at ``point`` as a row-major list of floats."""
        return self._interpolate(point).tolist()

    def gain(self, point: tuple[float, ...]) -> np.ndarray:
        """Interpolated gain at ``point``."""
        return self._interpolate(point).reshape(self._shape)
