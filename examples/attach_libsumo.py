"""Attach the LPV controller to a vehicle of your own libsumo loop.

    python examples/attach_libsumo.py

Runs the 3-lane grid of networks/barcelona_grid with one vehicle of ours and prints how
it went. The same works with ``import traci`` (and sumo-gui).
"""

from pathlib import Path

import libsumo

import sumo_lpv
from sumo_lpv.sumo.binaries import binary

NET = Path(__file__).resolve().parents[1] / "networks" / "barcelona_grid" / "barcelona_grid.net.xml"

libsumo.start([str(binary("sumo")), "-n", str(NET), "--step-length", "0.1", "--no-step-log"])
libsumo.route.add("mine", ["C2n0", "C2n1", "C2n2", "C2n3", "C2n4", "R4e2", "R4e3", "R4e4"])
libsumo.vehicle.add("veh0", "mine", depart="now")
libsumo.simulationStep()  # veh0 is inserted
ego = sumo_lpv.attach(libsumo, "veh0")
while not ego.finished and libsumo.simulation.getTime() < 300:
    libsumo.simulationStep()
    ego.step()
print(f"veh0 reached the end of its route: {ego.finished} at t = "
      f"{libsumo.simulation.getTime():.1f} s, speed {ego.driver.plant.state.speed:.2f} m/s")
libsumo.simulationStep()  # the last placement taken: see sumo_lpv.plugin
libsumo.close()
