"""One automated vehicle in a running SUMO simulation, driven by a controller.

``EgoDriver.step()`` runs once per SUMO step (0.1 s), after ``simulationStep()``: it reads the
ego's surroundings from the backend, replans the references, runs the inner loop
(controller + plant, 10 x 0.01 s) and places the ego where the plant is, with the plant's
speed, so the other vehicles react to it.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import NamedTuple

import numpy as np

from sumo_lpv.config import PlannerConfig
from sumo_lpv.control.base import Controller, body_frame_errors
from sumo_lpv.inner_loop import InnerLoop
from sumo_lpv.lane_change import (
    FULL_ROOM,
    SWING_OUT_ROOM,
    LanePlan,
    Own,
    queue_gap,
    queue_room,
    queued,
    slow_lane,
)
from sumo_lpv.planning import junction
from sumo_lpv.planning.local_planner import LocalPlanner, PlannerLimits, Traffic
from sumo_lpv.planning.path import nearest_on_polyline
from sumo_lpv.planning.progress import waiting_for
from sumo_lpv.planning.reference_path import ReferencePath, StopLine
from sumo_lpv.planning.slip import SteadySlip
from sumo_lpv.planning.speed_profile import SpeedLimits
from sumo_lpv.plant_io import Robustness, plant_io, reset_io
from sumo_lpv.sumo.backend import SumoBackend, Surroundings
from sumo_lpv.sumo.conventions import AMBER_STATES, STOP_STATES
from sumo_lpv.sumo.network import LaneBeside, lanes_beside
from sumo_lpv.vehicle import BicyclePlant, BodyGeometry, VehicleParams, VehicleState

LANE_CHANGE_LOOK_AHEAD = 40.0  # m: watch the target lane this far before a lane change
MAX_CURVATURE_SHARE = 0.7  # of the curvature at full steering, for the reference path
SHARP_TOLERANCE = 1.1  # a path left sharper than this times its limit cannot be driven
COMPLETION_DISTANCE = 5.0  # m from the end of the route, standing
END_MARGIN = 0.5  # m, front bumper to the end of the route where the ego stops
OFF_LANE = 1.6  # m from a lane's centre: half a lane
SWING_OUT_DECEL_SHARE = 0.5  # of max_decel: the braking that keeps a swing-out room


def planner_limits(p: PlannerConfig, front: float = 0.0) -> PlannerLimits:
    """The planner's limits; the route ends with the front bumper (``front`` m ahead of
    the CoG) END_MARGIN m before the end of the last lane, still on it."""
    speed = SpeedLimits(max_speed=p.max_speed, max_lateral_accel=p.max_lateral_accel,
                        max_accel=p.max_accel, max_decel=p.max_decel, max_jerk=p.max_jerk,
                        emergency_jerk=p.emergency_jerk)
    return PlannerLimits(speed=speed, emergency_decel=p.emergency_decel, min_gap=p.min_gap,
                         time_headway=p.time_headway, stop_line_margin=p.stop_line_margin,
                         horizon=p.horizon, end_margin=front + END_MARGIN)


def reference_path(net, route: list[str], params: VehicleParams, planner: PlannerConfig,
                   vclass: str = "passenger", first_lane: int | None = None) -> ReferencePath:
    """The ego's centre-line over the lanes ``vclass`` may use (from ``first_lane`` of the
    first edge when given), smoothed, never sharper than its steering allows; RouteError
    (naming the edges) where no smoothing within the road makes a turn drivable (a
    turnaround on a road narrower than the turning circle)."""
    from sumo_lpv.sumo.network import RouteError, route_centerline

    centre = route_centerline(net, route, vclass, first_lane=first_lane)
    smoothing, limit = path_shaping(params, planner)
    path = ReferencePath(centre.points, centre.speed_limits, centre.edges, centre.lanes,
                         centre.signals, centre.lights, smoothing=smoothing,
                         max_curvature=limit, room=centre.room, in_junction=centre.in_junction)
    s, curvature = path.sharpest()
    if curvature > SHARP_TOLERANCE * limit:
        before, after = _edges_around(path, s)
        full = MAX_CURVATURE_SHARE / limit
        raise RouteError(f"edge '{before}' to '{after}': a turn of {1 / curvature:.1f} m "
                         f"radius, tighter than the {1 / limit:.1f} m the car keeps to "
                         f"({full:.1f} m at full steering), on a road too narrow to round "
                         f"it out")
    return path


def path_shaping(params: VehicleParams, planner: PlannerConfig) -> tuple[float, float]:
    """(smoothing [m], largest curvature [1/m]) of the ego's reference paths."""
    return (planner.curvature_smoothing / 2,
            MAX_CURVATURE_SHARE * math.tan(params.max_steer) / params.wheelbase)


