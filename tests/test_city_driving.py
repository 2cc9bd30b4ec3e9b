"""What real city scenarios ask of a run, on small synthetic networks (libsumo): a user's
whole .sumocfg, vehicle classes, turnarounds, sharp corners, close signals, a blocked road."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from sumo_lpv.config import load_scenario
from sumo_lpv.run import execute
from sumo_lpv.vehicle import BodyGeometry, VehicleParams

FRONT = BodyGeometry().cog_to_front(VehicleParams())




def cli(*args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "sumo_lpv.cli", "run", *args, "--quiet",
                           "--no-plots"], capture_output=True, text=True)


def run(target: Path, out: Path, **overrides) -> tuple[dict, list[dict]]:
    import csv

    overrides.setdefault("output", {"plots": False})
    summary = execute(load_scenario(target, overrides), out).summary
    with open(out / "trajectory.csv", newline="") as f:
        return summary, list(csv.DictReader(f))


def refused(done: subprocess.CompletedProcess, *words: str) -> None:
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in done.stderr, done.stderr
    for word in words:
        assert word in lines[0], (word, lines[0])


def test_a_sumocfg_with_additional_files_loads_and_its_options_count(networks, tmp_path):
    """Vehicle types, a bus stop and a signal program of the user's additional file, its
    time window and ignore-route-errors all count (SUMO refuses each of them otherwise)."""
    net = networks["signalled"]  # its own program: red 45 s, green 60 s, amber 3 s
    folder = tmp_path / "cfg"
    folder.mkdir()
    (folder / "types.add.xml").write_text(
        '<additional>\n<vType id="private" vClass="passenger" maxSpeed="8"/>\n'
        '<busStop id="stop" lane="BC_0" startPos="100" endPos="120"/>\n'
        '<tlLogic id="B" type="static" programID="always_green" offset="0">'
        '<phase duration="1000" state="G"/></tlLogic>\n</additional>\n')
    (folder / "cars.rou.xml").write_text(
        '<routes>\n<flow id="f" type="private" begin="100" end="400" period="15" '
        'from="AB" to="BC"/>\n<vehicle id="bad" depart="100"><route edges="BC AB"/></vehicle>\n'
        '</routes>\n')
    config = folder / "city.sumocfg"
    config.write_text(
        f'<configuration>\n<input><net-file value="{net}"/>'
        '<route-files value="cars.rou.xml"/><additional-files value="types.add.xml"/></input>\n'
        '<time><begin value="100"/><end value="200"/></time>\n'
        '<processing><ignore-route-errors value="true"/></processing>\n</configuration>\n')
    done = cli(str(config), "--ego-route", "AB,BC", "--out", str(tmp_path / "out"))
    assert done.returncode == 0, done.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    rows = (tmp_path / "out" / "trajectory.csv").read_text().splitlines()[1:]
    times = np.array([float(r.split(",")[0]) for r in rows])
    x = np.array([float(r.split(",")[1]) for r in rows])
    assert times[0] >= 100.0 and times[-1] <= 200.0 + 1e-6  # the file's time window
    # the network's own program is red from 108 s to 153 s; the file's is always green
    assert times[np.argmax(x > 150.0)] < 140.0
    assert summary["mean_vehicles"] > 1.5  # the file's own traffic drives beside the ego
    assert summary["collisions"] == 0 and summary["red_light_violations"] == 0


def test_routes_and_lanes_for_a_passenger_car_avoid_the_bus_edge_and_lane(nets, tmp_path):
    summary, rows = run(nets["bus"], tmp_path / "run", density=0.0, duration=200.0,
                        ego={"from": "AB", "to": "CE"})
    assert summary["route_completed"] and summary["no_lane_steps"] == 0
    assert {r["edge"] for r in rows} >= {"BD", "DC"}  # round by the detour
    assert not any(r["edge"] == "AB" and r["lane"] == "0" for r in rows)  # not the bus lane
    refused(cli(str(nets["bus"]), "--ego-route", "AB,BC,CE", "--out", str(tmp_path / "x")),
            "'BC'", "passenger")


def test_a_dead_end_turnaround_is_driven_when_wide_and_refused_when_narrow(nets, tmp_path):
    summary, _ = run(nets["wide"], tmp_path / "wide", density=0.0, duration=200.0,
                     ego={"route": ["AB", "BA"]})
    assert summary["route_completed"] and summary["collisions"] == 0
    assert summary["no_lane_steps"] == 0 and summary["max_lane_offset_m"] <= 2.0
    refused(cli(str(nets["narrow"]), "--ego-route", "AB,BA", "--out", str(tmp_path / "n")),
            "'AB'", "turn")
    assert not (tmp_path / "n" / "summary.json").exists()  # refused before it started


# s: when the first of three cars on each of AB's lanes 1 and 2 departs (main before: 5 s,
# two collisions, the ego hit as it turned round across lane 2; 7 s, a serious conflict)
@pytest.mark.parametrize("first", [5.0, 7.0])
def test_a_turnaround_from_a_lane_further_right_yields_to_the_lanes_it_sweeps(tmp_path,
                                                                             first):
    """On turnaround_across the ego turns round at B from AB's lane 0 (its half circle;
    SUMO's turnaround is from lane 2) while cars go straight on to C on lanes 1 and 2,
    keeping their lanes: it waits for them (the links it sweeps across have priority) and
    then turns round: no collision, no serious SSM conflict."""
    import sumo_networks

    from sumo_lpv.sumo.network import choose_lanes, read_net

    net = sumo_networks.turnaround_across(tmp_path / "net")
    assert choose_lanes(read_net(net), ["AB", "BA"], "passenger")[0] == (0, 0)
    routes = tmp_path / "straight_on.rou.xml"
    routes.write_text(
        '<routes>\n<vType id="k" length="5" maxSpeed="13.89" accel="2" lcStrategic="0" '
        'lcSpeedGain="0" lcKeepRight="0" lcCooperative="0"/>\n' + "".join(
            f'<vehicle id="s{lane}_{k}" type="k" depart="{first + k}" departLane="{lane}" '
            f'departSpeed="max"><route edges="AB BC"/></vehicle>\n'
            for k in range(3) for lane in (1, 2)) + "</routes>\n")
    summary, _ = run(net, tmp_path / "run", density=0.0, duration=80.0, stuck_after=30.0,
                     routes=[str(routes)], ego={"route": ["AB", "BA"]})
    assert summary["route_completed"] and summary["collisions"] == 0
    assert summary["ssm_serious_conflicts"] == 0 and summary["junction_yielded"] >= 1


@pytest.mark.parametrize("name", ["corner", "acute", "two_way"])  # 90, 135, 90 deg
def test_at_a_sharp_corner_the_bumper_stays_within_2_m_of_its_lane(nets, tmp_path, name):
    summary, _ = run(nets[name], tmp_path / "run", density=0.0, duration=120.0,
                     ego={"route": ["AB", "BC"]})
    assert summary["route_completed"]
    assert summary["no_lane_steps"] == 0 and summary["off_route_steps"] == 0
    assert summary["max_lane_offset_m"] <= 2.0
    assert 0.0 < summary["max_path_offset_m"] <= 2.0


def test_sumo_has_the_ego_on_its_route_where_lanes_meet_at_kinks(tmp_path):
    """Seed 2's route on a spider web: at the kink where a junction's lane meets the next
    edge SUMO had the front bumper on no lane (it lies beyond the one and before the other),
    and where links of one lane start alike on the link the ego did not take, its route
    replaced for 1.6 s."""
    import sumo_networks

    net = sumo_networks.spider(tmp_path / "net")
    summary, _ = run(net, tmp_path / "run", density=0.0, duration=300.0, seed=2,
                     ego={"min_route_length": 600.0})
    assert summary["route_completed"] and summary["collisions"] == 0
    assert summary["no_lane_steps"] == 0 and summary["off_route_steps"] == 0
    assert summary["routes_restored"] == 0 and summary["max_lane_offset_m"] <= 2.0


def test_of_two_signals_7_m_apart_the_ego_stops_at_the_red_one(nets, tmp_path):
    from sumo_lpv.sumo.network import read_net

    summary, rows = run(nets["signals"], tmp_path / "run", density=0.0, duration=120.0,
                        ego={"route": ["AB", "BC", "CD"]})
    assert summary["route_completed"] and summary["red_light_violations"] == 0
    line_c = read_net(nets["signals"]).getLane("BC_0").getShape()[-1][0]
    t = np.array([float(r["time_s"]) for r in rows])
    x = np.array([float(r["x_m"]) for r in rows])
    yaw = np.array([float(r["yaw_rad"]) for r in rows])
    front = x + FRONT * np.cos(yaw)
    red = t < 40.0
    assert front[red].max() < line_c  # waited before C's line while C was red ...
    assert front[red].max() > line_c - 6.0  # ... past B's (green) line, at C's
    assert front.max() > line_c + 100.0


def test_a_blocked_road_ends_the_run_as_stuck_with_the_reason(nets, tmp_path):
    folder = nets["straight"].parent
    (folder / "blocker.rou.xml").write_text(
        '<routes>\n<route id="r" edges="AB BC"/>\n'
        '<vehicle id="broken" route="r" depart="0" departPos="150" departLane="0">'
        '<stop lane="AB_0" endPos="160" duration="10000"/></vehicle>\n'
        '<vehicle id="broken2" route="r" depart="0" departPos="150" departLane="1">'
        '<stop lane="AB_1" endPos="160" duration="10000"/></vehicle>\n</routes>\n')
    summary, _ = run(nets["straight"], tmp_path / "run", density=0.0, duration=400.0,
                     stuck_after=30.0, routes=[str(folder / "blocker.rou.xml")],
                     ego={"route": ["AB", "BC"]})
    assert summary["status"] == "stuck"
    assert summary["stuck_reason"] == "leader standing"
    assert summary["sim_time_s"] < 120.0 and summary["collisions"] == 0
