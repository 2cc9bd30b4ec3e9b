"""Run-time interpolation of vertex gains: K(theta) = sum_i mu_i(theta) K_i."""

from __future__ import annotations

import numpy as np

from sumo_lpv.lpv.polytope import BoxPolytope


class GainSchedule:
    """Vertex gains on a box polytope, interpolated with the multilinear weights.

    Scheduling values outside the box are clamped to it; ``clamped_count`` counts the calls
    that needed it. ``flat_gain`` is the hot-path form (a row-major list of floats).
    """

    def __init__(self, polytope: BoxPolytope, gains: np.ndarray) -> None:
        gains = np.asarray(gains, dtype=float)
        n_vertices = 2**polytope.dimension
        if gains.ndim != 3 or gains.shape[0] != n_vertices:
            raise ValueError(f"need {n_vertices} vertex gains, got shape {gains.shape}")
        self.polytope = polytope
        self.gains = gains
        self.clamped_count = 0
        self._flat = gains.reshape(n_vertices, -1)
        self._shape = gains.shape[1:]
        self._axes = tuple(
            (lo, hi, hi - lo) for lo, hi in zip(polytope.lower, polytope.upper, strict=True)
        )

    def weights(self, point: tuple[float, ...]) -> list[float]:
        """Multilinear vertex weights at ``point`` (clamped into the box; counted)."""
        w = [1.0]
        clamped = False
        for value, (lo, hi, width) in zip(point, self._axes, strict=True):
            if value < lo:
                value, clamped = lo, True
            elif value > hi:
                value, clamped = hi, True
            s = (value - lo) / width  # exactly 0 or 1 at the bounds
            r = 1.0 - s
            nxt = []
            for wi in w:
                nxt.append(wi * r)
                nxt.append(wi * s)
            w = nxt
        if clamped:
            self.clamped_count += 1
        return w

    def flat_gain(self, point: tuple[float, ...]) -> list[float]:
        """Interpolated gain at ``point`` as a row-major list of floats."""
        return np.dot(self.weights(point), self._flat).tolist()

    def gain(self, point: tuple[float, ...]) -> np.ndarray:
        """Interpolated gain at ``point``."""
        return np.dot(self.weights(point), self._flat).reshape(self._shape)