def _edges_around(path: ReferencePath, s: float) -> tuple[str, str]:
    """The route edges (not junction lanes) just before and just after arc length ``s``."""
    step = 0.5
    before = after = path.label(s)[0]
    at = s
    while before.startswith(":") and at > 0.0:
        at -= step
        before = path.label(at)[0]
    at = s
    while after.startswith(":") and at < path.length:
        at += step
        after = path.label(at)[0]
    return before, after


class StepRecord(NamedTuple):
    """What one SUMO step of the ego produced (for logs and counters)."""

    rows: list[tuple]  # trajectory rows (one, or one per inner step)
    distance: float  # m driven in this step
    passed_red: bool  # crossed a stop line that showed red at the last look
    off_lane: bool  # SUMO sees the ego more than OFF_LANE m beside its lane's centre
    no_lane: bool  # SUMO has the ego on no lane (off the road: unseen by the traffic)
    lane_offset: float  # m, front bumper from the centre of the lane SUMO reports (0: none)
    waiting_for: str  # why it would wait if it stood (``progress.waiting_for``)
    edge: str = ""  # the edge SUMO reports the ego on ("" when none)


class Ego(ABC):
    """A vehicle that follows ``path`` in a running SUMO, and the books every kind of ego
    keeps: where it is on the path, the stop line ahead, red lights crossed, steps that
    SUMO sees it off its lane. ``step`` runs once per SUMO step."""

    def __init__(self, backend: SumoBackend, vehicle_id: str, path: ReferencePath,
                 params: VehicleParams, planner: PlannerConfig,
                 body: BodyGeometry | None = None) -> None:
        self.backend = backend
        self.vehicle_id = vehicle_id
        self.path = path
        self.params = params
        self.planner_config = planner
        body = body or BodyGeometry()
        self.front = body.cog_to_front(params)
        self.length = body.length(params)  # m
        self.width = body.width  # m
        self.junction_counts: junction.DecisionCounts | None = None  # where it decides
        self.planner: LocalPlanner | None = None
        self.s = 0.0  # m, arc length of the CoG on the path
        self.speed = 0.0  # m/s, as last placed or reported

    @property
    def finished(self) -> bool:
        """Standing at the end of its route."""
        return (self.planner is not None and self.s >= self.path.length - COMPLETION_DISTANCE
                and self.speed < 0.05)

    @abstractmethod
    def step(self, sim_time: float, dt: float) -> StepRecord:
        """One SUMO step of ``dt`` s from ``sim_time``."""

    def _new_planner(self, inner_sample_time: float) -> LocalPlanner:
        return LocalPlanner(self.path, planner_limits(self.planner_config, self.front),
                            SteadySlip.of(self.params), inner_sample_time, s0=self.s)

    def _signal(self) -> SignalAhead | None:
        return signal_ahead(self.backend, self.path, self.s + self.front,
                            self.planner_config.horizon)

    def placement_hint(self) -> tuple[str, int]:
        """The edge and lane index the path has the car on, for ``SumoBackend.place``
        (which decides how much of it to pass on to SUMO)."""
        return self.path.label(self.s)

    def _record(self, rows: list[tuple], distance: float, light: SignalAhead | None,
                sur: Surroundings, passed_red: bool, yield_distance: float = float("inf"),
                change_wait: float = float("inf")) -> StepRecord:
        """The step's record (``light``: the signal ahead seen at the step's start;
        ``passed_red``: from ``ran_red``; ``yield_distance``: m from the front bumper to
        where a junction or a planned lane change's wait stops it; ``change_wait``: that to
        the lane change's wait)."""
        no_lane = sur.lane_index < 0
        offset = 0.0 if no_lane else abs(sur.lateral_offset)
        off_lane = offset > OFF_LANE and not sur.edge.startswith(":")
        reason = waiting_for(sur.leader_gap, sur.leader_speed,
                             light.distance if light else float("inf"),
                             light.state if light else "", yield_distance, change_wait)
        return StepRecord(rows, distance, passed_red, off_lane, no_lane, offset, reason,
                          sur.edge)


