"""The LPV ego in SUMO on small synthetic networks (libsumo)."""

from __future__ import annotations

import contextlib
import csv
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import LineString, Point

from sumo_lpv.columns import TRAJECTORY_COLUMNS
from sumo_lpv.config import load_scenario
from sumo_lpv.run import execute
from sumo_lpv.sumo.backend import ApiBackend
from sumo_lpv.sumo.conventions import (
    cog_to_front_bumper,
    front_bumper_to_cog,
    sumo_angle_to_yaw,
    yaw_to_sumo_angle,
)
from sumo_lpv.sumo.network import read_net
from sumo_lpv.vehicle import BodyGeometry, VehicleParams

FRONT = BodyGeometry().cog_to_front(VehicleParams())


def read_rows(run_dir: Path) -> list[dict]:
    with open(run_dir / "trajectory.csv", newline="") as f:
        return list(csv.DictReader(f))


def col(rows, name) -> np.ndarray:
    return np.array([float(r[name]) if r[name] != "" else np.inf for r in rows])


def run(net: Path, tmp: Path, **overrides):
    overrides.setdefault("output", {"plots": False})
    scenario = load_scenario(net, overrides)
    result = execute(scenario, tmp)
    return result.summary, read_rows(tmp)


@contextlib.contextmanager
def attached(api, net: Path, edges: list[str], vehicle_id: str = "veh0"):
    """SUMO (``api``: libsumo or traci) on ``net``, one car on ``edges`` inserted in its
    first step and driven by ``sumo_lpv.attach``, which is yielded; SUMO closed after one
    more step (the README's advice: closed with a placement pending, libsumo never put a
    car of that ID on a lane in the next test's simulation)."""
    import sumo_lpv
    from sumo_lpv.sumo.binaries import binary

    api.start([str(binary("sumo")), "-n", str(net), "--step-length", "0.1", "--no-step-log"])
    try:
        api.route.add("mine", edges)
        api.vehicle.add(vehicle_id, "mine", depart="now")
        api.simulationStep()
        yield sumo_lpv.attach(api, vehicle_id)
        api.simulationStep()
    finally:
        api.close()


@pytest.mark.parametrize("yaw", [0.0, 0.3, math.pi / 2, -2.0, math.pi - 1e-9])
def test_angle_and_bumper_conversions_round_trip(yaw):
    assert sumo_angle_to_yaw(yaw_to_sumo_angle(yaw)) == pytest.approx(
        math.remainder(yaw, 2 * math.pi), abs=1e-12)
    assert yaw_to_sumo_angle(0.0) == 90.0  # east
    assert yaw_to_sumo_angle(math.pi / 2) == 0.0  # north
    assert sumo_angle_to_yaw(180.0) == pytest.approx(-math.pi / 2)  # south
    fx, fy = cog_to_front_bumper(10.0, 5.0, yaw, 1.4)
    assert math.hypot(fx - 10.0, fy - 5.0) == pytest.approx(1.4)
    assert front_bumper_to_cog(fx, fy, yaw, 1.4) == pytest.approx((10.0, 5.0))


def test_placed_ego_reports_the_commanded_pose_and_speed(networks):
    backend = ApiBackend("libsumo", cog_to_front=FRONT)
    backend.start(["-n", str(networks["straight"]), "--step-length", "0.1", "--no-step-log"])
    try:
        backend.add_vehicle_type("t", 3.0, 1.6, 2.5)
        backend.add_vehicle("ego", ["AB", "BC"], 0.0, "t")
        while not backend.has_vehicle("ego"):
            backend.step()
        backend.take_control("ego")
        backend.place("ego", 120.0, -1.7, 0.02, 7.5, "AB", 1)
        backend.step()
        x, y, yaw, speed = backend.pose("ego")
        assert (x, y) == pytest.approx((120.0, -1.7), abs=1e-6)
        assert yaw == pytest.approx(0.02, abs=1e-9)
        assert speed == pytest.approx(7.5, abs=1e-9)
    finally:
        backend.close()


def test_a_junction_the_route_crosses_twice_is_never_mapped_by_route(networks):
    """Mode 7 (map onto the route) is used inside a junction only on the links SUMO's own
    route lookup finds, and on none of a junction crossed twice: there the nearest lane of
    the route may be the other crossing's link."""
    # B1 crossed eastbound, then, round the block below, northbound
    route = ("A1B1", "B1C1", "C1C0", "C0B0", "B0B1", "B1B2")
    backend = ApiBackend("libsumo", cog_to_front=FRONT)
    backend.start(["-n", str(networks["grid3"]), "--step-length", "0.1", "--no-step-log"])
    try:
        links = backend._route_links(route)
        net = read_net(networks["grid3"])
        assert links and all(not edge.startswith(":B1_") for edge in links)
        for before, after in (("B1C1", "C1C0"), ("C1C0", "C0B0"), ("C0B0", "B0B1")):
            via = net.getEdge(before).getConnections(net.getEdge(after))[0].getViaLaneID()
            assert via.rsplit("_", 1)[0] in links
    finally:
        backend.close()


