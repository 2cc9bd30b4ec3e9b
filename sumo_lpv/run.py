"""One simulation: an LPV-driven ego crossing a SUMO network through background traffic.

Data flow per SUMO step (0.1 s): SUMO -> surroundings of the ego -> local planner ->
10 inner steps of controller + plant -> the ego is placed in SUMO with moveToXY (its CoG
pose converted to SUMO's conventions at the backend) and given the plant's speed, so the
other vehicles react to it. Outputs are written as the run goes, so a crash or Ctrl-C keeps
what was computed.
"""

from __future__ import annotations

import contextlib
import itertools
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sumo_lpv.config import Scenario, scenario_to_dict
from sumo_lpv.control.base import body_frame_errors
from sumo_lpv.control.cascade import LPVCascade
from sumo_lpv.outputs import TrajectoryWriter, write_json, write_toml
from sumo_lpv.planning.local_planner import LocalPlanner, PlannerLimits, Traffic
from sumo_lpv.planning.reference_path import ReferencePath
from sumo_lpv.planning.slip import SteadySlip
from sumo_lpv.planning.speed_profile import SpeedLimits
from sumo_lpv.vehicle import BicyclePlant, BodyGeometry, VehicleState

EGO_TYPE = "sumo_lpv_ego"
COMPLETION_DISTANCE = 2.0  # m from the end of the route, standing
LANE_CHANGE_LOOK_AHEAD = 40.0  # m: watch the target lane this far before a lane change
MAX_CURVATURE_SHARE = 0.7  # of the curvature at full steering, for the reference path


@dataclass
class RunResult:
    """What a run measured (the content of summary.json)."""

    summary: dict
    out_dir: Path


@dataclass
class _Counters:
    collisions: int = 0
    red_light_violations: int = 0
    teleports: int = 0
    off_lane_steps: int = 0
    vehicles: list[int] = field(default_factory=list)
    seen_collisions: set = field(default_factory=set)
    collision_events: list[dict] = field(default_factory=list)


def resolve_route(scenario: Scenario, net) -> list[str]:
    """The ego's edges: given, from/to(/via) shortest paths, or random by the seed."""
    from sumo_lpv.sumo.network import check_route, random_route, shortest_route

    ego = scenario.ego
    if ego.route:
        route = list(ego.route)
        check_route(net, route)
        return route
    if ego.origin:
        stops = [ego.origin, *ego.via, ego.destination]
        route = []
        for a, b in itertools.pairwise(stops):
            leg = shortest_route(net, a, b)
            route += leg if not route else leg[1:]
        check_route(net, route)
        return route
    rng = np.random.default_rng(scenario.seed)
    return random_route(net, rng, ego.min_route_length)


def planner_limits(scenario: Scenario) -> PlannerLimits:
    p = scenario.planner
    speed = SpeedLimits(max_speed=p.max_speed, max_lateral_accel=p.max_lateral_accel,
                        max_accel=p.max_accel, max_decel=p.max_decel, max_jerk=p.max_jerk)
    return PlannerLimits(speed=speed, max_lateral_accel=p.max_lateral_accel,
                         emergency_decel=p.emergency_decel, min_gap=p.min_gap,
                         time_headway=p.time_headway, stop_line_margin=p.stop_line_margin,
                         horizon=p.horizon)


def sumo_args(scenario: Scenario, routes: list[Path]) -> list[str]:
    args = ["-n", str(scenario.network), "--step-length", str(scenario.sumo.step_length),
            "--seed", str(scenario.seed), "--time-to-teleport", "-1",
            "--collision.action", scenario.sumo.collision_action,
            "--collision.check-junctions", "true", "--collision.mingap-factor", "0",
            "--no-step-log", "true",
            "--no-warnings", "true", "--begin", "0"]
    if routes:
        args += ["-r", ",".join(str(r) for r in routes)]
    return args + list(scenario.sumo.extra_args)


