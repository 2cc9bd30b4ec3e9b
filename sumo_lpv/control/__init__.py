"""Controllers behind one interface: the LPV cascade and baselines."""

from sumo_lpv.control.base import Actuation, Controller, ReferencePoint
from sumo_lpv.control.cascade import LPVCascade

__all__ = ["Actuation", "Controller", "LPVCascade", "ReferencePoint"]