def test_a_route_sumo_replaced_after_a_misplacement_is_put_back(nets):
    """Placed on the link to the bus-only BC (a lane off its route), SUMO replaces the
    ego's route by that link's two edges; the placements after it, back on its way, put
    the whole route back."""
    net = read_net(nets["bus"])
    route = ("AB", "BD", "DC", "CE")
    wrong = net.getLane(net.getEdge("AB").getConnections(net.getEdge("BC"))[0].getViaLaneID())
    backend = ApiBackend("libsumo", cog_to_front=FRONT)
    backend.start(["-n", str(nets["bus"]), "--step-length", "0.1", "--no-step-log"])
    try:
        backend.add_vehicle_type("t", 4.6, 1.8, 2.5)
        backend.add_vehicle("ego", list(route), 0.0, "t")
        while not backend.has_vehicle("ego"):
            backend.step()
        backend.take_control("ego")
        v = backend.api.vehicle

        def place_on(lane, at: float) -> None:
            (ax, ay), (bx, by) = lane.getShape()[0], lane.getShape()[-1]
            yaw = math.atan2(by - ay, bx - ax)
            fx, fy = ax + at * (bx - ax), ay + at * (by - ay)
            x, y = front_bumper_to_cog(fx, fy, yaw, FRONT)
            backend.place("ego", x, y, yaw, 5.0, lane.getEdge().getID(), lane.getIndex())
            backend.step()

        place_on(wrong, 0.5)
        assert v.getLaneID("ego") == wrong.getID()
        assert tuple(v.getRoute("ego")) != route  # SUMO's own doing
        for at in (0.3, 0.4, 0.5):
            place_on(net.getLane("BD_0"), at)
        assert v.getLaneID("ego") == "BD_0"
        here = v.getRouteIndex("ego")
        assert tuple(v.getRoute("ego")[here:]) == route[1:]
        assert backend.routes_restored("ego") == 1
    finally:
        backend.close()


def test_curve_of_known_radius_is_tracked_on_the_lane(networks, tmp_path):
    summary, rows = run(networks["curve"], tmp_path, density=0.0, duration=120.0,
                        ego={"route": ["AB", "BC", "CD"]})
    assert summary["route_completed"] and summary["collisions"] == 0
    t, lat = col(rows, "time_s"), col(rows, "err_lat_m")
    settled = t > t[0] + 5.0
    assert np.abs(lat[settled]).max() < 0.1
    # an independent check: distance of the logged CoG to the lane shapes read by sumolib
    net = read_net(networks["curve"])
    centre = LineString([p for e in ("AB", "BC", "CD") for p in net.getLane(f"{e}_0").getShape()])
    x, y = col(rows, "x_m"), col(rows, "y_m")
    dist = np.array([centre.distance(Point(a, b)) for a, b in zip(x, y, strict=True)])
    assert dist[settled].max() < 0.1
    on_arc = (x > 65) & (y < 35)  # the middle of the arc: yaw rate = v / R
    v, w = col(rows, "speed_mps")[on_arc], col(rows, "yaw_rate_radps")[on_arc]
    assert np.median(w / v) == pytest.approx(1 / 40.0, rel=0.05)


