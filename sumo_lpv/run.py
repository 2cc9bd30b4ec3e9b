"""One simulation: an LPV-driven ego crossing a SUMO network through background traffic.

Per SUMO step (0.1 s) the ``EgoDriver`` reads the ego's surroundings, plans, runs 10 inner
steps of controller + plant and places the ego in SUMO (moveToXY with its pose, and its
speed), so the other vehicles react to it. Outputs are written as the run goes, so a crash
or Ctrl-C keeps what was computed, and summary.json always says how the run ended.
"""

from __future__ import annotations

import contextlib
import gc
import itertools
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sumo_lpv.columns import COLUMN
from sumo_lpv.config import Scenario, scenario_to_dict
from sumo_lpv.control.base import Controller
from sumo_lpv.control.registry import make_controller
from sumo_lpv.ego import (
    Ego,
    EgoDriver,
    StepRecord,
    SumoDrivenEgo,
    path_shaping,
    reference_path,
)
from sumo_lpv.errors import RouteError, SimulationError, one_line
from sumo_lpv.fleet import TRIPINFO, Fleet, fleet_summary
from sumo_lpv.interrupts import interrupts_deferred
from sumo_lpv.lane_change import LanePlan
from sumo_lpv.lpv.design import load_design
from sumo_lpv.outputs import TrajectoryWriter, write_json, write_toml
from sumo_lpv.planning.junction import JUNCTION_DECISIONS
from sumo_lpv.planning.progress import ProgressWatch
from sumo_lpv.planning.reference_path import ReferencePath
from sumo_lpv.run_folder import SSM_OUTPUT, check_folder, claim_folder
from sumo_lpv.sumo.backend import SumoBackend
from sumo_lpv.sumo.file_list import file_list
from sumo_lpv.sumo.ssm import SafetyMeasures, read_safety_measures, ssm_options
from sumo_lpv.sumo.traffic import TrafficDraw, draw_traffic
from sumo_lpv.vehicle import BodyGeometry

EGO_TYPE = "sumo_lpv_ego"
SUMO_ARRIVAL_DISTANCE = 15.0  # m: a SUMO-driven ego gone this close to the end arrived


@dataclass
class RunResult:
    """What a run measured (the content of summary.json)."""

    summary: dict
    out_dir: Path


@dataclass
class _Books:
    """What the loop counts and keeps as it goes (for summary.json)."""

    status: str = "running"
    error: str | None = None  # what ended a failed run
    sim_time: float = 0.0  # s, SUMO's clock
    start_time: float = 0.0  # s, when the ego was in the network
    distance: float = 0.0  # m driven by the ego
    collisions: int = 0
    red_light_violations: int = 0
    teleports: int = 0
    ego_teleported: bool = False
    off_lane_steps: int = 0
    no_lane_steps: int = 0  # rows SUMO has the ego on no lane
    off_route_steps: int = 0  # rows SUMO has the ego on an edge off its route
    max_lane_offset: float = 0.0  # m, front bumper from the reported lane's centre
    stuck_reason: str | None = None
    vehicles: list[int] = field(default_factory=list)
    seen_collisions: set = field(default_factory=set)
    collision_events: list[dict] = field(default_factory=list)
    log: list[tuple] = field(default_factory=list)  # the trajectory rows


@dataclass
class _Session:
    """A run set up and ready to start SUMO."""

    scenario: Scenario
    out_dir: Path
    path: ReferencePath
    controller: Controller | None  # None: SUMO's own driver
    backend: SumoBackend
    ego: Ego
    sumo_args: list[str]
    route: list[str]
    body: BodyGeometry
    begin: float  # s, SUMO's clock at the start (a .sumocfg's begin, else 0)
    max_path_offset: float  # m, of the path from the centre-lines of the route's road
    fleet: Fleet | None = None
    route_area: frozenset[str] = frozenset()  # edges the ego may be on (``_book``)


def resolve_route(scenario: Scenario, net,
                  drivable: Callable[[list[str]], bool] | None = None) -> list[str]:
    """The ego's edges for its vehicle class: given, from/to(/via) shortest paths, or
    random by the seed (among the ``drivable`` ones)."""
    from sumo_lpv.sumo.network import check_route, random_route, shortest_route

    ego = scenario.ego
    if ego.route:
        route = list(ego.route)
        check_route(net, route, ego.vclass)
        return route
    if ego.origin:
        stops = [ego.origin, *ego.via, ego.destination]
        route = []
        for a, b in itertools.pairwise(stops):
            leg = shortest_route(net, a, b, ego.vclass)
            route += leg if not route else leg[1:]
        check_route(net, route, ego.vclass)
        return route
    rng = np.random.default_rng(scenario.seed)
    return random_route(net, rng, ego.min_route_length, ego.vclass, drivable)


