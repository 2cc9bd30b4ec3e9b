"""Route -> continuous centre-line -> references (pose, speed, yaw rate)."""

from sumo_lpv.planning.path import ArcPath
from sumo_lpv.planning.trajectory import Trajectory

__all__ = ["ArcPath", "Trajectory"]
