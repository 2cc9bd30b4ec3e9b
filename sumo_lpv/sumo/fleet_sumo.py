"""What a fleet needs of SUMO beyond one ego's backend: who was inserted and who left in
the last step, and removing a vehicle that finished its route."""

from __future__ import annotations

from typing import Any

from sumo_lpv.sumo.backend import SumoBackend

REMOVE_ARRIVED = 2  # tc.REMOVE_ARRIVED: counted as an arrival (tripinfo written)


class FleetSumo:
    """Batched insertion and arrival lists of the running SUMO behind ``backend``."""

    def __init__(self, backend: SumoBackend) -> None:
        api = getattr(backend, "api", None)
        if api is None:
            raise TypeError("a fleet needs a libsumo or traci backend (ApiBackend)")
        self.api: Any = api
        self.backend = backend

    def present(self) -> list[str]:
        """Every vehicle in the network now."""
        return list(self.api.vehicle.getIDList())

    def departed(self) -> list[str]:
        """Vehicles SUMO inserted in the last step."""
        return list(self.api.simulation.getDepartedIDList())

    def arrived(self) -> list[str]:
        """Vehicles that arrived or were removed in the last step."""
        return list(self.api.simulation.getArrivedIDList())

    def speed(self, vehicle_id: str) -> float:
        return float(self.api.vehicle.getSpeed(vehicle_id))

    def lane_on(self, vehicle_id: str, edge: str) -> int | None:
        """The index of the lane of ``edge`` SUMO has the vehicle on (None: not on it)."""
        if self.api.vehicle.getRoadID(vehicle_id) != edge:
            return None
        return int(self.api.vehicle.getLaneIndex(vehicle_id))

    def remove(self, vehicle_id: str) -> None:
        """Take a vehicle out as arrived (its trip ends now)."""
        self.api.vehicle.remove(vehicle_id, REMOVE_ARRIVED)
        self.backend.refresh()
