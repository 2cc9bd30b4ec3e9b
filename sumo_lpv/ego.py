"""One automated vehicle in a running SUMO simulation, driven by a controller.

``EgoDriver.step()`` runs once per SUMO step (0.1 s), after ``simulationStep()``: it reads the
ego's surroundings from the backend, replans the references, runs the inner loop
(controller + plant, 10 x 0.01 s) and places the ego where the plant is, with the plant's
speed, so the other vehicles react to it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sumo_lpv.config import PlannerConfig
from sumo_lpv.control.base import Controller, body_frame_errors
from sumo_lpv.planning.local_planner import LocalPlanner, PlannerLimits, Traffic
from sumo_lpv.planning.reference_path import ReferencePath
from sumo_lpv.planning.slip import SteadySlip
from sumo_lpv.planning.speed_profile import SpeedLimits
from sumo_lpv.vehicle import BicyclePlant, BodyGeometry, VehicleParams, VehicleState

LANE_CHANGE_LOOK_AHEAD = 40.0  # m: watch the target lane this far before a lane change
MAX_CURVATURE_SHARE = 0.7  # of the curvature at full steering, for the reference path
COMPLETION_DISTANCE = 5.0  # m from the end of the route, standing
OFF_LANE = 1.6  # m from a lane's centre: half a lane


def planner_limits(p: PlannerConfig) -> PlannerLimits:
    speed = SpeedLimits(max_speed=p.max_speed, max_lateral_accel=p.max_lateral_accel,
                        max_accel=p.max_accel, max_decel=p.max_decel, max_jerk=p.max_jerk)
    return PlannerLimits(speed=speed, emergency_decel=p.emergency_decel, min_gap=p.min_gap,
                         time_headway=p.time_headway, stop_line_margin=p.stop_line_margin,
                         horizon=p.horizon)


def reference_path(net, route: list[str], params: VehicleParams,
                   planner: PlannerConfig) -> ReferencePath:
    """The ego's centre-line, smoothed, never sharper than its steering allows."""
    from sumo_lpv.sumo.network import route_centerline

    centre = route_centerline(net, route)
    return ReferencePath(centre.points, centre.speed_limits, centre.edges, centre.lanes,
                         centre.junctions, smoothing=planner.curvature_smoothing / 2,
                         max_curvature=MAX_CURVATURE_SHARE * math.tan(params.max_steer)
                         / params.wheelbase)


@dataclass(frozen=True)
class StepRecord:
    """What one SUMO step of the ego produced (for logs and counters)."""

    rows: list[tuple]  # trajectory rows (one, or one per inner step)
    distance: float  # m driven in this step
    passed_red: bool  # crossed a stop line that showed red at the last look
    off_lane: bool  # SUMO sees the ego more than OFF_LANE m beside its lane's centre


class EgoDriver:
    """Drives vehicle ``vehicle_id`` along ``path`` with ``controller`` through a backend."""

    def __init__(self, backend, vehicle_id: str, path: ReferencePath, controller: Controller,
                 params: VehicleParams, planner: PlannerConfig,
                 body: BodyGeometry | None = None, log_inner: bool = False) -> None:
        self.backend = backend
        self.vehicle_id = vehicle_id
        self.path = path
        self.controller = controller
        self.params = params
        self.planner_config = planner
        self.front = (body or BodyGeometry()).cog_to_front(params)
        self.log_inner = log_inner
        self.plant: BicyclePlant | None = None
        self.planner: LocalPlanner | None = None
        self.s = 0.0
        self._sur = None
        self._change_side = 0

    @property
    def started(self) -> bool:
        return self.plant is not None

    def start(self) -> None:
        """Take control of the (inserted) vehicle where SUMO put it, standing."""
        self.backend.take_control(self.vehicle_id)
        self.controller.follow(self.path.path)
        x, y, _, _ = self.backend.pose(self.vehicle_id)
        self.s = self.path.project(x, y, 0.0, window=50.0)
        px, py, heading, _, _ = self.path.path.at(self.s)
        self.plant = BicyclePlant(self.params, VehicleState(px, py, heading, 0.0, 0.0, 0.0))
        self.controller.reset(self.plant.state)
        self.planner = LocalPlanner(self.path, planner_limits(self.planner_config),
                                    SteadySlip.of(self.params),
                                    self.controller.sample_time_s, s0=self.s)

    @property
    def finished(self) -> bool:
        """Standing at the end of its route."""
        return (self.started and self.s >= self.path.length - COMPLETION_DISTANCE
                and self.plant.state.speed < 0.05)

    def step(self, sim_time: float, dt: float) -> StepRecord:
        """One SUMO step of ``dt`` s from ``sim_time``; call it before stepping SUMO."""
        if not self.started:
            self.start()
        backend, path, plant, cfg = self.backend, self.path, self.plant, self.planner_config
        sur = backend.surroundings(self.vehicle_id, cfg.horizon, self._change_side)
        tls = sur.next_tls
        if tls is not None and path.junction_at(self.s + self.front) == tls.tls_id:
            tls = None  # past its stop line, inside its junction: clear it, do not stop
        light_distance = float("inf")
        if tls is not None:
            # the stop line where the path enters the junction, on the path's own arc length
            # (SUMO's distance uses lane lengths, which differ from the shapes)
            line = path.junction_entry(tls.tls_id, self.s)
            light_distance = tls.distance if line is None else line - self.s - self.front
        self.planner.update(self.s, plant.state.speed, Traffic(
            leader_gap=sur.leader_gap, leader_speed=sur.leader_speed,
            light_distance=light_distance, light_state=tls.state if tls else "",
            light_id=tls.tls_id if tls else "", side_gap=sur.side_gap,
            side_speed=sur.side_speed, yield_distance=sur.yield_distance))
        h = self.controller.sample_time_s
        inner = round(dt / h)
        rows, distance = [], 0.0
        for k in range(inner):
            ref = self.planner.step()
            force, steer = self.controller.step(plant.state, ref)
            before = plant.state
            if self.log_inner or k == 0:
                rows.append(_row(sim_time + k * h, before, force, steer, ref, sur, tls))
            plant.step(force, steer, h)
            distance += math.hypot(plant.state.x - before.x, plant.state.y - before.y)
        self.s = path.project(plant.state.x, plant.state.y, self.s)
        self._change_side = self._side_of_lane_change(sur.edge, sur.lane_index)
        edge, lane = path.label(self.s)
        st = plant.state
        backend.place(self.vehicle_id, st.x, st.y, st.yaw, st.speed, edge, lane)
        passed_red = self._ran_red(sur.next_tls)
        self._sur = sur
        off_lane = abs(sur.lateral_offset) > OFF_LANE and not sur.edge.startswith(":")
        return StepRecord(rows, distance, passed_red, off_lane)

    def _ran_red(self, tls) -> bool:
        return self._sur is not None and ran_red(self.backend, self._sur.next_tls, tls)

    def _side_of_lane_change(self, edge: str, lane: int) -> int:
        """+1 / -1 when the path leads to the left / right of SUMO's current ``lane`` of
        ``edge`` within the look-ahead (a lane change is coming or under way), else 0.
        Never inside junctions: parallel junction lanes are not lane changes."""
        if edge.startswith(":"):
            return 0
        for ahead in (0.0, LANE_CHANGE_LOOK_AHEAD):
            ahead_edge, ahead_lane = self.path.label(self.s + ahead)
            if ahead_edge == edge and ahead_lane != lane:
                return 1 if ahead_lane > lane else -1
        return 0


