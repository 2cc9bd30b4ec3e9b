"""A-posteriori verification of a gain-scheduled design over a dense scheduling grid.

The solver's status is not trusted. At every grid point theta (not only the vertices: the
dynamic A is not affine in v) with the interpolated gain K(theta):

- the continuous closed-loop poles of A(theta) + B K(theta) must satisfy
  -max_decay <= Re s <= -min_decay;
- the Lyapunov certificate He((A + B K) P) + 2 min_decay P <= 0 must hold with the design's
  common P (quadratic stability with decay, also for time-varying theta within the grid);
- the zero-order-hold loop x+ = (Phi + Gamma K) x at the sample time actually used must have
  spectral radius < 1.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass

import numpy as np

from sumo_lpv.lpv.gain_schedule import GainSchedule

TOLERANCE = 1e-6
"""Relative slack allowed on the pole bounds and on the certificate."""


@dataclass(frozen=True)
class LoopReport:
    """Worst values over the grid of one loop, and where they occur."""

    points: int
    slowest_pole_real: float  # max Re s over the grid (must be <= -min_decay)
    slowest_at: list[float]
    fastest_pole_real: float  # min Re s over the grid (must be >= -max_decay, if bounded)
    fastest_at: list[float]
    certificate_margin: float  # max eig of He((A+BK)P) + 2 min_decay P, relative to |P|
    certificate_at: list[float]
    spectral_radius: float  # ZOH loop at sample_time_s (must be < 1)
    spectral_radius_at: list[float]
    sample_time_s: float
    min_decay: float
    max_decay: float | None
    passed: bool
    failures: list[str]

    def to_dict(self) -> dict:
        return asdict(self)


def zoh(A: np.ndarray, B: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Zero-order-hold discretisation (Phi, Gamma) of (A, B) with step h seconds."""
    from scipy.linalg import expm  # here: a run loads designs without verifying them

    n, m = B.shape
    M = np.zeros((n + m, n + m))
    M[:n, :n], M[:n, n:] = A, B
    E = expm(M * h)
    return E[:n, :n], E[:n, n:]


class _Worst:
    """The worst value of one check over the grid, and where it was."""

    def __init__(self, larger_is_worse: bool = True) -> None:
        self.sign = 1.0 if larger_is_worse else -1.0
        self.value = -np.inf * self.sign
        self.point: np.ndarray | None = None

    def see(self, value: float, point: np.ndarray) -> None:
        if self.sign * value > self.sign * self.value:
            self.value, self.point = value, point

    @property
    def at(self) -> list[float]:
        return [float(v) for v in self.point] if self.point is not None else []


def verify_loop(
    A_of: Callable[[np.ndarray], np.ndarray],
    B: np.ndarray,
    schedule: GainSchedule,
    P: np.ndarray | None,
    grid: np.ndarray,
    min_decay: float,
    max_decay: float | None,
    sample_time_s: float,
) -> LoopReport:
    """Check the design of one loop on ``grid`` (rows are scheduling points)."""
    slow, fast, cert, radius = _Worst(), _Worst(larger_is_worse=False), _Worst(), _Worst()
    p_norm = float(np.linalg.eigvalsh(P).max()) if P is not None else 1.0
    for point in grid:
        A = A_of(point)
        K = schedule.gain(tuple(point))
        Acl = A + B @ K
        poles = np.linalg.eigvals(Acl)
        slow.see(float(poles.real.max()), point)
        fast.see(float(poles.real.min()), point)
        if P is not None:
            H = Acl @ P + P @ Acl.T + 2 * min_decay * P
            cert.see(float(np.linalg.eigvalsh(0.5 * (H + H.T)).max()) / p_norm, point)
        Phi, Gamma = zoh(A, B, sample_time_s)
        radius.see(float(np.abs(np.linalg.eigvals(Phi + Gamma @ K)).max()), point)
    failures = _failures(slow, fast, cert if P is not None else None, radius, min_decay,
                         max_decay, sample_time_s)
    return LoopReport(
        points=len(grid),
        slowest_pole_real=slow.value,
        slowest_at=slow.at,
        fastest_pole_real=fast.value,
        fastest_at=fast.at,
        certificate_margin=cert.value if P is not None else float("nan"),
        certificate_at=cert.at,
        spectral_radius=radius.value,
        spectral_radius_at=radius.at,
        sample_time_s=sample_time_s,
        min_decay=min_decay,
        max_decay=max_decay,
        passed=not failures,
        failures=failures,
    )


def _failures(slow: _Worst, fast: _Worst, cert: _Worst | None, radius: _Worst,
              min_decay: float, max_decay: float | None, sample_time_s: float) -> list[str]:
    """What the worst values violate (``TOLERANCE`` relative to the decay rates)."""
    failures = []
    scale = max(1.0, abs(min_decay), abs(max_decay or 0.0))
    if slow.value > -min_decay + TOLERANCE * scale:
        failures.append(f"slowest pole Re {slow.value:.4g} > -{min_decay} at {slow.at}")
    if max_decay is not None and fast.value < -max_decay - TOLERANCE * scale:
        failures.append(f"fastest pole Re {fast.value:.4g} < -{max_decay} at {fast.at}")
    if cert is not None and cert.value > TOLERANCE:
        failures.append(f"Lyapunov certificate violated ({cert.value:.3g}) at {cert.at}")
    if radius.value >= 1.0:
        failures.append(f"discrete loop at {sample_time_s} s unstable (rho "
                        f"{radius.value:.4f}) at {radius.at}")
    return failures