def sumo_args(scenario: Scenario, routes: list[Path], links: Path | None = None,
              begin: float = 0.0) -> list[str]:
    """SUMO's command line: a user's .sumocfg whole (``-c``) with only what the run needs
    set over it (step, seed, collision checks, the end of the run's window; its teleport
    and every other option stay), else the network and ``routes`` with sumo-lpv's own
    options (no teleports). Route paths holding a comma are linked in ``links``."""
    from sumo_lpv.sumo.sumocfg import command_line, read_sumocfg

    options = {"step-length": str(scenario.sumo.step_length), "seed": str(scenario.seed),
               "collision.action": scenario.sumo.collision_action,
               "collision.check-junctions": "true", "collision.mingap-factor": "0",
               "no-step-log": "true", "no-warnings": "true", "verbose": "false",
               "duration-log.statistics": "false"}
    extra = list(scenario.sumo.extra_args)
    if scenario.sumocfg is not None:
        options["end"] = str(begin + scenario.duration + scenario.sumo.step_length)
        config = read_sumocfg(scenario.sumocfg)
        return command_line(config, options, tuple(routes), links) + extra
    args = ["-n", str(scenario.network), "--time-to-teleport", "-1", "--begin", "0"]
    for name, value in options.items():
        args += [f"--{name}", value]
    if routes:
        args += ["-r", file_list(routes, links)]
    return args + extra


def execute(scenario: Scenario, out_dir: Path, backend: SumoBackend | None = None,
            progress: Callable[[float, float], None] | None = None,
            overwrite: bool = False) -> RunResult:
    """Run ``scenario``; write trajectory.csv, summary.json, config.toml (and plots/).

    Bad input (a folder holding a run without ``overwrite``, see run_folder; a route that
    does not fit the network; too much traffic) is refused before ``out_dir`` is touched.
    Once it is claimed, however the run ends, summary.json says how: a finished status,
    ``interrupted`` (KeyboardInterrupt, raised again) or ``failed`` with the error (raised
    again; SUMO's own errors as SimulationError).
    """
    out_dir = out_dir.resolve()  # SUMO reads the paths after a -c relative to the file
    check_folder(out_dir, overwrite)
    traffic = _start_traffic(scenario)
    try:
        net, route, path = _checked_inputs(scenario)
        claim_folder(out_dir, overwrite)
    except BaseException:
        if traffic is not None:
            traffic.cancel()
        raise
    books = _Books()
    wall_start = time.perf_counter()
    session: _Session | None = None
    try:
        with tempfile.TemporaryDirectory(prefix="sumo-lpv-links-") as links:
            session = _set_up(scenario, out_dir, backend, net, route, path, Path(links),
                              traffic)
            _simulate(session, books, progress)
    except KeyboardInterrupt:
        books.status = "interrupted"
        raise
    except Exception as exc:
        books.status, books.error = "failed", one_line(exc, 500)
        if session is not None and isinstance(exc, session.backend.errors):
            raise SimulationError(f"SUMO: {books.error}") from None
        raise
    finally:
        with interrupts_deferred():  # a second signal does not cost the summary
            if traffic is not None:
                traffic.cancel()
            summary = _summary(scenario, session, books, time.perf_counter() - wall_start)
            summary.update(fleet_summary(session.fleet if session is not None else None,
                                         out_dir, scenario.ego.vehicle_id))
            write_json(out_dir / "summary.json", summary)
    if scenario.output.plots and books.log:
        from sumo_lpv.plots import plot_run

        plot_run(out_dir)
    return RunResult(summary, out_dir)


def _simulate(session: _Session, books: _Books,
              progress: Callable[[float, float], None] | None) -> None:
    """Start SUMO, drive, close SUMO; trajectory.csv written as the rows come."""
    writer = TrajectoryWriter(session.out_dir / "trajectory.csv")
    try:
        session.backend.start(session.sumo_args)
        # the network graph and the path live through the loop: keep the cyclic garbage
        # collector from walking them again and again while it runs
        gc.freeze()
        _drive(session, books, writer, progress)
    finally:
        gc.unfreeze()
        writer.close()
        with contextlib.suppress(Exception):  # closing a SUMO that failed or never started
            session.backend.close()


