"""One simulation: an LPV-driven ego crossing a SUMO network through background traffic.

Per SUMO step (0.1 s) the ``EgoDriver`` reads the ego's surroundings, plans, runs 10 inner
steps of controller + plant and places the ego in SUMO (moveToXY with its pose, and its
speed), so the other vehicles react to it. Outputs are written as the run goes, so a crash
or Ctrl-C keeps what was computed.
"""

from __future__ import annotations

import contextlib
import gc
import itertools
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sumo_lpv.config import Scenario, scenario_to_dict
from sumo_lpv.control.registry import make_controller
from sumo_lpv.ego import EgoDriver, SumoDrivenEgo, reference_path
from sumo_lpv.lpv.design import load_design
from sumo_lpv.outputs import TrajectoryWriter, write_json, write_toml
from sumo_lpv.vehicle import BodyGeometry

EGO_TYPE = "sumo_lpv_ego"
SUMO_ARRIVAL_DISTANCE = 15.0  # m: a SUMO-driven ego gone this close to the end arrived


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


def sumo_args(scenario: Scenario, routes: list[Path]) -> list[str]:
    args = ["-n", str(scenario.network), "--step-length", str(scenario.sumo.step_length),
            "--seed", str(scenario.seed), "--time-to-teleport", "-1",
            "--collision.action", scenario.sumo.collision_action,
            "--collision.check-junctions", "true", "--collision.mingap-factor", "0",
            "--no-step-log", "true", "--no-warnings", "true", "--begin", "0"]
    if routes:
        args += ["-r", ",".join(str(r) for r in routes)]
    return args + list(scenario.sumo.extra_args)


def execute(scenario: Scenario, out_dir: Path, backend=None, progress=None) -> RunResult:
    """Run ``scenario``; write trajectory.csv, summary.json, config.toml (and plots/)."""
    from sumo_lpv.sumo.backend import ApiBackend
    from sumo_lpv.sumo.network import read_net
    from sumo_lpv.sumo.traffic import random_traffic

    out_dir.mkdir(parents=True, exist_ok=True)
    net = read_net(scenario.network)
    route = resolve_route(scenario, net)
    resolved = scenario_to_dict(scenario)
    resolved["ego"].update(route=route, via=[], **{"from": "", "to": ""})
    write_toml(out_dir / "config.toml", resolved)

    sumo_driven = scenario.controller == "sumo"
    controller = None if sumo_driven else make_controller(scenario.controller)
    params, body = load_design().settings.vehicle, BodyGeometry()
    path = reference_path(net, route, params, scenario.planner)
    routes = list(scenario.routes)
    if scenario.sumocfg is None:
        generated = random_traffic(scenario.network, out_dir / "traffic", scenario.density,
                                   scenario.seed, scenario.duration)
        routes += [generated] if generated else []
    backend = backend or ApiBackend(scenario.sumo.backend, scenario.sumo.gui,
                                    body.cog_to_front(params))
    ego_id = scenario.ego.vehicle_id
    if sumo_driven:
        ego = SumoDrivenEgo(backend, ego_id, path, params, scenario.planner, body)
    else:
        ego = EgoDriver(backend, ego_id, path, controller, params, scenario.planner, body,
                        log_inner=scenario.output.log_rate == "inner")
    writer = TrajectoryWriter(out_dir / "trajectory.csv")
    counters = _Counters()
    log: list[tuple] = []
    status = "running"
    wall_start = time.perf_counter()
    sim_time = start_time = 0.0
    distance = 0.0
    ego_teleported = False
    dt = scenario.sumo.step_length
    backend.start(sumo_args(scenario, routes))
    # the network graph and the path live through the loop: keep the cyclic garbage
    # collector from walking them again and again while it runs
    gc.freeze()
    try:
        backend.add_vehicle_type(EGO_TYPE, body.length(params), body.width,
                                 scenario.planner.min_gap)
        backend.add_vehicle(ego_id, route, scenario.ego.depart, EGO_TYPE)
        while not backend.has_vehicle(ego_id):
            backend.step()
            sim_time = start_time = backend.time()
            if sim_time > scenario.duration:
                raise RuntimeError(f"the ego could not be inserted within {scenario.duration} s")
        while sim_time < scenario.duration:
            record = ego.step(sim_time, dt)
            for row in record.rows:
                writer.write(row)
            log += record.rows
            distance += record.distance
            counters.red_light_violations += record.passed_red
            counters.off_lane_steps += record.off_lane
            backend.step()
            sim_time = backend.time()
            counters.vehicles.append(backend.vehicle_count())
            _count_collisions(backend, ego_id, counters, sim_time)
            teleported = backend.teleported()
            counters.teleports += len(teleported)
            ego_teleported = ego_teleported or ego_id in teleported
            if progress is not None:
                progress(sim_time, scenario.duration)
            if not backend.has_vehicle(ego_id):
                # SUMO removes a vehicle it drives itself when it arrives
                arrived = sumo_driven and ego.s >= path.length - SUMO_ARRIVAL_DISTANCE
                status = "completed" if arrived else "ego_removed"
                break
            if ego.finished:
                status = "completed"
                break
        else:
            status = "duration_reached"
    except KeyboardInterrupt:
        status = "interrupted"
        raise
    except Exception:
        status = "failed"
        raise
    finally:
        gc.unfreeze()
        writer.close()
        with contextlib.suppress(Exception):  # closing a SUMO that already failed
            backend.close()
        summary = _summary(scenario, log, counters, controller, status, ego_teleported,
                           distance, sim_time, time.perf_counter() - wall_start, path.length,
                           sim_time - start_time)
        write_json(out_dir / "summary.json", summary)
    if scenario.output.plots:
        from sumo_lpv.plots import plot_run

        plot_run(out_dir)
    return RunResult(summary, out_dir)


