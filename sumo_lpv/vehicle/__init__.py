"""Vehicle parameters and the nonlinear dynamic bicycle plant."""

from sumo_lpv.vehicle.model import BicyclePlant, VehicleState, derivatives
from sumo_lpv.vehicle.params import BodyGeometry, VehicleParams

__all__ = ["BicyclePlant", "BodyGeometry", "VehicleParams", "VehicleState", "derivatives"]