def _start_traffic(scenario: Scenario) -> TrafficDraw | None:
    """The background traffic's draw, started (``traffic.TrafficDraw``, in a scratch
    folder of its own; None with a .sumocfg, which brings its own, or density 0);
    NetworkError, ConfigError (too much traffic) or SimulationError (SUMO's tools missing)
    before the run's folder is touched."""
    if scenario.sumocfg is not None:
        return None
    return draw_traffic(scenario.network, scenario.density, scenario.seed, scenario.duration,
                        scenario.traffic_routing)


def _checked_inputs(scenario: Scenario) -> tuple[Any, list[str], ReferencePath]:
    """The sumolib network the run works with (``_network_for``), the ego's route for its
    vehicle class and the path it can drive there (a random route only among drivable
    ones); RouteError or NetworkError before anything is written."""
    from sumo_lpv.sumo.net_file import read_net_file

    graph = read_net_file(scenario.network)
    params = load_design().settings.vehicle
    vclass = scenario.ego.vclass
    built: dict[tuple[str, ...], tuple[Any, ReferencePath]] = {}  # while choosing, kept

    def net_and_path(edges: list[str]) -> tuple[Any, ReferencePath]:
        if tuple(edges) not in built:
            net = _network_for(scenario, graph, edges)
            built[tuple(edges)] = net, reference_path(net, edges, params, scenario.planner,
                                                      vclass)
        return built[tuple(edges)]

    def drivable(edges: list[str]) -> bool:
        try:
            net_and_path(edges)
        except RouteError:
            return False
        return True

    route = resolve_route(scenario, graph, drivable)
    net, path = net_and_path(route)
    return net, route, path


def _network_for(scenario: Scenario, graph, route: list[str]) -> Any:
    """The sumolib network a run on ``route`` works with: the route's neighbourhood
    (``net_file``), or the whole network where a fleet drives all over it."""
    from sumo_lpv.sumo.network import read_net

    return read_net(scenario.network) if scenario.fleet.enabled else graph.neighbourhood(route)


def _set_up(scenario: Scenario, out_dir: Path, backend: SumoBackend | None, net: Any,
            route: list[str], path: ReferencePath, links: Path,
            traffic: TrafficDraw | None) -> _Session:
    """Controller, traffic (``traffic``'s draw finished) and ego on ``route``; config.toml
    written."""
    from sumo_lpv.sumo.backend import ApiBackend
    from sumo_lpv.sumo.network import path_offsets, route_area
    from sumo_lpv.sumo.sumocfg import read_sumocfg
    from sumo_lpv.sumo.tripinfo import tripinfo_args

    design = load_design()
    params, body = design.settings.vehicle, BodyGeometry()
    offsets = path_offsets(net, route, path.path.x, path.path.y, scenario.ego.vclass)
    resolved = scenario_to_dict(scenario)
    resolved["ego"].update(route=route, via=[], **{"from": "", "to": ""})
    write_toml(out_dir / "config.toml", resolved)

    controller = None if scenario.controller == "sumo" else \
        make_controller(scenario.controller, scenario.robustness.delays_s)
    begin = read_sumocfg(scenario.sumocfg).begin if scenario.sumocfg is not None else 0.0
    routes = list(scenario.routes)
    if traffic is not None:
        routes.append(traffic.into(out_dir / "traffic"))
    backend = backend or ApiBackend(scenario.sumo.backend, scenario.sumo.gui,
                                    body.cog_to_front(params))
    ego_id = scenario.ego.vehicle_id
    ego: Ego
    if controller is None:
        ego = SumoDrivenEgo(backend, ego_id, path, params, scenario.planner,
                            design.settings.dynamic.sample_time_s, body)
    else:
        lanes = LanePlan(net, route, scenario.ego.vclass,
                         *path_shaping(params, scenario.planner),
                         cog_to_rear=body.cog_to_rear(params))
        ego = EgoDriver(backend, ego_id, path, controller, params, scenario.planner, body,
                        log_inner=scenario.output.log_rate == "inner",
                        robustness=scenario.robustness, seed=scenario.seed, net=net,
                        lanes=lanes)
    fleet = (Fleet(scenario, net, backend, params, body,
                   design.settings.dynamic.sample_time_s, ego_id)
             if scenario.fleet.enabled else None)
    args = (sumo_args(scenario, routes, links, begin)
            + ssm_options(ego_id, out_dir / SSM_OUTPUT) + tripinfo_args(out_dir / TRIPINFO))
    return _Session(scenario, out_dir, path, controller, backend, ego, args, route, body,
                    begin, float(offsets.max()), fleet, route_area(net, route))


