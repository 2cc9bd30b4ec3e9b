"""Polytopic LMI-LQR state-feedback synthesis (paper eq. 20-21) with cvxpy.

For vertex matrices A_i and a common B, find a common P > 0 and W_i, and set K_i = W_i P^-1
(u = K x), such that every vertex closed loop A_i + B K_i has its poles in a region:

- ``min_decay`` beta:  He(A_i P + B W_i) + 2 beta P <= 0          (Re s <= -beta)
- ``max_decay`` eta:   He(A_i P + B W_i) + 2 eta P >= 0           (Re s >= -eta)
- disk (q, r):         [[-r P, A_i P + B W_i + q P], [*, -r P]] <= 0  (|s + q| <= r)

plus the LQR (H2) part: [[Y, R^1/2 W_i], [*, P]] >= 0. The printed problem has no
normalising term (P -> 0 is "optimal"), so two objectives are offered:

- ``"h2"``: the textbook H2 state-feedback LMI, He(A_i P + B W_i) + I <= 0, minimising
  trace(Q^1/2 P Q^1/2) + trace(Y): a guaranteed LQR cost bound for unit white noise.
- ``"center"``: the analytic centre of the region LMIs and of the Schur LMI with Y = I,
  normalised by trace(P) = n.

Badly scaled problems (forces ~1e4 N next to angles ~0.1 rad) are solved in scaled
coordinates x = S_x x~, u = S_u u~ and mapped back: K = S_u K~ S_x^-1, P = S_x P~ S_x.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

OBJECTIVES = ("h2", "center")


class SynthesisError(RuntimeError):
    """The LMI problem is infeasible or no solver could solve it."""


@dataclass(frozen=True)
class PoleRegion:
    """Pole region of the closed loop: strip -max_decay <= Re s <= -min_decay, optional disk."""

    min_decay: float = 0.0
    max_decay: float | None = None
    disk_center: float | None = None  # q: the disk is centred at s = -q
    disk_radius: float | None = None

    def __post_init__(self) -> None:
        if self.min_decay < 0:
            raise ValueError("min_decay must be >= 0")
        if self.max_decay is not None and self.max_decay <= self.min_decay:
            raise ValueError("max_decay must exceed min_decay")
        if (self.disk_center is None) != (self.disk_radius is None):
            raise ValueError("give both disk_center and disk_radius, or neither")


@dataclass(frozen=True)
class InteriorPoint:
    """An extra scheduling point: its A and the vertex weights of its interpolated gain."""

    A: np.ndarray
    weights: np.ndarray


@dataclass
class SynthesisResult:
    """Vertex gains (physical units, u = K x), the common P and how they were found."""

    gains: np.ndarray  # (n_vertices, n_inputs, n_states)
    P: np.ndarray  # (n_states, n_states), physical units
    objective: str
    objective_value: float
    solver: str
    status: str
    solve_time_s: float


def synthesize(
    A_vertices: list[np.ndarray],
    B: np.ndarray,
    Q: np.ndarray,
    R: np.ndarray,
    region: PoleRegion,
    objective: str = "h2",
    state_scale: np.ndarray | None = None,
    input_scale: np.ndarray | None = None,
    interior: list[InteriorPoint] | None = None,
    solvers: tuple[str, ...] = ("CLARABEL", "SCS"),
) -> SynthesisResult:
    """Solve the polytopic LMI-LQR problem; raise SynthesisError when it cannot be solved."""
    import cvxpy as cp

    if objective not in OBJECTIVES:
        raise ValueError(f"objective must be one of {OBJECTIVES}, got {objective!r}")
    n, m = B.shape
    Sx = np.diag(state_scale if state_scale is not None else np.ones(n))
    Su = np.diag(input_scale if input_scale is not None else np.ones(m))
    Sx_inv = np.linalg.inv(Sx)
    As = [Sx_inv @ A @ Sx for A in A_vertices]
    Bs = Sx_inv @ B @ Su
    Qs = Sx @ Q @ Sx
    Rs = Su @ R @ Su
    Q_half = np.linalg.cholesky(Qs + 1e-12 * np.eye(n)).T
    R_half = np.linalg.cholesky(Rs).T

    P = cp.Variable((n, n), symmetric=True)
    W = [cp.Variable((m, n)) for _ in As]
    Y = cp.Variable((m, m), symmetric=True)
    I_n = np.eye(n)

    # Each closed-loop "A P + B W" term: vertices, then interior points with blended W.
    loops = [A @ P + Bs @ Wi for A, Wi in zip(As, W, strict=True)]
    for point in interior or []:
        A = Sx_inv @ point.A @ Sx
        loops.append(A @ P + Bs @ sum(float(w) * Wi for w, Wi in zip(point.weights, W,
                                                                         strict=True)))

    def he(M):
        return M + M.T

    # Matrices that must be negative semidefinite (region LMIs), built once.
    negative = []
    for M in loops:
        negative.append(he(M) + 2 * region.min_decay * P)
        if region.max_decay is not None:
            negative.append(-(he(M) + 2 * region.max_decay * P))
        if region.disk_center is not None:
            shifted = M + region.disk_center * P
            negative.append(cp.bmat([[-region.disk_radius * P, shifted],
                                     [shifted.T, -region.disk_radius * P]]))

    def schur(Wi, Ymat):
        return cp.bmat([[Ymat, R_half @ Wi], [(R_half @ Wi).T, P]])

    constraints = []
    if objective == "h2":
        constraints += [0.5 * (N + N.T) << 0 for N in negative]
        constraints += [0.5 * (he(M) + I_n + (he(M) + I_n).T) << 0 for M in loops]
        constraints += [0.5 * (schur(Wi, Y) + schur(Wi, Y).T) >> 0 for Wi in W]
        constraints += [P >> 1e-9 * I_n]
        problem = cp.Problem(cp.Minimize(cp.trace(Q_half @ P @ Q_half.T) + cp.trace(Y)),
                             constraints)
    else:
        I_m = np.eye(m)
        terms = [cp.log_det(-0.5 * (N + N.T)) for N in negative]
        terms += [cp.log_det(0.5 * (schur(Wi, I_m) + schur(Wi, I_m).T)) for Wi in W]
        terms += [cp.log_det(P)]
        problem = cp.Problem(cp.Maximize(sum(terms)), [cp.trace(P) == n])

    installed = set(cp.installed_solvers())
    errors = []
    for solver in solvers:
        if solver not in installed:
            errors.append(f"{solver}: not installed")
            continue
        start = time.perf_counter()
        try:
            problem.solve(solver=solver)
        except cp.error.SolverError as exc:
            errors.append(f"{solver}: {exc}")
            continue
        elapsed = time.perf_counter() - start
        if problem.status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) and P.value is not None:
            Pv = 0.5 * (P.value + P.value.T)
            if np.linalg.eigvalsh(Pv).min() <= 0:
                errors.append(f"{solver}: P is not positive definite")
                continue
            Pinv = np.linalg.inv(Pv)
            gains = np.array([Su @ (Wi.value @ Pinv) @ Sx_inv for Wi in W])
            return SynthesisResult(
                gains=gains,
                P=Sx @ Pv @ Sx,
                objective=objective,
                objective_value=float(problem.value),
                solver=solver,
                status=problem.status,
                solve_time_s=elapsed,
            )
        errors.append(f"{solver}: {problem.status}")
    raise SynthesisError(
        f"LMI synthesis ({objective}, region {region}) failed: " + "; ".join(errors)
    )