def traffic_of(sur: Surroundings, light: SignalAhead | None,
               manoeuvres: bool = True) -> Traffic:
    """The planner's constraints from what SUMO reported and the signal ahead; without
    ``manoeuvres``, only the leader and the light (no lane-change constraint)."""
    side_gap, side_speed = (sur.side_gap, sur.side_speed) if manoeuvres else (math.inf, 0.0)
    if light is None:
        return Traffic(sur.leader_gap, sur.leader_speed, side_gap=side_gap,
                       side_speed=side_speed)
    return Traffic(sur.leader_gap, sur.leader_speed, light.distance, light.state,
                   light.line.signal, side_gap, side_speed,
                   light_amber_left=light.amber_left)


class EgoDriver(Ego):
    """Drives vehicle ``vehicle_id`` along ``path`` with ``controller`` and a plant."""

    # what ``plan`` saw for the step that ``place`` ends
    sur: Surroundings
    light: SignalAhead | None
    traffic: Traffic
    _wait: float  # m to a planned lane change's wait (``_change_wait``)

    def __init__(self, backend: SumoBackend, vehicle_id: str, path: ReferencePath,
                 controller: Controller, params: VehicleParams, planner: PlannerConfig,
                 body: BodyGeometry | None = None, log_inner: bool = False,
                 robustness: Robustness | None = None, seed: int = 1,
                 lanes: LanePlan | None = None, *, net) -> None:
        """``robustness``: the true plant, its sensors and actuators (default: the model,
        exact and immediate); ``seed`` seeds the sensor noise; ``lanes``: the lane plan
        that changes lane for speed (None: the path's lanes only); ``net``: the sumolib
        network SUMO runs (its junctions)."""
        super().__init__(backend, vehicle_id, path, params, planner, body)
        self.controller = controller
        self.log_inner = log_inner
        self.robustness = robustness or Robustness()
        self.seed = seed
        self.lanes = lanes
        self._change_side = 0
        # m, arc length of the front bumper's stop that keeps the room to swing out behind a
        # standing queue ahead on its lane (``_with_room``; inf: none)
        self._room_stop = math.inf
        self._net = net
        # the lanes beside a path (``_with_leader_beside``), worked out once per path
        self._beside: tuple[ReferencePath | None, list[LaneBeside]] = (None, [])
        self._lane_lines: dict[str, tuple[np.ndarray, np.ndarray, float] | None] = {}
        self.junction_counts = junction.DecisionCounts()
        self.junctions: JunctionsAhead | None = None

    @property
    def lane_changes(self) -> int:
        """Lane changes made for speed (``lane_change``)."""
        return self.lanes.chooser.changes if self.lanes is not None else 0

    @property
    def planned_lane_changes(self) -> int:
        """The lane plan's changes made where the gaps allowed (``LanePlan.pending``)."""
        return self.lanes.planned_changes if self.lanes is not None else 0

    def start(self, dt: float) -> tuple[LocalPlanner, BicyclePlant, InnerLoop]:
        """Take control of the (inserted) vehicle where SUMO put it, standing; SUMO steps
        ``dt`` s."""
        self.backend.take_control(self.vehicle_id)
        self.controller.follow(self.path.path)
        x, y, _, _ = self.backend.pose(self.vehicle_id)
        self.s = self.path.project(x, y, 0.0, window=50.0)
        px, py, heading, _, _ = self.path.path.at(self.s)
        start = VehicleState(px, py, heading, 0.0, 0.0, 0.0)
        self.plant = BicyclePlant(self.robustness.plant.apply(self.params), start)
        self.controller.reset(start)
        h = self.controller.sample_time_s
        io = plant_io(self.robustness, self.params, h)
        reset_io(io, start, self.seed)
        self.planner = self._new_planner(h)
        self.junctions = JunctionsAhead(self, self._net)
        self.inner = InnerLoop(self.planner, self.controller, self.plant, round(dt / h), io)
        return self.planner, self.plant, self.inner

    def step(self, sim_time: float, dt: float) -> StepRecord:
        """One SUMO step of ``dt`` s from ``sim_time``; call it before stepping SUMO."""
        if self.planner is None:
            self.start(dt)
        self.plan()
        inner = self.inner
        distance = inner.run(len(inner.log))
        sur, light = self.sur, self.light
        context = (sur.edge, sur.lane_index, sur.leader_id, sur.leader_gap,
                   light.state if light else "")
        if self.log_inner:
            h = self.controller.sample_time_s
            rows = [(sim_time + k * h, *values, *context)
                    for k, values in enumerate(inner.log.tolist())]
        else:
            rows = [(sim_time, *inner.log[0].tolist(), *context)]
        return self.place(sim_time, dt, distance, rows)

    def plan(self) -> None:
        """What SUMO reports around the car, the signal ahead and the planner's update for
        the coming step (kept in ``sur``, ``light`` and ``traffic`` for ``place``)."""
        sur = self.backend.surroundings(self.vehicle_id, self.planner_config.horizon,
                                        self._change_side, self._stops_in_lane())
        front = self.s + self.front
        if self.junctions is not None:
            sur = self.junctions.with_leader_in_junction(front, sur)
        sur = self._with_leader_beside(front, sur)
        self.sur, self.light = sur, self._signal()
        self._wait = self._change_wait(sur)
        self.traffic = self._traffic(sur, self.light, self._wait)
        self.planner.update(self.s, self.plant.x[3],  # type: ignore[union-attr]
                            self._with_room(self.traffic, sur, front))

    def _stops_in_lane(self) -> bool:
        """While a lane change is coming or under way: whether, braking now at
        ``max_decel``, the car would stand with its body within the lane SUMO had it on at
        the last step (its front bumper's path point there, m from that lane's centre line,
        plus half its width, within half the lane's width). Only then may a follower on the
        lane it changes to make it drop back (``SumoBackend.surroundings``): braked for one
        later, it crept on across as it slowed (the move follows the path, not the clock),
        stood with its body over the line, unseen on that lane, and drove on into that
        follower once the body was over it (penetration study, share 1.0, density 120, seed
        2: bg83 on C3s4 at 281.5 s, bg227 on Dne6 at 291.5 s); braked with the body already
        over the line, it stood in front of the follower as soon as SUMO had it on that
        lane (barcelona_grid, density 160, seed 2: TTC 0.68 s and 0.73 s)."""
        if not self._change_side:
            return True
        sur = self.sur
        lane = self._lane_line(f"{sur.edge}_{sur.lane_index}")
        if lane is None:
            return True
        speed = float(self.plant.x[3])
        stop = self.s + self.front + speed * speed / (2.0 * self.planner_config.max_decel)
        x, y = self.path.path.at(stop)[:2]
        off = float(nearest_on_polyline(np.array([x]), np.array([y]), lane[0], lane[1])[1][0])
        return off + 0.5 * self.width < lane[2]

    def _lane_line(self, lane_id: str) -> tuple[np.ndarray, np.ndarray, float] | None:
        """(x, y) of the lane's centre line [m] and its half width [m] (None: not a lane of
        the network the ego knows, or an internal one)."""
        if lane_id not in self._lane_lines:
            found = None
            if not lane_id.startswith(":"):
                try:
                    lane = self._net.getLane(lane_id)
                except (KeyError, IndexError, ValueError):
                    lane = None
                if lane is not None:
                    shape = np.asarray(lane.getShape(), dtype=float)
                    found = (shape[:, 0].copy(), shape[:, 1].copy(), 0.5 * lane.getWidth())
            self._lane_lines[lane_id] = found
        return self._lane_lines[lane_id]

    def _with_leader_beside(self, front: float, sur: Surroundings) -> Surroundings:
        """``sur`` with, as its leader, a nearer car within the horizon on a lane the front
        bumper (at arc length ``front`` [m]) comes onto out of a junction beside the lanes
        SUMO has the car on (``network.lanes_beside``): SUMO's leader is on those."""
        if self._beside[0] is not self.path:
            self._beside = (self.path, lanes_beside(self._net, self.path, self.front,
                                                    self.width))
        horizon = self.planner_config.horizon
        for lane in self._beside[1]:
            if lane.s_to < front or lane.s_from - front > horizon:
                continue
            for car in self.backend.lane_vehicles(lane.lane_id):
                head = lane.s_origin + lane.length - car.to_lane_end  # m, on the path
                rear = head - car.length
                gap = max(rear, lane.s_from) - front
                if (car.vehicle_id != self.vehicle_id and head >= lane.s_from
                        and rear <= lane.s_to and 0.0 < gap < sur.leader_gap):
                    sur = sur._replace(leader_id=car.vehicle_id, leader_gap=gap,
                                       leader_speed=car.speed)
        return sur

    def place(self, sim_time: float, dt: float, distance: float,
              rows: list[tuple] | None = None) -> StepRecord:
        """Put the car where its plant is once the inner loop has driven ``distance`` m
        of the step of ``dt`` s from ``sim_time`` planned by ``plan``; then the lane plan's
        next change, and the step's record (with the trajectory ``rows``)."""
        sur, light, traffic = self.sur, self.light, self.traffic
        front = self.s + self.front  # where it was planned from
        x, y, yaw, speed = self.plant.x[:4].tolist()
        self.s = s = self.path.project(x, y, self.s)
        self.speed = speed
        edge, lane = self.path.label(s)
        self._change_side = self._side_of_lane_change(sur.edge, sur.lane_index, edge, lane)
        self.backend.place(self.vehicle_id, x, y, yaw, speed, *self.placement_hint())
        if self.lanes is not None:
            path = self.path
            self._change_lane(sim_time + dt, sur, light, traffic.yield_distance, edge, lane,
                              front)
            side = self._change_side if self.path is path else self._side_of_lane_change(
                sur.edge, sur.lane_index, *self.path.label(s))
            waiting = 0 if side else self.lanes.waiting_side(self.path, sur.edge,
                                                             sur.lane_index, s)
            # at once: for the cars placed next
            self.backend.indicate(self.vehicle_id, side or waiting, bool(waiting))
        return self._record(rows or [], distance, light, sur,
                            ran_red(self.backend, light, s + self.front),
                            traffic.yield_distance, self._wait)

    def _with_room(self, traffic: Traffic, sur: Surroundings, front: float) -> Traffic:
        """``traffic`` for the planner where the ego keeps the room to swing out
        (``LanePlan.keeps_room``; the front bumper at arc length ``front`` [m]): that much
        more gap to a slow leader (``_swing_out_room``), and a stop SWING_OUT_ROOM behind
        where it would stand in a standing queue further ahead (``_room_stop``; seen from
        where it can still stop there gently, ``lane_change.queued``)."""
        if self.lanes is None or not self.lanes.keeps_room(sur.edge, sur.lane_index):
            return traffic
        margin = self.planner_config.stop_line_margin
        traffic = traffic._replace(leader_gap=sur.leader_gap - self._swing_out_room(sur))
        room_stop = self._room_stop - front + margin
        if room_stop < traffic.yield_distance:
            return traffic._replace(yield_distance=room_stop, yield_tolerance=0.0,
                                    yield_wait_only=False)
        return traffic

    def _swing_out_room(self, sur: Surroundings) -> float:
        """The room [m] to keep, beyond the usual gap, behind a slow leader to pull out from
        a standstill (``SWING_OUT_ROOM``), as far as a gentle stop (SWING_OUT_DECEL_SHARE of
        the braking limit) still keeps it: asked for all at once close behind the leader,
        it put the stop behind the reference car, which then stood at once (barcelona,
        density 120, seed 4: 3.8 -> 0 m/s in one step)."""
        p = self.planner_config
        braking = self.speed * self.speed / (2.0 * SWING_OUT_DECEL_SHARE * p.max_decel)
        return min(SWING_OUT_ROOM, max(sur.leader_gap - p.min_gap - braking, 0.0))

    def _traffic(self, sur: Surroundings, light: SignalAhead | None,
                 change_wait: float) -> Traffic:
        """``traffic_of`` with the stop the junctions ahead ask for, or the place to wait
        for a planned lane change's gap (``change_wait``, from ``_change_wait``), the nearer
        (the planner stops ``stop_line_margin`` before it: given that much further, the
        front bumper stops at the stop itself); a junction's stop with its STOP_TOLERANCE
        (``junction.can_stop``), a lane change's wait without one and as a stop the car
        only waits at (``Traffic.yield_wait_only``)."""
        traffic = traffic_of(sur, light)
        front = self.s + self.front
        stop = math.inf
        if self.junctions is not None:
            stop = self.junctions.stop_at(front, float(self.plant.x[3]), sur)
        at_junction = stop - front + self.planner_config.stop_line_margin
        if at_junction < change_wait:
            return traffic._replace(yield_distance=at_junction,
                                    yield_tolerance=junction.STOP_TOLERANCE)
        return traffic._replace(yield_distance=change_wait, yield_wait_only=True)

    def _change_wait(self, sur: Surroundings) -> float:
        """Metres from the front bumper to where the ego waits for a planned lane change's
        gap (``LanePlan.wait_at``), plus ``stop_line_margin`` as for ``_traffic``'s stops
        (inf: none)."""
        if self.lanes is None:
            return math.inf
        p = self.planner_config
        return (self.lanes.wait_at(self.path, self.s, p.horizon, sur.edge, sur.lane_index)
                - self.s + p.stop_line_margin)

    def _change_lane(self, now: float, sur: Surroundings, light: SignalAhead | None,
                     yield_distance: float, path_edge: str, path_lane: int,
                     front: float) -> None:
        """Change lane when the lane plan says so (``lane_change``): for a planned change
        it waits for, or for speed only on the path's own lane (no change under way); the
        path rebuilt from where the reference car is, the planner, the inner loop and the
        controller kept. Also sets ``_room_stop`` (``front`` [m]: the arc length of the
        front bumper where ``sur`` saw it)."""
        assert self.lanes is not None and self.planner is not None
        self._room_stop = math.inf
        s_ref = max(float(self.planner.car[0]), self.s)
        planned = self.lanes.pending(self.path, sur.edge, sur.lane_index, s_ref)
        if sur.edge.startswith(":") or (
                planned is None and (sur.edge, sur.lane_index) != (path_edge, path_lane)):
            return
        limit = float(self.path.speed_limits[min(int(np.searchsorted(self.path.path.s, s_ref)),
                                                 len(self.path.speed_limits) - 1)])
        full, queue = self._queues(sur.edge, sur.lane_index)
        own = Own(self.speed, limit, sur.leader_gap, sur.leader_speed,
                  min(light.distance if light else math.inf, yield_distance),
                  self.planner_config.min_gap, queue_gap=queue,
                  accel=self.planner_config.max_accel)
        if queued(own):
            self._room_stop = front + queue - own.min_gap - SWING_OUT_ROOM
        lanes = []
        if planned is not None or slow_lane(own) or sur.lane_index in full:
            lanes = self.backend.neighbour_lanes(  # for a planned change, each lane it crosses
                self.vehicle_id, len(planned.crossed()) if planned is not None else 1)
        path = self.lanes.change(now, self.path, s_ref, own, lanes, sur.edge, sur.lane_index,
                                 full)
        if path is not None:
            self.follow(path)

    def follow(self, path: ReferencePath) -> None:
        """Drive along ``path`` from now on (rebuilt by a lane change from where the
        reference car is): the planner, the inner loop, the controller and the junctions
        ahead follow it; their states are kept."""
        assert self.planner is not None
        self.path = path
        self.planner.follow(path)
        self.inner.follow()
        self.controller.follow(path.path)
        if self.junctions is not None:
            self.junctions.follow()

    def _queues(self, edge: str, lane: int) -> tuple[frozenset[int], float]:
        """The lanes of ``edge`` (the ego on ``lane``) whose continuation on the next route
        edge is full with a standing queue (``lane_change.queue_room``), and the gap [m] to
        where the ego will stand in the standing queue on its own lane
        (``lane_change.queue_gap``; inf: none, or on the last edge)."""
        assert self.lanes is not None
        lanes = self.lanes.continuations(edge)
        on_lanes = {index: self.backend.lane_vehicles(ids[0]) for index, ids in lanes.items()}
        to_end = next((v.to_lane_end for v in on_lanes.get(lane, [])
                       if v.vehicle_id == self.vehicle_id), None)
        if to_end is None:
            return frozenset(), math.inf
        min_gap = self.planner_config.min_gap
        return frozenset(
            index for index, (_, next_lane, length) in lanes.items()
            if queue_room(on_lanes[index], to_end, self.backend.lane_vehicles(next_lane),
                          length, min_gap) < FULL_ROOM), queue_gap(on_lanes[lane], to_end,
                                                                     min_gap)

    def _side_of_lane_change(self, edge: str, lane: int, path_edge: str,
                             path_lane: int) -> int:
        """+1 / -1 when the path leads to the left / right of SUMO's current ``lane`` of
        ``edge`` within the look-ahead (a lane change is coming or under way), else 0.
        Never inside junctions: parallel junction lanes are not lane changes; nor while
        it keeps its lane for a planned change's gap (``LanePlan.pending``).
        (``path_edge``, ``path_lane``: the path's label where the car is.)"""
        if edge.startswith(":") or (self.lanes is not None and self.lanes.pending(
                self.path, edge, lane, self.s) is not None):
            return 0
        if path_edge != edge or path_lane == lane:
            path_edge, path_lane = self.path.label(self.s + LANE_CHANGE_LOOK_AHEAD)
        if path_edge == edge and path_lane != lane:
            return 1 if path_lane > lane else -1
        return 0


