"""SUMO's conventions, converted in exactly one place.

SUMO angles are navigation degrees: 0 = north, clockwise. Inside sumo-lpv yaw is in
radians, counter-clockwise from the world x axis (east). SUMO positions a vehicle by its
front bumper; the plant's state is at the CoG. Signal states are SUMO's letters.
"""

from __future__ import annotations

import math

# SUMO link states that close a link: red, amber, red-amber (a car stops for them if it can)
STOP_STATES = "rRyYu"
# SUMO link states of amber (a car may go on through them when it cannot stop in time)
AMBER_STATES = "yY"


def yaw_to_sumo_angle(yaw: float) -> float:
    """Yaw [rad, CCW from east] -> SUMO angle [deg, CW from north] in [0, 360)."""
    return (90.0 - math.degrees(yaw)) % 360.0


def sumo_angle_to_yaw(angle: float) -> float:
    """SUMO angle [deg, CW from north] -> yaw [rad, CCW from east] in [-pi, pi)."""
    return (math.radians(90.0 - angle) + math.pi) % (2.0 * math.pi) - math.pi


def cog_to_front_bumper(x: float, y: float, yaw: float, offset: float) -> tuple[float, float]:
    """Front-bumper position of a car whose CoG is at (x, y), ``offset`` m ahead of it."""
    return x + offset * math.cos(yaw), y + offset * math.sin(yaw)


def front_bumper_to_cog(x: float, y: float, yaw: float, offset: float) -> tuple[float, float]:
    """CoG of a car whose front bumper is at (x, y)."""
    return x - offset * math.cos(yaw), y - offset * math.sin(yaw)