def _drive(session: _Session, books: _Books, writer: TrajectoryWriter,
           progress: Callable[[float, float], None] | None) -> None:
    """Insert the ego, then step SUMO and the ego until the run ends (``books.status``)."""
    scenario, backend, ego = session.scenario, session.backend, session.ego
    ego_id = scenario.ego.vehicle_id
    params = ego.params
    backend.add_vehicle_type(EGO_TYPE, session.body.length(params), session.body.width,
                             scenario.planner.min_gap, scenario.ego.vclass)
    backend.add_vehicle(ego_id, session.route, session.begin + scenario.ego.depart, EGO_TYPE)
    end = session.begin + scenario.duration
    books.sim_time = backend.time()
    while not backend.has_vehicle(ego_id):
        backend.step()
        books.sim_time = books.start_time = backend.time()
        if books.sim_time > end:
            raise SimulationError(f"the ego could not be inserted within "
                                  f"{scenario.duration} s (its first lane stayed blocked)")
    dt = scenario.sumo.step_length
    watch = ProgressWatch(scenario.stuck_after)
    while books.sim_time < end - 1e-9:
        record = ego.step(books.sim_time, dt)
        if session.fleet is not None:
            session.fleet.step(books.sim_time, dt)
        _book(books, record, writer, session.route_area)
        backend.step()  # every ending after a step: a placement left pending when SUMO
        # closes stays with the vehicle ID in libsumo and blocks the next run's insertion
        books.sim_time = backend.time()
        books.vehicles.append(backend.vehicle_count())
        _count_collisions(backend, ego_id, books, books.sim_time)
        teleported = backend.teleported()
        books.teleports += len(teleported)
        books.ego_teleported = books.ego_teleported or ego_id in teleported
        if progress is not None:
            progress(books.sim_time, scenario.duration)
        if not backend.has_vehicle(ego_id):
            # SUMO removes a vehicle it drives itself when it arrives
            arrived = (session.controller is None
                       and ego.s >= session.path.length - SUMO_ARRIVAL_DISTANCE)
            books.status = "completed" if arrived else "ego_removed"
            return
        if ego.finished:
            books.status = "completed"
            return
        if watch.update(books.sim_time, ego.s):
            books.status, books.stuck_reason = "stuck", record.waiting_for
            return
    books.status = "duration_reached"


def _book(books: _Books, record: StepRecord, writer: TrajectoryWriter,
          route_area: frozenset[str]) -> None:
    """Write and count what one step of the ego produced; SUMO reporting it on an edge
    outside ``route_area`` (``network.route_area``) counts as a step off its route."""
    for row in record.rows:
        writer.write(row)
    books.log += record.rows
    books.distance += record.distance
    books.red_light_violations += record.passed_red
    books.off_lane_steps += record.off_lane
    books.no_lane_steps += record.no_lane
    books.off_route_steps += bool(record.edge) and record.edge not in route_area
    books.max_lane_offset = max(books.max_lane_offset, record.lane_offset)


def _count_collisions(backend: SumoBackend, ego: str, counters: _Books,
                      sim_time: float) -> None:
    """Count each new collision involving the ego once (a touch lasts several steps)."""
    current = {c for c in backend.collisions() if ego in c[:2]}
    if not current and not counters.seen_collisions:
        return
    for collider, victim, kind, lane in current - counters.seen_collisions:
        counters.collisions += 1
        counters.collision_events.append({"time_s": sim_time, "collider": collider,
                                          "victim": victim, "type": kind, "lane": lane})
    counters.seen_collisions = current