BINDING_MARGIN = 10.0  # m beyond its braking distance: a junction stop this near binds
SLOW_ACCEL_SHARE = 0.75  # of max_accel, for the latest exit from a conflict area


class JunctionsAhead:
    """The junctions of an ego's path (``sumo.junctions``) and its decisions there
    (``planning.junction``), counted in ``ego.junction_counts``."""

    def __init__(self, ego: EgoDriver, net) -> None:
        from sumo_lpv.sumo.junctions import JunctionObserver

        self.ego = ego
        self.net = net
        self.observer = JunctionObserver(ego.backend, ego.vehicle_id)
        p = ego.planner_config
        self.limits = (p.max_accel, p.max_decel, p.emergency_decel, p.min_gap, p.horizon)
        self.follow()

    def follow(self) -> None:
        """The crossings of the ego's path as it is now (at the start, after a lane change
        rebuilt it); those the ego has already left are skipped, not counted again."""
        from sumo_lpv.sumo.junctions import crossings

        ego = self.ego
        self.crossings = crossings(self.net, ego.path, ego.width)
        cap = ego.planner.cap if ego.planner is not None else ego.path.speed_limits
        s = ego.path.path.s
        self.caps = [float(cap[(s >= c.entry) & (s <= c.exit)].min(initial=cap.max()))
                     for c in self.crossings]
        rear = ego.s + ego.front - ego.length
        # the first crossing the ego has not left
        self.next = next((i for i, c in enumerate(self.crossings) if rear <= c.exit),
                         len(self.crossings))

    def with_leader_in_junction(self, front: float, sur: Surroundings) -> Surroundings:
        """``sur`` with, as its leader, a nearer car in the ego's way inside a junction
        within the horizon that SUMO's leader misses (``JunctionObserver.leader_in_junction``;
        the front bumper at arc length ``front`` [m])."""
        horizon = self.limits[-1]
        for crossing in self.crossings[self.next:]:
            if crossing.entry - front > horizon:
                break
            found = self.observer.leader_in_junction(crossing, front, self.ego.width)
            if found is not None and found[1] - front < sur.leader_gap:
                car, rear, speed = found
                return sur._replace(leader_id=car, leader_gap=rear - front,
                                    leader_speed=speed)
        return sur

    def stop_at(self, front: float, speed: float, sur: Surroundings) -> float:
        """Where the front bumper (now at arc length ``front`` [m], ``speed`` [m/s]) must
        stop for the junctions ahead (m, inf: nowhere)."""
        accel, decel, emergency, min_gap, horizon = self.limits
        counts = self.ego.junction_counts
        assert counts is not None
        while (self.next < len(self.crossings)
               and front - self.ego.length > self.crossings[self.next].exit):
            counts.passed(self.crossings[self.next].key)
            self.next += 1
        me = junction.Ego(front, speed, self.ego.length, min_gap, emergency)
        for crossing, cap in zip(self.crossings[self.next:], self.caps[self.next:],
                                 strict=True):
            if crossing.entry - front > horizon:
                break
            approach = self.observer.approach(crossing, front + sur.leader_gap,
                                              sur.leader_speed)
            go = junction.GoProfile(accel, SLOW_ACCEL_SHARE * accel, cap)
            decision = junction.decide(me, approach, go)
            if decision.stop_at < float("inf"):
                if decision.stop_at - front <= speed * speed / (2 * decel) + BINDING_MARGIN:
                    counts.asked(crossing.key, decision.kind)
                return decision.stop_at
        return float("inf")