def _passed(before, now) -> bool:
    """The light seen before is no longer the next one: its stop line was crossed. (Only
    the light's ID counts: a lane change before the line changes the link index.)"""
    return before is not None and (now is None or now.tls_id != before.tls_id)


def ran_red(backend, before, now) -> bool:
    """The stop line of ``before`` was crossed during the last step while its link was
    red both at the last look and now (a car that starts as it turns green is not counted)."""
    return (_passed(before, now) and before.state in "rR" and before.distance < 15.0
            and backend.link_state(before.tls_id, before.link_index) in "rR")


def _row(t, st, force, steer, ref, sur, tls) -> tuple:
    x_e, y_e, yaw_e = body_frame_errors(st.x, st.y, st.yaw, ref)
    return (t, st.x, st.y, st.yaw, st.speed, st.slip, st.yaw_rate, force, steer, ref.x, ref.y,
            ref.yaw, ref.speed, ref.yaw_rate, x_e, y_e, yaw_e, sur.edge, sur.lane_index,
            sur.leader_id, sur.leader_gap, tls.state if tls else "")


class SumoDrivenEgo:
    """The baseline "sumo": SUMO's own driver model drives the ego on the same route (no
    plant, no moveToXY); the planner runs alongside, so the same references and errors are
    logged. Force and steering are not known (logged empty)."""

    def __init__(self, backend, vehicle_id: str, path: ReferencePath, params: VehicleParams,
                 planner: PlannerConfig, body: BodyGeometry | None = None) -> None:
        self.backend = backend
        self.vehicle_id = vehicle_id
        self.path = path
        self.params = params
        self.planner_config = planner
        self.front = (body or BodyGeometry()).cog_to_front(params)
        self.planner: LocalPlanner | None = None
        self.s = 0.0
        self.speed = 0.0
        self._yaw = None
        self._sur = None

    @property
    def finished(self) -> bool:
        return self.planner is not None and self.s >= self.path.length - COMPLETION_DISTANCE \
            and self.speed < 0.05

    def _ran_red(self, tls) -> bool:
        return self._sur is not None and ran_red(self.backend, self._sur.next_tls, tls)

    def step(self, sim_time: float, dt: float) -> StepRecord:
        x, y, yaw, speed = self.backend.pose(self.vehicle_id)
        if self.planner is None:
            self.s = self.path.project(x, y, 0.0, window=50.0)
            self.planner = LocalPlanner(self.path, planner_limits(self.planner_config),
                                        SteadySlip.of(self.params), dt / 10, s0=self.s)
        previous = self.s
        self.s = self.path.project(x, y, self.s)
        yaw_rate = 0.0 if self._yaw is None else math.remainder(yaw - self._yaw, 2 * math.pi) / dt
        self._yaw = yaw
        self.speed = speed
        sur = self.backend.surroundings(self.vehicle_id, self.planner_config.horizon)
        tls = sur.next_tls
        self.planner.update(self.s, speed, Traffic(
            leader_gap=sur.leader_gap, leader_speed=sur.leader_speed,
            light_distance=tls.distance if tls else float("inf"),
            light_state=tls.state if tls else "", light_id=tls.tls_id if tls else ""))
        ref = self.planner.step()
        for _ in range(9):
            self.planner.step()
        state = VehicleState(x, y, yaw, speed, 0.0, yaw_rate)
        row = _row(sim_time, state, float("nan"), float("nan"), ref, sur, tls)
        passed_red = self._ran_red(sur.next_tls)
        self._sur = sur
        off_lane = abs(sur.lateral_offset) > OFF_LANE and not sur.edge.startswith(":")
        return StepRecord([row], max(self.s - previous, 0.0), passed_red, off_lane)
