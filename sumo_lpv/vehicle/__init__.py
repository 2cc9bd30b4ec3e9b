"""Vehicle parameters and the nonlinear dynamic bicycle plant."""

from sumo_lpv.vehicle.model import BicyclePlant, VehicleState, derivatives
from sumo_lpv.vehicle.params import VehicleParams

__all__ = ["BicyclePlant", "VehicleParams", "VehicleState", "derivatives"]