def test_slow_leader_is_followed_with_a_positive_gap(networks, tmp_path):
    folder = networks["straight"].parent
    (folder / "leader.rou.xml").write_text(
        '<routes>\n<vType id="slow" maxSpeed="3.0" sigma="0" lcKeepRight="0" '
        'lcSpeedGain="0" lcStrategic="-1"/>\n<route id="r" edges="AB BC"/>\n'
        '<vehicle id="lead" type="slow" route="r" depart="0" departPos="60" departLane="1" '
        'departSpeed="0"/>\n'
        # the same beside it: no faster lane to change to for speed (``lane_change``)
        '<vehicle id="beside" type="slow" route="r" depart="0" departPos="60" departLane="0" '
        'departSpeed="0"/>\n</routes>\n')
    summary, rows = run(networks["straight"], tmp_path, density=0.0, duration=100.0,
                        routes=[str(folder / "leader.rou.xml")],
                        ego={"route": ["AB", "BC"], "depart": 2.0})
    assert summary["collisions"] == 0 and summary["speed_lane_changes"] == 0
    gap = col(rows, "leader_gap_m")
    following = np.isfinite(gap)
    assert following.sum() > 200  # it caught up and followed for at least 20 s
    assert gap[following].min() > 0.0
    speed = col(rows, "speed_mps")[following]
    assert speed[-100:].max() < 3.3  # no faster than the leader once behind it
    # the ego carries SUMO's SSM device; catching up smoothly is no serious conflict
    assert (tmp_path / "ssm.xml").is_file()
    assert summary["ssm_serious_conflicts"] == 0
    assert summary["min_ttc_s"] is None or summary["min_ttc_s"] >= 1.5


def test_the_path_knows_the_stop_line_and_link_of_its_signal(networks):
    from sumo_lpv.config import PlannerConfig
    from sumo_lpv.ego import reference_path

    net = read_net(networks["signalled"])
    path = reference_path(net, ["AB", "BC"], VehicleParams(), PlannerConfig())
    (line,) = path.stop_lines
    assert (line.signal, line.link) == ("B", 0)
    x, y = path.path.at(line.s)[:2]
    end_x, end_y = net.getLane("AB_0").getShape()[-1]
    assert math.hypot(x - end_x, y - end_y) < 0.3
    assert path.stop_line_after(line.s - 1.0) == line and path.stop_line_after(line.s) is None


def test_red_light_stop_wait_and_go(networks, tmp_path):
    summary, rows = run(networks["signalled"], tmp_path, density=0.0, duration=120.0,
                        ego={"route": ["AB", "BC"]})
    assert summary["route_completed"]
    assert summary["red_light_violations"] == 0 and summary["collisions"] == 0
    net = read_net(networks["signalled"])
    stop_line = net.getLane("AB_0").getShape()[-1][0]
    t, x, yaw = col(rows, "time_s"), col(rows, "x_m"), col(rows, "yaw_rad")
    front = x + FRONT * np.cos(yaw)
    red = t < 45.0
    assert front[red].max() < stop_line  # waited before the line while red
    speed = col(rows, "speed_mps")
    stopped = np.flatnonzero(red & (front > stop_line - 5.0) & (speed == 0.0))
    assert len(stopped) and t[stopped[0]] < 40.0  # came to rest at the line ...
    waiting = (t >= t[stopped[0]]) & red
    assert np.abs(speed[waiting]).max() == 0.0  # ... and stood still until green
    numeric = [name for name in TRAJECTORY_COLUMNS[:17]]
    assert all(np.isfinite(col(rows, n)).all() for n in numeric)
    assert front.max() > stop_line + 50  # and went on when green


def test_a_red_light_run_is_counted_once(networks):
    """The light at B turns red without amber when the ego is 4 m before its stop line at
    speed: it cannot stop, crosses once, and that is one violation, in the step it crossed
    (a look one step old counted it twice)."""
    import libsumo

    with attached(libsumo, networks["signalled"], ["AB", "BC"]) as ego:
        libsumo.trafficlight.setRedYellowGreenState("B", "G")
        (line,) = ego.driver.path.stop_lines
        violations, turned = [], False
        while ego.driver.s + ego.driver.front < line.s + 20.0:
            assert libsumo.simulation.getTime() < 60.0
            libsumo.simulationStep()
            before = ego.driver.s + ego.driver.front
            if ego.step().passed_red:
                violations.append((before, ego.driver.s + ego.driver.front))
            if not turned and ego.driver.s + ego.driver.front > line.s - 4.0:
                assert ego.driver.speed > 5.0
                libsumo.trafficlight.setRedYellowGreenState("B", "r")
                turned = True
        assert len(violations) == 1
        assert violations[0][0] <= line.s < violations[0][1]