def execute(scenario: Scenario, out_dir: Path, backend=None, progress=None,
            plots: bool | None = None) -> RunResult:
    """Run ``scenario``; write trajectory.csv, summary.json, config.toml (and plots/)."""
    from sumo_lpv.sumo.backend import ApiBackend
    from sumo_lpv.sumo.network import read_net, route_centerline
    from sumo_lpv.sumo.traffic import random_traffic

    out_dir.mkdir(parents=True, exist_ok=True)
    net = read_net(scenario.network)
    route = resolve_route(scenario, net)
    resolved = scenario_to_dict(scenario)
    resolved["ego"]["route"] = route
    resolved["ego"]["from"] = resolved["ego"]["to"] = ""
    resolved["ego"]["via"] = []
    write_toml(out_dir / "config.toml", resolved)

    controller = LPVCascade()
    params = controller.params
    body = BodyGeometry()
    centre = route_centerline(net, route)
    path = ReferencePath(centre.points, centre.speed_limits, centre.edges, centre.lanes,
                         centre.junctions, smoothing=scenario.planner.curvature_smoothing / 2,
                         max_curvature=MAX_CURVATURE_SHARE * math.tan(params.max_steer)
                         / params.wheelbase)
    routes = list(scenario.routes)
    if scenario.sumocfg is None:
        generated = random_traffic(scenario.network, out_dir / "traffic", scenario.density,
                                   scenario.seed, scenario.duration)
        routes += [generated] if generated else []
    front = body.cog_to_front(params)
    backend = backend or ApiBackend(scenario.sumo.backend, scenario.sumo.gui, front)
    ego = scenario.ego.vehicle_id
    writer = TrajectoryWriter(out_dir / "trajectory.csv")
    counters = _Counters()
    log: list[tuple] = []
    status = "running"
    wall_start = time.perf_counter()
    sim_time = 0.0
    completed = False
    ego_removed = ego_teleported = False
    distance = 0.0
    completion_time = float("nan")
    dt_outer = scenario.sumo.step_length
    inner_steps = round(dt_outer / controller.sample_time_s)
    backend.start(sumo_args(scenario, routes))
    try:
        backend.add_vehicle_type(EGO_TYPE, body.length(params), body.width,
                                 scenario.planner.min_gap)
        backend.add_vehicle(ego, route, scenario.ego.depart, EGO_TYPE)
        while not backend.has_vehicle(ego):
            backend.step()
            sim_time = backend.time()
            if sim_time > scenario.duration:
                raise RuntimeError(f"the ego could not be inserted within {scenario.duration} s")
        backend.take_control(ego)
        x, y, _, _ = backend.pose(ego)
        s_ego = path.project(x, y, 0.0, window=50.0)
        px, py, heading, _, _ = path.path.at(s_ego)
        plant = BicyclePlant(params, VehicleState(px, py, heading, 0.0, 0.0, 0.0))
        controller.reset(plant.state)
        planner = LocalPlanner(path, planner_limits(scenario), SteadySlip.of(params),
                               controller.sample_time_s, s0=s_ego)
        previous_tls = None
        change_side = 0
        inner_log = scenario.output.log_rate == "inner"
        start_time = sim_time
        while sim_time < scenario.duration:
            sur = backend.surroundings(ego, scenario.planner.horizon, change_side)
            tls = sur.next_tls
            light_distance = float("inf")
            if tls is not None:
                # the stop line where the path enters the junction, measured on the path's
                # own arc length (SUMO's distance uses lane lengths, which differ)
                line = path.junction_entry(tls.tls_id, s_ego)
                light_distance = tls.distance if line is None else line - s_ego - front
            traffic = Traffic(
                leader_gap=sur.leader_gap, leader_speed=sur.leader_speed,
                side_gap=sur.side_gap, side_speed=sur.side_speed,
                yield_distance=sur.yield_distance,
                light_distance=light_distance,
                light_state=tls.state if tls else "", light_id=tls.tls_id if tls else "",
            )
            planner.update(s_ego, plant.state.speed, traffic)
            for k in range(inner_steps):
                ref = planner.step()
                force, steer = plant.saturate(*controller.step(plant.state, ref))
                if inner_log or k == inner_steps - 1:
                    row = _row(sim_time + (k + 1 - inner_steps) * controller.sample_time_s
                               + dt_outer, plant.state, force, steer, ref, sur, tls)
                state_before = plant.state
                plant.step(force, steer, controller.sample_time_s)
                distance += math.hypot(plant.state.x - state_before.x,
                                       plant.state.y - state_before.y)
                if inner_log:
                    writer.write(row)
                    log.append(row)
            if not inner_log:
                writer.write(row)
                log.append(row)
            s_ego = path.project(plant.state.x, plant.state.y, s_ego)
            change_side = _change_side(path, s_ego, sur.edge, sur.lane_index)
            edge, lane = path.label(s_ego)
            st = plant.state
            backend.place(ego, st.x, st.y, st.yaw, st.speed, edge, lane)
            backend.step()
            sim_time = backend.time()
            counters.vehicles.append(backend.vehicle_count())
            _count_events(backend, ego, counters, sim_time)
            teleported = backend.teleported()
            counters.teleports += len(teleported)
            if ego in teleported:
                ego_teleported = True
            if not backend.has_vehicle(ego):
                ego_removed = True
                status = "ego_removed"
                break
            if abs(sur.lateral_offset) > 1.6 and not sur.edge.startswith(":"):
                counters.off_lane_steps += 1
            passed = previous_tls is not None and (
                tls is None or (tls.tls_id, tls.link_index)
                != (previous_tls.tls_id, previous_tls.link_index))
            if passed and previous_tls.state in "rR" and previous_tls.distance < 15.0:
                counters.red_light_violations += 1
            previous_tls = tls
            if progress is not None:
                progress(sim_time, scenario.duration)
            if s_ego >= path.length - COMPLETION_DISTANCE - 1.0 and st.speed < 0.05:
                completed = True
                completion_time = sim_time - start_time
                status = "completed"
                break
        else:
            status = "duration_reached"
    except KeyboardInterrupt:
        status = "interrupted"
        raise
    finally:
        writer.close()
        with contextlib.suppress(Exception):
            backend.close()
        summary = _summary(scenario, log, counters, controller, status, completed,
                           ego_removed, ego_teleported, distance, sim_time,
                           time.perf_counter() - wall_start, path.length, completion_time)
        write_json(out_dir / "summary.json", summary)
    show_plots = scenario.output.plots if plots is None else plots
    if show_plots:
        from sumo_lpv.plots import plot_run

        plot_run(out_dir)
    return RunResult(summary, out_dir)