def _count_collisions(backend, ego: str, counters: _Counters, sim_time: float) -> None:
    """Count each new collision involving the ego once (a touch lasts several steps)."""
    current = {c for c in backend.collisions() if ego in c[:2]}
    if not current and not counters.seen_collisions:
        return
    for collider, victim, kind, lane in current - counters.seen_collisions:
        counters.collisions += 1
        counters.collision_events.append({"time_s": sim_time, "collider": collider,
                                          "victim": victim, "type": kind, "lane": lane})
    counters.seen_collisions = current


def _summary(scenario, log, counters, controller, status, ego_teleported, distance,
             sim_time, wall_time, route_length, driving_time) -> dict:
    def column(i):
        return np.array([row[i] for row in log], dtype=float)

    def rms(e):
        return float(np.sqrt(np.mean(e * e))) if len(e) else None

    def peak(e):
        return float(np.abs(e).max()) if len(e) else None

    e_v = column(4) - column(12) if log else np.zeros(0)
    e_w = column(6) - column(13) if log else np.zeros(0)
    e_lat = column(15) if log else np.zeros(0)
    jerk = np.zeros(0)
    if len(log) > 2:  # jerk of the driven speed, from the logged rows
        t, v = column(0), column(4)
        jerk = np.diff(np.diff(v) / np.diff(t)) / np.diff(t)[1:]
    completed = status == "completed"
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
        "time_to_complete_s": driving_time if completed else None,
        "mean_speed_mps": distance / driving_time if driving_time > 0 else None,
        "rmse_speed_mps": rms(e_v),
        "rmse_yaw_rate_radps": rms(e_w),
        "rmse_lat_m": rms(e_lat),
        "max_abs_lat_m": peak(e_lat),
        "max_abs_speed_err_mps": peak(e_v),
        "collisions": counters.collisions,
        "collision_events": counters.collision_events,
        "red_light_violations": counters.red_light_violations,
        "teleports": counters.teleports,
        "ego_removed": status == "ego_removed",
        "ego_teleported": ego_teleported,
        "off_lane_steps": counters.off_lane_steps,
        "saturated_steps": controller.saturation_count if controller else None,
        "scheduling_clamped_steps": getattr(controller, "scheduling_clamped_count", None),
        "mean_vehicles": float(np.mean(counters.vehicles)) if counters.vehicles else 0.0,
        "rms_jerk_mps3": rms(jerk),
        "design_key": controller.design.settings.key() if hasattr(controller, "design")
        else None,
    }
