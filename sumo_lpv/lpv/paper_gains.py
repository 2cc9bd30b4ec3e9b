"""The paper's vertex-gain tables (Tables 4 and 5) as reference data, placed at coordinates.

The paper's weight formulas and its table order disagree, so each table is stored with the
vertex coordinates we assign it, and ``GainSchedule`` interpolates by those coordinates:

- Kinematic (v_d, omega, theta_e): K1..K8 come in equal pairs (K1 = K2, ...), so theta_e is
  immaterial. K1 and K5 are mirror images under omega -> -omega (with y_e, theta_e and the
  yaw-rate input flipped), so they differ in omega; K1 and K3 differ in the y_e and theta_e
  gains of the yaw-rate row, which grow with v_d in every design we synthesise, so K3 is at
  v_d = 18. K1's sign of the (v, y_e) entry matches our designs at omega > 0.
  Hence K1, K2 at (1, +, -/+), K3, K4 at (18, +), K5, K6 at (1, -), K7, K8 at (18, -).
- Dynamic (v, sigma): K1..K4 at (v_lo, s_lo), (v_lo, s_hi), (v_hi, s_lo), (v_hi, s_hi),
  the reading of the subscripts of mu_1 = M_v_lo M_s_lo etc. (the printed M_lo formulas are
  1 at the upper bound, which would reverse both axes).
Known defects: the dynamic table is printed as 1e4 * [...] with four decimals, so its fourth
column (N per N of filter force) is rounded to multiples of 1 N/N, which leaves a nearly
undamped mode at v = 18; and it was designed with the paper's alpha row (see ``models``).
"""

from __future__ import annotations

import numpy as np

from sumo_lpv.lpv.polytope import BoxPolytope

_K_LOW_V = [[0.7099, 0.5078, -0.0238], [0.1899, 0.3083, 1.5405]]
_K_HIGH_V = [[0.7373, 0.2156, 0.0158], [0.1792, 2.0131, 4.0841]]


def _mirror(K: list[list[float]]) -> list[list[float]]:
    """The gain at -omega: S K T with S = diag(1, -1), T = diag(1, -1, -1)."""
    return [[K[0][0], -K[0][1], -K[0][2]], [-K[1][0], K[1][1], K[1][2]]]


KINEMATIC_TABLE = {  # paper label -> (v_d, omega, theta_e)
    "K1": ((1.0, 1.417, -0.139), _K_LOW_V),
    "K2": ((1.0, 1.417, 0.139), _K_LOW_V),
    "K3": ((18.0, 1.417, -0.139), _K_HIGH_V),
    "K4": ((18.0, 1.417, 0.139), _K_HIGH_V),
    "K5": ((1.0, -1.417, -0.139), _mirror(_K_LOW_V)),
    "K6": ((1.0, -1.417, 0.139), _mirror(_K_LOW_V)),
    "K7": ((18.0, -1.417, -0.139), _mirror(_K_HIGH_V)),
    "K8": ((18.0, -1.417, 0.139), _mirror(_K_HIGH_V)),
}

DYNAMIC_TABLE = {  # paper label -> ((v, sigma), 2x6 gain in physical units)
    "K1": ((1.0, 0.0873), 1e4 * np.array([
        [-0.7845, -0.1760, -0.0802, -0.0002, 0.0027, -0.3280],
        [0.0000, 0.1073, -0.2441, 0.0000, -0.0107, 0.5575]])),
    "K2": ((1.0, 0.9599), 1e4 * np.array([
        [-0.6129, -0.7835, -0.2095, -0.0000, 0.0010, -1.3048],
        [0.0003, 0.1559, -0.2622, 0.0000, -0.0111, 0.6480]])),
    "K3": ((18.0, 0.0873), 1e4 * np.array([
        [-1.7823, -0.1366, -0.1164, 0.0001, 0.0046, -0.3888],
        [0.0003, 0.0988, -0.2684, 0.0000, -0.0111, 0.5564]])),
    "K4": ((18.0, 0.9599), 1e4 * np.array([
        [-0.6104, -0.4180, -0.2686, -0.0000, 0.0044, -3.1728],
        [0.0002, 0.1591, -0.2621, 0.0000, -0.0111, 0.6489]])),
}


def vertex_gains(table: dict, polytope: BoxPolytope) -> np.ndarray:
    """The table's gains in the polytope's vertex order (by coordinates)."""
    shape = np.asarray(next(iter(table.values()))[1]).shape
    gains = np.zeros((2**polytope.dimension, *shape))
    placed = set()
    for corner, K in table.values():
        i = polytope.vertex_index(corner)
        gains[i] = np.asarray(K, dtype=float)
        placed.add(i)
    if len(placed) != len(gains):
        raise ValueError("the table does not cover every vertex")
    return gains


def relative_distance(gains: np.ndarray, reference: np.ndarray) -> float:
    """||gains - reference||_F / ||reference||_F over all vertices."""
    return float(np.linalg.norm(gains - reference) / np.linalg.norm(reference))
