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
    """Slots of fleet vehicles and the one compiled call that advances them all.

    The slots live in a numba typed List that only cached compiled code touches
    (``new_loops``, ``put_loop``): the typed List's own Python methods compile their
    machine code in every process and are not cached (about 15 s on a loaded 2-core
    machine for the first vehicles of a fleet)."""

    def __init__(self, steps: int, slots: int = 4) -> None:
        """``steps``: inner samples per call; ``slots``: the room to start with (it grows)."""
        self.steps = steps
        self.loops: List | None = None  # typed when the first vehicle comes
        self.size = 0  # slots in ``loops``
        self.active = np.zeros(slots, dtype=np.bool_)
        self.distance = np.zeros(slots)  # m driven by each slot in the last call
        self._call: Callable[[int], None] | None = None

    def add(self, loop: CascadeLoop) -> int:
        """A new slot driving ``loop``; returns the slot."""
        free = np.flatnonzero(~self.active[:self.size])
        slot = int(free[0]) if len(free) else self.size
        if self.loops is None:
            self.loops = new_loops(loop)
        else:
            put_loop(self.loops, slot, loop)
        self.size = max(self.size, slot + 1)
        if slot >= len(self.active):
            self.active = np.concatenate((self.active, np.zeros_like(self.active)))
            self.distance = np.concatenate((self.distance, np.zeros_like(self.distance)))
            self._call = None
        self.active[slot] = True
        self.distance[slot] = 0.0
        return slot

    def replace(self, slot: int, loop: CascadeLoop) -> None:
        """Slot ``slot`` drives ``loop`` from now on (its vehicle's path was rebuilt)."""
        assert self.loops is not None and self.active[slot]
        put_loop(self.loops, slot, loop)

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


@njit(cache=True)
def new_loops(loop):
    """A typed List of one slot, ``loop``."""
    loops = List()
    loops.append(loop)
    return loops


@njit(cache=True)
def put_loop(loops, slot, loop):
    """``loop`` into ``slot`` of ``loops``: a free slot, or one more at the end."""
    if slot == len(loops):
        loops.append(loop)
    else:
        loops[slot] = loop
