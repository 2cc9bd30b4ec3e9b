"""Synthetic reference paths without SUMO: straight, circle, the paper-like circuit."""

from __future__ import annotations

import math

from sumo_lpv.planning.path import ArcPath, CurvatureSegment, turn


def straight(length: float = 200.0) -> ArcPath:
    return ArcPath.from_segments([CurvatureSegment(length)])


def constant_curvature(radius: float = 30.0, angle: float = 2 * math.pi,
                       lead_in: float = 30.0) -> ArcPath:
    """A straight lead-in, then an arc of ``radius`` m (entered through a 10 m clothoid)."""
    return ArcPath.from_segments([CurvatureSegment(lead_in), *turn(angle, radius, 10.0)])


def paper_circuit() -> ArcPath:
    """A closed city circuit like the paper's Fig. 6 (565 m, closes to 1 cm).

    A long start straight (acceleration stage), four left corners of radius 25, 12, 40 and
    18 m, an S-bend of radius 50 m on the top straight, and clothoid transitions throughout.
    Two straights (85.01 m, 24.41 m) are sized so that the circuit ends where it starts.
    """
    q = math.pi / 2
    s_bend = math.radians(25.0)
    return ArcPath.from_segments([
        CurvatureSegment(90.0),
        *turn(q, 25.0, 8.0),
        CurvatureSegment(85.01),
        *turn(q, 12.0, 6.0),
        CurvatureSegment(24.41),
        *turn(s_bend, 50.0, 8.0),
        CurvatureSegment(10.0),
        *turn(-s_bend, 50.0, 8.0),
        CurvatureSegment(30.0),
        *turn(q, 40.0, 10.0),
        CurvatureSegment(45.0),
        *turn(q, 18.0, 8.0),
        CurvatureSegment(40.0),
    ])