def _summary(scenario: Scenario, session: _Session | None, books: _Books,
             wall_time: float) -> dict:
    """The content of summary.json (``session`` None: the run failed while setting up)."""
    controller = session.controller if session is not None else None
    log = books.log

    def column(name: str) -> np.ndarray:
        i = COLUMN[name]
        return np.array([row[i] for row in log], dtype=float)

    def rms(e: np.ndarray) -> float | None:
        return float(np.sqrt(np.mean(e * e))) if len(e) else None

    def peak(e: np.ndarray) -> float | None:
        return float(np.abs(e).max()) if len(e) else None

    e_v = column("speed_mps") - column("speed_ref_mps")
    e_w = column("yaw_rate_radps") - column("yaw_rate_ref_radps")
    e_lat = column("err_lat_m")
    jerk = np.zeros(0)
    if len(log) > 2:  # jerk of the driven speed, from the logged rows
        t, v = column("time_s"), column("speed_mps")
        jerk = np.diff(np.diff(v) / np.diff(t)) / np.diff(t)[1:]
    completed = books.status == "completed"
    driving_time = books.sim_time - books.start_time
    return {
        "controller": scenario.controller,
        "network": str(scenario.network),
        "seed": scenario.seed,
        "density": scenario.density,
        "status": books.status,
        "error": books.error,
        "begin_s": session.begin if session is not None else 0.0,
        "sim_time_s": books.sim_time - (session.begin if session is not None else 0.0),
        "wall_time_s": wall_time,
        "distance_m": books.distance,
        "route_length_m": session.path.length if session is not None else None,
        "route_completed": completed,
        "time_to_complete_s": driving_time if completed else None,
        "mean_speed_mps": books.distance / driving_time if driving_time > 0 else None,
        "rmse_speed_mps": rms(e_v),
        "rmse_yaw_rate_radps": rms(e_w),
        "rmse_lat_m": rms(e_lat),
        "max_abs_lat_m": peak(e_lat),
        "max_abs_speed_err_mps": peak(e_v),
        "collisions": books.collisions,
        "collision_events": books.collision_events,
        "red_light_violations": books.red_light_violations,
        "teleports": books.teleports,
        "ego_removed": books.status == "ego_removed",
        "ego_teleported": books.ego_teleported,
        "off_lane_steps": books.off_lane_steps,
        "no_lane_steps": books.no_lane_steps,
        "off_route_steps": books.off_route_steps,
        "routes_restored": session.backend.routes_restored(scenario.ego.vehicle_id)
        if session is not None else None,
        "max_lane_offset_m": books.max_lane_offset,
        "max_path_offset_m": session.max_path_offset if session is not None else None,
        "lane_changes": _lane_changes(log),
        "speed_lane_changes": session.ego.lane_changes
        if session is not None and isinstance(session.ego, EgoDriver) else None,
        "planned_lane_changes": session.ego.planned_lane_changes
        if session is not None and isinstance(session.ego, EgoDriver) else None,
        "stuck_reason": books.stuck_reason,
        "saturated_steps": controller.saturation_count if controller else None,
        "scheduling_clamped_steps": controller.scheduling_clamped_count if controller
        else None,
        "mean_vehicles": float(np.mean(books.vehicles)) if books.vehicles else 0.0,
        "rms_jerk_mps3": rms(jerk),
        "design_key": controller.design_key if controller else None,
        **_safety_summary(scenario, session),
        **_junction_summary(session),
    }


def _junction_summary(session: _Session | None) -> dict:
    """The ego's junction decisions (``planning.junction``); None where SUMO drove."""
    counts = session.ego.junction_counts if session is not None else None
    return {f"junction_{kind}": counts.counts[kind] if counts is not None else None
            for kind in JUNCTION_DECISIONS}


def _lane_changes(log: list[tuple]) -> int:
    """Times SUMO had the ego on another lane of the same edge than one row before
    (every lane change: planned, for speed, or SUMO's driver's own), from the second row
    on (the first has the lane SUMO inserted the ego on, before it was placed)."""
    edge, lane = COLUMN["edge"], COLUMN["lane"]
    return sum(1 for a, b in itertools.pairwise(log[1:])
               if a[edge] == b[edge] and not str(a[edge]).startswith(":")
               and a[lane] != b[lane] and min(int(a[lane]), int(b[lane])) >= 0)


def _safety_summary(scenario: Scenario, session: _Session | None) -> dict:
    """The ego's SSM conflicts (``sumo.ssm``), once SUMO has written them."""
    if session is None:
        measures = SafetyMeasures(0, 0, 0, None, None, None)
    else:
        measures = read_safety_measures(session.out_dir / SSM_OUTPUT, scenario.ego.vehicle_id)
    return {"ssm_conflicts": measures.conflicts,
            "ssm_serious_conflicts": measures.serious_conflicts,
            "ssm_ttc_conflicts": measures.ttc_conflicts,
            "min_ttc_s": measures.min_ttc_s, "min_pet_s": measures.min_pet_s,
            "max_drac_mps2": measures.max_drac_mps2}