class SignalAhead(NamedTuple):
    """The stop line the ego must heed and its signal now."""

    line: StopLine
    distance: float  # m, front bumper to the stop line, along the path
    state: str  # SUMO link state of the signal: r, y, g, G, ...
    # s until its amber ends (inf: not amber): the end of the light's current phase (a link
    # amber in the next phase too is taken to turn red then: a stop where it might go on)
    amber_left: float = float("inf")


def signal_ahead(backend: SumoBackend, path: ReferencePath, s_front: float,
                 horizon: float) -> SignalAhead | None:
    """Of the stop lines within ``horizon`` m beyond the front bumper (at arc length
    ``s_front`` [m]), the first whose signal may ask for a stop (red, amber), else the
    first: every stop line ahead counts, so a red light a few metres after a green one
    is not hidden behind it. At amber, with the time until it ends."""
    lines = path.stop_lines_within(s_front, horizon) or (
        [line] if (line := path.stop_line_after(s_front)) else [])
    ahead = [SignalAhead(line, line.s - s_front, backend.link_state(line.signal, line.link))
             for line in lines]
    first = next((a for a in ahead if a.state in STOP_STATES), ahead[0] if ahead else None)
    if first is not None and first.state in AMBER_STATES:
        return first._replace(amber_left=backend.time_to_switch(first.line.signal))
    return first