def test_at_amber_a_car_that_would_reach_the_line_only_on_red_stops(tmp_path):
    """The light at B turns amber (3 s) as soon as the ego at full speed can no longer stop
    comfortably (max_decel) before its line; the street 10 m past the line is slow, so
    going on it would slow down and cross the line after the red: it stops before the
    line instead, and the time SUMO gives for the amber's end is what told it (reading no
    time, it crossed on red, 3.2 s after the amber began)."""
    import libsumo
    import sumo_networks

    net = sumo_networks.signal_before_slow_street(tmp_path / "net")
    with attached(libsumo, net, ["AB", "BC", "CD"]) as ego:
        (line,) = ego.driver.path.stop_lines
        comfortable = ego.driver.planner_config.max_decel
        margin = ego.driver.planner_config.stop_line_margin
        amber_at, violations, speeds = None, 0, []
        while libsumo.simulation.getTime() < 40.0:
            libsumo.simulationStep()
            violations += ego.step().passed_red
            out, speed = line.s - ego.driver.s - ego.driver.front, ego.driver.speed
            if amber_at is None and speed * speed > 2.0 * comfortable * (out - margin):
                assert speed > 13.0  # at full speed, before it slows for the street
                libsumo.trafficlight.setPhase("B", 1)
                amber_at = libsumo.simulation.getTime()
                assert ego.driver.backend.time_to_switch("B") == pytest.approx(3.0)
            if amber_at is not None:
                speeds.append(speed)
        assert amber_at is not None and violations == 0
        assert 0.0 < out < margin + 0.5 and speeds[-1] == 0.0  # stands at the line
        assert libsumo.trafficlight.getRedYellowGreenState("B") == "r"


def test_grid_with_traffic_completes_without_collision_and_repeats(networks, tmp_path):
    first, _ = run(networks["grid3"], tmp_path / "a", density=40.0, seed=7, duration=400.0)
    assert first["route_completed"] and first["collisions"] == 0
    assert first["mean_vehicles"] > 3
    # SSM: the ego alone carries the device, so every logged conflict is the ego's own
    ssm = (tmp_path / "a" / "ssm.xml").read_text()
    assert set(re.findall(r'<conflict [^>]*ego="([^"]*)"', ssm)) <= {"ego"}
    second, _ = run(networks["grid3"], tmp_path / "b", density=40.0, seed=7, duration=400.0)
    assert (tmp_path / "a" / "trajectory.csv").read_bytes() == \
        (tmp_path / "b" / "trajectory.csv").read_bytes()
    assert second["distance_m"] == first["distance_m"]


def test_trajectory_columns_are_exactly_the_documented_ones(networks, tmp_path):
    run(networks["signalled"], tmp_path, density=0.0, duration=10.0, ego={"route": ["AB", "BC"]})
    with open(tmp_path / "trajectory.csv") as f:
        header = f.readline().strip().split(",")
    assert header == list(TRAJECTORY_COLUMNS)
    documented = ("time_s,x_m,y_m,yaw_rad,speed_mps,slip_rad,yaw_rate_radps,force_n,"
                  "steer_rad,x_ref_m,y_ref_m,yaw_ref_rad,speed_ref_mps,yaw_rate_ref_radps,"
                  "err_long_m,err_lat_m,err_yaw_rad,edge,lane,leader_id,leader_gap_m,tls_state")
    assert header == documented.split(",")


def cli(*args, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "sumo_lpv.cli", *args], capture_output=True,
                          text=True, cwd=cwd)


@pytest.mark.slow
def test_cli_run_on_a_network_folder_writes_every_output_and_replays(tmp_path):
    root = Path(__file__).resolve().parents[1]
    out = tmp_path / "run"
    done = cli("run", str(root / "networks" / "barcelona_grid"), "--duration", "25",
               "--density", "10", "--out", str(out), "--quiet")
    assert done.returncode == 0, done.stderr
    assert len(done.stdout.strip().splitlines()) == 1
    for name in ("trajectory.csv", "summary.json", "config.toml"):
        assert (out / name).is_file()
    assert {p.name for p in (out / "plots").glob("*.png")} == {
        "map.png", "speed.png", "yaw_rate.png", "errors.png", "controls.png"}
    import json

    summary = json.loads((out / "summary.json").read_text())
    for key in ("controller", "network", "seed", "density", "sim_time_s", "wall_time_s",
                "distance_m", "route_completed", "rmse_speed_mps", "rmse_yaw_rate_radps",
                "rmse_lat_m", "max_abs_lat_m", "max_abs_speed_err_mps", "collisions",
                "red_light_violations", "teleports", "scheduling_clamped_steps",
                "mean_vehicles"):
        assert key in summary, key
    replay = tmp_path / "replay"
    again = cli("run", str(out / "config.toml"), "--out", str(replay), "--quiet", "--no-plots")
    assert again.returncode == 0, again.stderr
    assert (replay / "trajectory.csv").read_bytes() == (out / "trajectory.csv").read_bytes()
    redraw = cli("plot", str(out))
    assert redraw.returncode == 0 and "map.png" in redraw.stdout


