"""Attach the LPV controller to a vehicle of your own TraCI / libsumo loop.

    import libsumo  # or traci
    import sumo_lpv

    libsumo.start(["sumo", "-c", "my.sumocfg"])
    ... step until "veh0" is in the network ...
    ego = sumo_lpv.attach(libsumo, "veh0")
    while libsumo.simulation.getMinExpectedNumber() > 0 and not ego.finished:
        libsumo.simulationStep()
        ego.step()

``ego.step()`` reads the vehicle's surroundings, plans, runs the cascade and the plant for
one SUMO step and places the vehicle (moveToXY) for the next one. With traci the same
object can run as a ``traci.StepListener``: ``traci.addStepListener(ego.listener())``.
libsumo closed with that placement pending (no step after the last ``ego.step()``) never
put a car of the same ID on a lane in the next simulation of the process (libsumo 1.28).
"""

from __future__ import annotations

from pathlib import Path
from types import ModuleType
from typing import Any

from sumo_lpv.config import PlannerConfig
from sumo_lpv.control.base import Controller
from sumo_lpv.ego import EgoDriver, StepRecord, reference_path
from sumo_lpv.vehicle import BodyGeometry


class AttachedEgo:
    """A vehicle of a running simulation, driven by a controller (the LPV cascade)."""

    def __init__(self, api: ModuleType, vehicle_id: str, planner: PlannerConfig | None = None,
                 controller: Controller | None = None, net_file: str | Path | None = None
                 ) -> None:
        from sumo_lpv.control.cascade import LPVCascade
        from sumo_lpv.sumo.backend import ApiBackend
        from sumo_lpv.sumo.network import read_net

        driven: Controller = controller or LPVCascade()
        params, body = driven.params, BodyGeometry()
        self.backend = ApiBackend(api, cog_to_front=body.cog_to_front(params))
        if not self.backend.has_vehicle(vehicle_id):
            raise ValueError(f"vehicle {vehicle_id!r} is not in the network (yet)")
        net = read_net(Path(net_file or self.backend.network_file()).resolve())
        planner = planner or PlannerConfig()
        path = reference_path(net, self.backend.route(vehicle_id), params, planner)
        self.driver = EgoDriver(self.backend, vehicle_id, path, driven, params, planner, body,
                                net=net)
        self.last: StepRecord | None = None

    @property
    def finished(self) -> bool:
        """Standing at the end of its route."""
        return self.driver.finished

    def step(self) -> StepRecord:
        """Call once after every ``simulationStep()``."""
        self.backend.refresh()
        self.last = self.driver.step(self.backend.time(), self.backend.step_length())
        return self.last

    def listener(self) -> Any:
        """This ego as a ``traci.StepListener`` (traci only)."""
        import traci

        ego = self

        class Listener(traci.StepListener):
            def step(self, t=0):
                ego.step()
                return True

        return Listener()


def attach(api: ModuleType, vehicle_id: str, planner: PlannerConfig | None = None,
           controller: Controller | None = None,
           net_file: str | Path | None = None) -> AttachedEgo:
    """Drive ``vehicle_id`` of the running simulation ``api`` (traci or libsumo)."""
    return AttachedEgo(api, vehicle_id, planner, controller, net_file)