def ran_red(backend: SumoBackend, before: SignalAhead | None, s_front: float) -> bool:
    """The front bumper (now at arc length ``s_front`` [m]) crossed the stop line of
    ``before``, the signal ahead seen before the car moved, while its link was red both
    then and now (a car that starts as it turns green is not counted). A plant-driven car
    moves after its look in the same step, so ``before`` is that step's look; a
    SUMO-driven one moved in SUMO's last step, so it is the last step's look. (A look
    one step older counted every crossing twice.)"""
    if before is None or s_front <= before.line.s:
        return False
    return (before.state in "rR"
            and backend.link_state(before.line.signal, before.line.link) in "rR")


class SumoDrivenEgo(Ego):
    """The baseline "sumo": SUMO's own driver model drives the ego on the same route (no
    plant, no moveToXY); the planner runs alongside at ``inner_sample_time`` s, so the same
    references and errors are logged. Force and steering are not known (logged empty)."""

    def __init__(self, backend: SumoBackend, vehicle_id: str, path: ReferencePath,
                 params: VehicleParams, planner: PlannerConfig, inner_sample_time: float,
                 body: BodyGeometry | None = None) -> None:
        super().__init__(backend, vehicle_id, path, params, planner, body)
        self.inner_sample_time = inner_sample_time
        self._yaw: float | None = None
        # the signal ahead at the last step's look: SUMO has moved the car since
        self._light: SignalAhead | None = None

    def step(self, sim_time: float, dt: float) -> StepRecord:
        x, y, yaw, speed = self.backend.pose(self.vehicle_id)
        if self.planner is None:
            self.s = self.path.project(x, y, 0.0, window=50.0)
            self.planner = self._new_planner(self.inner_sample_time)
        previous = self.s
        self.s = self.path.project(x, y, self.s)
        yaw_rate = 0.0 if self._yaw is None else math.remainder(yaw - self._yaw, 2 * math.pi) / dt
        self._yaw = yaw
        self.speed = speed
        sur = self.backend.surroundings(self.vehicle_id, self.planner_config.horizon)
        light = self._signal()
        self.planner.update(self.s, speed, traffic_of(sur, light, manoeuvres=False))
        ref = self.planner.step()
        for _ in range(round(dt / self.inner_sample_time) - 1):
            self.planner.step()
        row = (sim_time, x, y, yaw, speed, 0.0, yaw_rate, float("nan"), float("nan"), ref.x,
               ref.y, ref.yaw, ref.speed, ref.yaw_rate, *body_frame_errors(x, y, yaw, ref),
               sur.edge, sur.lane_index, sur.leader_id, sur.leader_gap,
               light.state if light else "")
        passed_red = ran_red(self.backend, self._light, self.s + self.front)
        self._light = light
        return self._record([row], max(self.s - previous, 0.0), light, sur, passed_red)
