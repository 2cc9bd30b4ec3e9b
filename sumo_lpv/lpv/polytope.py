"""Box polytopes of scheduling variables and their multilinear (polytopic) weights."""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class BoxPolytope:
    """A box [lower_k, upper_k] per scheduling variable ``names[k]``.

    Vertex ``i`` takes, for variable k, the upper bound when bit (n-1-k) of i is set: the
    first variable is the most significant, so vertices are in ``itertools.product`` order.
    """

    names: tuple[str, ...]
    lower: tuple[float, ...]
    upper: tuple[float, ...]

    def __post_init__(self) -> None:
        if not (len(self.names) == len(self.lower) == len(self.upper)) or not self.names:
            raise ValueError("names, lower and upper must have the same non-zero length")
        for name, lo, hi in zip(self.names, self.lower, self.upper, strict=True):
            if not hi > lo:
                raise ValueError(f"polytope bound of {name!r}: upper {hi} must exceed lower {lo}")

    @property
    def dimension(self) -> int:
        return len(self.names)

    @property
    def bounds(self) -> list[list[float]]:
        """[[lower, upper], ...] per variable."""
        return [[lo, hi] for lo, hi in zip(self.lower, self.upper, strict=True)]

    def vertices(self) -> np.ndarray:
        """All 2^n vertices, shape (2^n, n)."""
        corners = itertools.product(*zip(self.lower, self.upper, strict=True))
        return np.array(list(corners), dtype=float)

    def vertex_index(self, corner: np.ndarray | list[float], atol: float = 1e-9) -> int:
        """Index of the vertex at coordinates ``corner``; ValueError when there is none."""
        diffs = np.abs(self.vertices() - np.asarray(corner, dtype=float)).max(axis=1)
        i = int(np.argmin(diffs))
        if diffs[i] > atol:
            raise ValueError(f"{list(corner)} is not a vertex of {self.bounds}")
        return i

    def clamp(self, point: np.ndarray | list[float]) -> tuple[np.ndarray, bool]:
        """The point moved into the box, and whether it had to move."""
        p = np.asarray(point, dtype=float)
        q = np.clip(p, self.lower, self.upper)
        return q, bool(np.any(q != p))

    def weights(self, point: np.ndarray | list[float]) -> np.ndarray:
        """Multilinear weights (non-negative, summing to 1) of the vertices at ``point``.

        A point outside the box is clamped first. At a vertex the weight of that vertex is 1.
        """
        q, _ = self.clamp(point)
        s = (q - np.asarray(self.lower)) / (np.asarray(self.upper) - np.asarray(self.lower))
        w = np.ones(1)
        for sk in s:
            w = np.outer(w, (1.0 - sk, sk)).ravel()
        return w

    def grid(self, points_per_axis: int | list[int]) -> np.ndarray:
        """A regular grid including the bounds, shape (N, n)."""
        counts = [points_per_axis] * self.dimension if isinstance(points_per_axis, int) \
            else points_per_axis
        axes = [np.linspace(lo, hi, c) for lo, hi, c in zip(self.lower, self.upper, counts,
                                                               strict=True)]
        return np.array(list(itertools.product(*axes)), dtype=float)
