"""The inner loops of a whole fleet of LPV-driven vehicles, advanced in one compiled call.

Every fleet vehicle has a slot holding its ``CascadeLoop`` (the single ego's bundle: its
plant state, reference car, path, cascade, sensors and actuators, log), built on the
arrays its own plant, planner and controller own. ``drive_fleet`` runs
``inner_loop.drive_cascade`` for every active slot in one compiled call, so each vehicle
of the fleet gets exactly the numbers the single ego's loop gives, and nothing is copied
between Python and the loop per step.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numba import njit
from numba.typed import List

from sumo_lpv.inner_loop import CascadeLoop, InnerLoop, drive_cascade
from sumo_lpv.jit import bind


@njit(cache=True)
def drive_fleet(loops, active, distance, steps):
    """``steps`` inner samples of every active slot of ``loops`` (``drive_cascade``);
    ``distance[i]``: m driven by slot i in this call."""
    for i in range(len(loops)):
        if active[i]:
            distance[i] = drive_cascade(loops[i], steps)


def cascade_loop(inner: InnerLoop) -> CascadeLoop:
    """The compiled loop's bundle of an ``InnerLoop`` with an LPV cascade (as it binds)."""
    planner, plant, controller = inner.planner, inner.plant, inner.controller
    path = planner.path.path
    return CascadeLoop(plant.x, plant.constants, plant.substeps, planner.car, planner.target,
                       path.s, path.table, planner.slip, planner.limits.speed,
                       controller.parts, inner.io,  # type: ignore[attr-defined]
                       controller.sample_time_s, inner.log)


class FleetLoop:
    """Slots of fleet vehicles and the one compiled call that advances them all."""

    def __init__(self, steps: int, slots: int = 4) -> None:
        """``steps``: inner samples per call; ``slots``: the room to start with (it grows)."""
        self.steps = steps
        self.loops: List | None = None  # typed when the first vehicle comes
        self.active = np.zeros(slots, dtype=np.bool_)
        self.distance = np.zeros(slots)  # m driven by each slot in the last call
        self._call: Callable[[int], None] | None = None

    def add(self, loop: CascadeLoop) -> int:
        """A new slot driving ``loop``; returns the slot."""
        if self.loops is None:
            self.loops = List([loop])
            slot = 0
        else:
            free = np.flatnonzero(~self.active[:len(self.loops)])
            if len(free):
                slot = int(free[0])
                self.loops[slot] = loop
            else:
                slot = len(self.loops)
                self.loops.append(loop)
        if slot >= len(self.active):
            self.active = np.concatenate((self.active, np.zeros_like(self.active)))
            self.distance = np.concatenate((self.distance, np.zeros_like(self.distance)))
            self._call = None
        self.active[slot] = True
        self.distance[slot] = 0.0
        return slot

    def remove(self, slot: int) -> None:
        self.active[slot] = False

    def run(self) -> None:
        """One call: ``steps`` inner samples of every active slot."""
        if self.loops is None:
            return
        if self._call is None:
            self._call = bind(drive_fleet, self.loops, self.active, self.distance,
                              per_call=(0,))
        self._call(self.steps)