@pytest.mark.parametrize("case", ["missing", "unreadable", "malformed", "unknown_key",
                                  "not_connected", "no_such_edge", "negative_density"])
def test_bad_input_is_one_clear_line_and_exit_code_2(case, networks, tmp_path):
    net = networks["straight"]
    scenario = tmp_path / "s.toml"
    args = []
    if case == "missing":
        args, expect = [str(tmp_path / "nothing.net.xml")], ["nothing.net.xml"]
    elif case == "unreadable":
        bad = tmp_path / "bad.net.xml"
        bad.write_text("<net><edge id='x'")
        args, expect = [str(bad)], ["bad.net.xml", "'network'"]
    elif case == "malformed":
        scenario.write_text("network = [unclosed\n")
        args, expect = [str(scenario)], ["s.toml", "malformed"]
    elif case == "unknown_key":
        scenario.write_text(f'network = "{net}"\n[planner]\nmax_sped = 3\n')
        args, expect = [str(scenario)], ["s.toml", "planner.max_sped"]
    elif case == "not_connected":
        scenario.write_text(f'network = "{net}"\n[ego]\nroute = ["BC", "AB"]\n')
        args, expect = [str(scenario)], ["s.toml", "'ego'", "not connected"]
    elif case == "no_such_edge":
        args, expect = [str(net), "--ego-route", "AB,XY"], ["straight.net.xml", "'ego'", "XY"]
    else:
        args, expect = [str(net), "--density", "-1"], ["straight.net.xml", "'density'"]
    done = cli("run", *args, "--out", str(tmp_path / "out"), "--quiet", "--no-plots")
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in done.stderr, done.stderr
    for text in expect:
        assert text in lines[0], (text, lines[0])


@pytest.mark.parametrize("module", ["libsumo", "traci"])
def test_attach_drives_a_vehicle_of_our_own_loop(module, networks):
    """libsumo: ego.step() after each simulationStep(); traci: as a StepListener."""
    import importlib

    api = importlib.import_module(module)
    with attached(api, networks["curve"], ["AB", "BC", "CD"]) as ego:
        if module == "traci":
            api.addStepListener(ego.listener())
        while not ego.finished and api.simulation.getTime() < 120:
            api.simulationStep()
            if module == "libsumo":
                ego.step()
        assert ego.finished
        state = ego.driver.plant.state
        api.simulationStep()  # the last placement takes effect
        x, y, yaw, _ = ego.backend.pose("veh0")
        assert (x, y) == pytest.approx((state.x, state.y), abs=1e-6)
        assert yaw == pytest.approx(state.yaw, abs=1e-9)
        assert y > 80.0  # at the end of CD, 60 m north of the arc


def test_traci_backend_runs_the_same_ego(networks, tmp_path):
    libsumo_run, _ = run(networks["signalled"], tmp_path / "lib", density=0.0, duration=60.0,
                         ego={"route": ["AB", "BC"]})
    traci_run, _ = run(networks["signalled"], tmp_path / "traci", density=0.0, duration=60.0,
                       ego={"route": ["AB", "BC"]}, sumo={"backend": "traci"})
    assert traci_run["status"] == libsumo_run["status"]
    assert (tmp_path / "traci" / "trajectory.csv").read_bytes() == \
        (tmp_path / "lib" / "trajectory.csv").read_bytes()


def test_sumocfg_target_with_its_own_traffic(networks, tmp_path):
    """... with the output folder given relative to where the user is: SUMO reads the
    paths of a command line with ``-c`` relative to the file's folder; the file's verbose
    console options are set off (the run's own line reports, as for a network)."""
    folder = networks["grid3"].parent
    (folder / "flow.rou.xml").write_text(
        '<routes>\n<flow id="f" begin="0" end="300" period="6" from="A0B0" to="C2C1"/>\n'
        '</routes>\n')
    (folder / "grid3.sumocfg").write_text(
        '<configuration>\n<input>\n<net-file value="grid3.net.xml"/>\n'
        '<route-files value="flow.rou.xml"/>\n</input>\n<report>\n<verbose value="true"/>\n'
        '<duration-log.statistics value="true"/>\n</report>\n</configuration>\n')
    done = cli("run", str(folder / "grid3.sumocfg"), "--ego-from", "A0B0", "--ego-to", "C2C1",
               "--duration", "200", "--out", "out", "--quiet", "--no-plots", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[-1].startswith("completed")
    assert "Loading" not in done.stdout and "Performance" not in done.stdout
    import json

    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["route_completed"] and summary["collisions"] == 0
    assert summary["mean_vehicles"] > 2  # the flow of the user's own route file
