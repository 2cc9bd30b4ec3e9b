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
from typing import Any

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


@dataclass(frozen=True)
class _Scaled:
    """The problem data in scaled coordinates x = S_x x~, u = S_u u~."""

    As: list[np.ndarray]
    B: np.ndarray
    Q_half: np.ndarray
    R_half: np.ndarray
    Sx: np.ndarray
    Su: np.ndarray

    @classmethod
    def of(cls, A_vertices: list[np.ndarray], B: np.ndarray, Q: np.ndarray, R: np.ndarray,
           state_scale: np.ndarray | None, input_scale: np.ndarray | None) -> _Scaled:
        n, m = B.shape
        Sx = np.diag(state_scale if state_scale is not None else np.ones(n))
        Su = np.diag(input_scale if input_scale is not None else np.ones(m))
        Sx_inv = np.linalg.inv(Sx)
        return cls([Sx_inv @ A @ Sx for A in A_vertices], Sx_inv @ B @ Su,
                    np.linalg.cholesky(Sx @ Q @ Sx + 1e-12 * np.eye(n)).T,
                    np.linalg.cholesky(Su @ R @ Su).T, Sx, Su)

    def A(self, A: np.ndarray) -> np.ndarray:
        """A physical A in scaled coordinates."""
        return np.linalg.inv(self.Sx) @ A @ self.Sx

    def gains(self, W: list[Any], P: np.ndarray) -> np.ndarray:
        """K_i = S_u (W_i P^-1) S_x^-1 of the solved W_i, physical units."""
        P_inv, Sx_inv = np.linalg.inv(P), np.linalg.inv(self.Sx)
        return np.array([self.Su @ (Wi.value @ P_inv) @ Sx_inv for Wi in W])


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
    data = _Scaled.of(A_vertices, B, Q, R, state_scale, input_scale)
    n, m = data.B.shape
    P = cp.Variable((n, n), symmetric=True)
    W = [cp.Variable((m, n)) for _ in data.As]
    # each closed-loop "A P + B W" term: vertices, then interior points with blended W
    loops = [A @ P + data.B @ Wi for A, Wi in zip(data.As, W, strict=True)]
    for point in interior or []:
        blended = sum(float(w) * Wi for w, Wi in zip(point.weights, W, strict=True))
        loops.append(data.A(point.A) @ P + data.B @ blended)
    problem = _problem(objective, data, P, W, loops, _region_lmis(loops, P, region))
    solver, elapsed = _solve(problem, P, solvers, f"LMI synthesis ({objective}, region "
                                                  f"{region})")
    value = np.asarray(P.value)  # _solve checked that P has one
    Pv = 0.5 * (value + value.T)
    return SynthesisResult(gains=data.gains(W, Pv),
                           P=data.Sx @ Pv @ data.Sx, objective=objective,
                           objective_value=float(problem.value), solver=solver,
                           status=problem.status, solve_time_s=elapsed)


def _he(M: Any) -> Any:
    return M + M.T


def _region_lmis(loops: list[Any], P: Any, region: PoleRegion) -> list[Any]:
    """The matrices that must be negative semidefinite for the pole region."""
    import cvxpy as cp

    negative = []
    for M in loops:
        negative.append(_he(M) + 2 * region.min_decay * P)
        if region.max_decay is not None:
            negative.append(-(_he(M) + 2 * region.max_decay * P))
        if region.disk_center is not None and region.disk_radius is not None:
            shifted = M + region.disk_center * P
            negative.append(cp.bmat([[-region.disk_radius * P, shifted],
                                     [shifted.T, -region.disk_radius * P]]))
    return negative


def _problem(objective: str, data: _Scaled, P: Any, W: list[Any], loops: list[Any],
             negative: list[Any]) -> Any:
    """The cvxpy problem of ``objective`` (see the module docstring)."""
    import cvxpy as cp

    n, m = data.B.shape

    def schur(Wi: Any, Y: Any) -> Any:
        block = cp.bmat([[Y, data.R_half @ Wi], [(data.R_half @ Wi).T, P]])
        return 0.5 * (block + block.T)

    def sym(N: Any) -> Any:
        return 0.5 * (N + N.T)

    if objective == "h2":
        Y = cp.Variable((m, m), symmetric=True)
        constraints = [sym(N) << 0 for N in negative]
        constraints += [sym(_he(M) + np.eye(n)) << 0 for M in loops]
        constraints += [schur(Wi, Y) >> 0 for Wi in W]
        constraints += [P >> 1e-9 * np.eye(n)]
        cost = cp.trace(data.Q_half @ P @ data.Q_half.T) + cp.trace(Y)
        return cp.Problem(cp.Minimize(cost), constraints)
    terms = [cp.log_det(-sym(N)) for N in negative]
    terms += [cp.log_det(schur(Wi, np.eye(m))) for Wi in W]
    terms += [cp.log_det(P)]
    return cp.Problem(cp.Maximize(sum(terms)), [cp.trace(P) == n])


def _solve(problem: Any, P: Any, solvers: tuple[str, ...], what: str) -> tuple[str, float]:
    """Try ``solvers`` in turn: (solver, solve time [s]) of the first that solves with
    P > 0; SynthesisError naming why each one failed otherwise."""
    import cvxpy as cp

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
        if problem.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) or P.value is None:
            errors.append(f"{solver}: {problem.status}")
        elif np.linalg.eigvalsh(0.5 * (P.value + P.value.T)).min() <= 0:
            errors.append(f"{solver}: P is not positive definite")
        else:
            return solver, elapsed
    raise SynthesisError(f"{what} failed: " + "; ".join(errors))
