"""The fleet's compiled inner loop against the single ego's."""

from __future__ import annotations

import copy

import numpy as np

from sumo_lpv.config import PlannerConfig
from sumo_lpv.control.cascade import LPVCascade
from sumo_lpv.ego import planner_limits
from sumo_lpv.fleet_loop import FleetLoop, cascade_loop
from sumo_lpv.inner_loop import InnerLoop
from sumo_lpv.planning.local_planner import LocalPlanner, Traffic
from sumo_lpv.planning.reference_path import ReferencePath
from sumo_lpv.planning.slip import SteadySlip
from sumo_lpv.planning.synthetic import paper_circuit
from sumo_lpv.vehicle import BicyclePlant, VehicleState

STEPS = 10


def _path(first: int, last: int) -> ReferencePath:
    c = paper_circuit()
    n = last - first
    return ReferencePath(np.column_stack([c.x[first:last], c.y[first:last]]),
                         np.full(n, 8.33), ("e",) * n, (0,) * n)


def _vehicle(controller: LPVCascade, path: ReferencePath) -> InnerLoop:
    planner = LocalPlanner(path, planner_limits(PlannerConfig()),
                           SteadySlip.of(controller.params), controller.sample_time_s)
    x, y, heading, _, _ = path.path.at(0.0)
    plant = BicyclePlant(controller.params, VehicleState(x, y, heading))
    return InnerLoop(planner, controller, plant, STEPS)


def test_fleet_step_gives_the_single_ego_loop_numbers():
    """Three vehicles on different paths advanced by one FleetLoop, each equal to its twin
    run by a single-ego InnerLoop (1e-9), with one vehicle leaving, another joining later
    into its slot, and the slots growing (from one)."""
    n = len(paper_circuit().s)
    paths = [_path(0, n // 2), _path(n // 4, 3 * n // 4), _path(n // 8, n // 2)]
    traffic = Traffic(leader_gap=60.0, leader_speed=4.0)
    template = LPVCascade()
    singles = [_vehicle(copy.deepcopy(template), p) for p in paths]
    twins = [_vehicle(copy.deepcopy(template), p) for p in paths]
    fleet = FleetLoop(STEPS, slots=1)
    slots: list[int | None] = [fleet.add(cascade_loop(twins[0])),
                               fleet.add(cascade_loop(twins[1])), None]
    s_single, s_fleet = [0.0] * 3, [0.0] * 3
    for step in range(300):  # 30 s: starts, follows the leader, curves
        if step == 100:
            fleet.remove(slots[1])  # type: ignore[arg-type]
            slots[1] = None
        if step == 150:
            slots[2] = fleet.add(cascade_loop(twins[2]))
            assert slots[2] == 1  # the free slot again
        live = [i for i in range(3) if slots[i] is not None]
        for i in live:
            single, twin = singles[i], twins[i]
            single.planner.update(s_single[i], float(single.plant.x[3]), traffic)
            single.run(STEPS)
            twin.planner.update(s_fleet[i], float(twin.plant.x[3]), traffic)
        fleet.run()
        for i in live:
            single, twin = singles[i], twins[i]
            np.testing.assert_allclose(twin.log, single.log, rtol=0, atol=1e-9)
            np.testing.assert_allclose(twin.plant.x, single.plant.x, rtol=0, atol=1e-9)
            s_single[i] = paths[i].project(single.plant.x[0], single.plant.x[1], s_single[i])
            s_fleet[i] = paths[i].project(twin.plant.x[0], twin.plant.x[1], s_fleet[i])
    assert singles[0].plant.x[3] > 3.0 and singles[2].plant.x[3] > 1.0  # they drove