def _change_side(path: ReferencePath, s_ego: float, edge: str, lane: int) -> int:
    """+1 / -1 when the path leads to the left / right of SUMO's current ``lane`` of
    ``edge`` within the look-ahead (a lane change is coming or under way), else 0."""
    for ahead in (0.0, LANE_CHANGE_LOOK_AHEAD):
        ahead_edge, ahead_lane = path.label(s_ego + ahead)
        if ahead_edge == edge and ahead_lane != lane:
            return 1 if ahead_lane > lane else -1
    return 0


def _row(t, st, force, steer, ref, sur, tls) -> tuple:
    x_e, y_e, yaw_e = body_frame_errors(st.x, st.y, st.yaw, ref)
    return (t, st.x, st.y, st.yaw, st.speed, st.slip, st.yaw_rate, force, steer, ref.x, ref.y,
            ref.yaw, ref.speed, ref.yaw_rate, x_e, y_e, yaw_e, sur.edge, sur.lane_index,
            sur.leader_id, sur.leader_gap, tls.state if tls else "")


def _count_events(backend, ego: str, counters: _Counters, sim_time: float) -> None:
    """Count each new collision involving the ego once (a touch lasts several steps)."""
    current = {c for c in backend.collisions() if ego in c[:2]}
    for collider, victim, kind, lane in current - counters.seen_collisions:
        counters.collisions += 1
        counters.collision_events.append({"time_s": sim_time, "collider": collider,
                                          "victim": victim, "type": kind, "lane": lane})
    counters.seen_collisions = current


def _summary(scenario, log, counters, controller, status, completed, ego_removed,
             ego_teleported, distance, sim_time, wall_time, route_length,
             completion_time) -> dict:
    def column(i):
        return np.array([row[i] for row in log], dtype=float)

    def rms(e):
        return float(np.sqrt(np.mean(e * e))) if len(e) else float("nan")

    if log:
        e_v = column(4) - column(12)
        e_w = column(6) - column(13)
        e_lat = column(15)
        speed = column(4)
    else:
        e_v = e_w = e_lat = speed = np.zeros(0)
    return {
        "controller": scenario.controller,
        "network": str(scenario.network),
        "seed": scenario.seed,
        "density": scenario.density,
        "status": status,
        "sim_time_s": sim_time,
        "wall_time_s": wall_time,
        "distance_m": distance,
        "route_length_m": route_length,
        "route_completed": completed,
        "time_to_complete_s": completion_time if completed else None,
        "mean_speed_mps": float(speed.mean()) if len(speed) else None,
        "rmse_speed_mps": rms(e_v),
        "rmse_yaw_rate_radps": rms(e_w),
        "rmse_lat_m": rms(e_lat),
        "max_abs_lat_m": float(np.abs(e_lat).max()) if len(e_lat) else None,
        "max_abs_speed_err_mps": float(np.abs(e_v).max()) if len(e_v) else None,
        "collisions": counters.collisions,
        "collision_events": counters.collision_events,
        "red_light_violations": counters.red_light_violations,
        "teleports": counters.teleports,
        "ego_removed": ego_removed,
        "ego_teleported": ego_teleported,
        "off_lane_steps": counters.off_lane_steps,
        "saturated_steps": controller.saturation_count,
        "scheduling_clamped_steps": controller.scheduling_clamped_count,
        "mean_vehicles": float(np.mean(counters.vehicles)) if counters.vehicles else 0.0,
        "design_key": controller.design.settings.key(),
    }
