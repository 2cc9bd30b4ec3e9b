"""The compiled inner loop, the planner's envelope and the trajectory writer."""

from __future__ import annotations

import csv

import numpy as np
import pytest
from numba import njit

from sumo_lpv.columns import TRAJECTORY_COLUMNS
from sumo_lpv.config import PlannerConfig
from sumo_lpv.control.cascade import LPVCascade
from sumo_lpv.ego import planner_limits
from sumo_lpv.inner_loop import InnerLoop
from sumo_lpv.jit import bind
from sumo_lpv.outputs import TrajectoryWriter
from sumo_lpv.planning.junction import STOP_TOLERANCE
from sumo_lpv.planning.local_planner import (
    WAIT_APPROACH_TIME,
    WAIT_AREA_GAP,
    LocalPlanner,
    Traffic,
    envelope_target,
    follow_target,
    speed_behind,
)
from sumo_lpv.planning.reference_path import ReferencePath
from sumo_lpv.planning.slip import SteadySlip
from sumo_lpv.planning.speed_profile import time_to_reach
from sumo_lpv.planning.synthetic import paper_circuit
from sumo_lpv.vehicle import BicyclePlant, BodyGeometry, VehicleState


def _setup():
    controller = LPVCascade()
    circuit = paper_circuit()
    n = len(circuit.s) // 2  # the first half: curves, the S-bend, no closing point
    path = ReferencePath(np.column_stack([circuit.x[:n], circuit.y[:n]]), np.full(n, 8.33),
                         ("e",) * n, (0,) * n)
    planner = LocalPlanner(path, planner_limits(PlannerConfig()), SteadySlip.of(
        controller.params), controller.sample_time_s)
    x, y, heading, _, _ = path.path.at(0.0)
    plant = BicyclePlant(controller.params, VehicleState(x, y, heading))
    return controller, path, planner, plant


def test_compiled_inner_loop_matches_the_same_loop_in_python():
    """InnerLoop's compiled loop for the cascade against planner.step, controller.step and
    plant.step called one by one from Python: the same numbers."""
    compiled, python = _setup(), _setup()
    traffic = Traffic(leader_gap=60.0, leader_speed=4.0)
    logs = {}
    for name, (controller, path, planner, plant) in (("compiled", compiled),
                                                      ("python", python)):
        rows = []
        s = 0.0
        inner = InnerLoop(planner, controller, plant, 10)
        for _ in range(400):  # 40 s: starts, follows the leader, curves
            planner.update(s, float(plant.x[3]), traffic)
            log = inner.log
            if name == "compiled":
                inner.run(10)
            else:
                for k in range(10):
                    ref = planner.step()
                    state = plant.state
                    force, steer = controller.step(state, ref)
                    log[k, :8] = (*state, force, steer)
                    log[k, 8:13] = (ref.x, ref.y, ref.yaw, ref.speed, ref.yaw_rate)
                    plant.step(force, steer, controller.sample_time_s)
            rows.append(log[:, :13].copy())
            s = path.project(plant.x[0], plant.x[1], s)
        logs[name] = np.vstack(rows)
        assert plant.x[3] > 3.0  # it drove
    np.testing.assert_allclose(logs["compiled"], logs["python"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(compiled[3].x, python[3].x, rtol=0, atol=1e-9)


@njit(cache=False)
def _scaled_sum(a, factor):
    return a.sum() * factor


def test_bound_function_gives_the_dispatcher_results():
    floats = np.arange(4.0)
    bound = bind(_scaled_sum, floats, per_call=(2.0,))
    assert bound(2.0) == _scaled_sum(floats, 2.0) == 12.0
    floats[:] = 1.0  # the bound array is the caller's: updated in place, read as it is now
    assert bound(0.5) == 2.0
    assert bound(3) == 12.0  # a number of another type is converted by value


def test_bind_refuses_arrays_per_call():
    """An array of another dtype than the one bound would be misread: arrays are bound."""
    with pytest.raises(TypeError, match="bundles"):
        bind(_scaled_sum, per_call=(np.arange(4.0), 2.0))


def test_envelope_reaches_a_stop_between_grid_points_exactly():
    grid = np.arange(0.0, 300.0, 1.0)
    cap = np.full(len(grid), 10.0)
    decel, stop = 1.2, 100.4
    for s in (20.0, 60.0, 95.0, 99.9):
        v_here = envelope_target(grid, cap, s, 0.0, 200.0, stop, decel, 0.0)[2]
        allowed = np.sqrt(2.0 * decel * (stop - s))
        assert v_here <= min(10.0, allowed) + 1e-9
        assert v_here >= min(10.0, np.sqrt(2.0 * decel * (stop - np.ceil(s)))) - 1e-9
    _, _, beyond = envelope_target(grid, cap, 101.0, 0.0, 200.0, stop, decel, 0.0)
    assert beyond == 0.0


def test_following_keeps_the_time_headway_on_its_own_speed_and_sets_off_with_the_leader():
    """speed_behind is Krauss's safe speed (v T + v^2/2d = room + v_l^2/2d); following at
    the leader's speed with gap min_gap + T v asks for no acceleration; behind a leader
    setting off from rest the car sets off at once, and closes on a leader as fast as it
    with room to spare."""
    decel, headway, preview = 2.4, 1.2, 0.8
    for room, leader in ((0.0, 0.0), (3.0, 2.0), (10.0, 0.0), (40.0, 13.0)):
        v = speed_behind(room, leader, decel, headway)
        assert v * headway + v * v / (2 * decel) == pytest.approx(
            room + leader * leader / (2 * decel), abs=1e-9)
    for v in (1.0, 5.0, 13.0):
        v_env, a_env, now = follow_target(headway * v, v, v, decel, headway, preview)
        assert v_env == pytest.approx(v) and now == pytest.approx(v)
        assert a_env == pytest.approx(0.0)
    v_env, a_env, now = follow_target(0.2, 1.0, 0.0, decel, headway, preview)
    assert v_env > 0.3 and a_env > 0.0
    v_env, a_env, _ = follow_target(30.0, 10.0, 10.0, decel, headway, preview)
    assert v_env > 10.0 and a_env == pytest.approx(0.0)
    # closing on a slower one: the target is read where the car will be, lower than now
    v_env, a_env, now = follow_target(30.0, 5.0, 12.0, decel, headway, preview)
    assert v_env < now and a_env < 0.0


@pytest.mark.parametrize("speed, follower_speeds", [
    (0.0, (0.3, 1.0, 2.0, 3.0, 3.3)),  # both set off, the follower faster (R4w2)
    (2.9, (8.1, 7.6, 7.0, 6.4, 5.9)),  # a follower coming past (C6n3)
    (2.7, (15.2, 14.9, 14.6, 14.3, 14.0))])  # a fast one coming on (R4w0)
def test_a_changer_with_a_faster_follower_alongside_on_the_target_lane_stops(
        speed, follower_speeds):
    """A car changing lane with a follower on the target lane alongside (side_gap below
    zero, as ``ApiBackend._target_lane_constraint`` gives it) and faster than it: the
    reference never speeds up and has all but stopped within 2.5 s; it drops behind, not
    beside it (the move over follows the path, so a car that drives on moves over). With
    a rate read where no stop keeps the room, the first sped up to 1.1 m/s and the second
    kept 2.2 m/s: bg121 and bg104 of ``follow_target``'s docstring, to the 0.1 m/s; with
    the third followed in its moving frame, as the others with room, it sped up (bg76 of
    ``plan_target``)."""
    n = 201
    path = ReferencePath(np.column_stack([np.linspace(0.0, 200.0, n), np.zeros(n)]),
                         np.full(n, 8.33), ("e",) * n, (0,) * n)
    planner = LocalPlanner(path, planner_limits(PlannerConfig()), None, 0.01, s0=20.0)
    planner.car[:] = (20.0, speed, 0.0)
    speeds = []
    for k in range(25):  # 2.5 s, replanned every 0.1 s
        s, v = float(planner.car[0]), float(planner.car[1])
        planner.update(s, v, Traffic(leader_gap=float("inf"), leader_speed=0.0,
                                     side_gap=-12.0, side_speed=follower_speeds[k // 5]))
        for _ in range(10):
            planner.step()
        speeds.append(float(planner.car[1]))
    assert max(speeds) <= speed + 1e-9
    assert speeds[-1] < 0.1


def test_the_envelope_keeps_its_time_to_a_place_where_it_waits():
    grid = np.arange(0.0, 300.0, 1.0)
    cap = np.full(len(grid), 13.0)
    decel, stop = 2.4, 100.0
    wait_area = stop + WAIT_AREA_GAP
    for s in (60.0, 80.0, 90.0, 95.0, 98.0, 99.5):
        plain = envelope_target(grid, cap, s, 0.0, 200.0, stop, decel, 0.0)[2]
        waiting = envelope_target(grid, cap, s, 0.0, 200.0, stop, decel, 0.0,
                                  wait_area)[2]
        assert waiting <= (wait_area - s) / WAIT_APPROACH_TIME + 1e-9
        assert waiting <= plain + 1e-9
    # far from it, only the braking curve and the cap count
    far = envelope_target(grid, cap, 20.0, 0.0, 200.0, stop, decel, 0.0, wait_area)[2]
    assert far == 13.0


def test_trajectory_writer_formats_and_quotes(tmp_path):
    writer = TrajectoryWriter(tmp_path / "t.csv")
    row = (0.1, *range(16), "edge,1", 2, 'veh"7', float("inf"), "G")
    writer.write(tuple(float(v) if isinstance(v, int) and i < 17 else v
                       for i, v in enumerate(row)))
    writer.close()
    with open(tmp_path / "t.csv", newline="") as f:
        header, values = list(csv.reader(f))
    assert tuple(header) == TRAJECTORY_COLUMNS
    assert values[:3] == ["0.100000", "0.000000", "1.000000"]
    assert values[17:] == ["edge,1", "2", 'veh"7', "", "G"]


@pytest.mark.parametrize("gap", [float("inf"), 25.0])
def test_planner_stops_for_a_red_light_ahead(gap):
    planner = _setup()[2]
    planner.car[:] = (50.0, 6.0, 0.0)
    planner.update(50.0, 6.0, Traffic(leader_gap=gap, leader_speed=6.0, light_distance=40.0,
                                      light_state="r", light_id="J"))
    assert planner.target[2] == pytest.approx(50.0 + 40.0 - planner.limits.stop_line_margin)
    planner.update(50.0, 6.0, Traffic(leader_gap=gap, leader_speed=6.0))
    assert planner.target[2] == pytest.approx(planner.end)


def test_a_junction_stop_holds_a_car_creeping_just_past_it_a_lane_wait_does_not():
    """A car 5 cm past its stop at 0.15 m/s: a junction's stop (with its STOP_TOLERANCE, as
    ``junction.can_stop`` counts it) still holds it; a lane change's wait (no tolerance)
    does not, so the change goes on from there."""
    planner = _setup()[2]
    margin = planner.limits.stop_line_margin
    planner.car[:] = (50.05, 0.15, 0.0)
    junction_stop = Traffic(yield_distance=margin - 0.05,
                            yield_tolerance=STOP_TOLERANCE)
    planner.update(50.05, 0.15, junction_stop)
    assert planner.target[2] == pytest.approx(50.0)
    planner.update(50.05, 0.15, junction_stop._replace(yield_tolerance=0.0))
    assert planner.target[2] == pytest.approx(planner.end)


@pytest.mark.parametrize("speed, out", [(0.41, 0.8), (0.2, 0.3), (6.0, 1.0)])
def test_at_amber_a_car_within_the_margin_stops_before_the_line_if_it_can(speed, out):
    """Amber 3 s, then red, for a reference at ``speed`` ``out`` m from the line, nearer
    than the stop_line_margin (1.5 m): one creeping on (bg474 of ``plan_target``: 0.41 m/s
    0.8 m out) stands before the line, one at 6 m/s cannot stop comfortably and goes on."""
    n = 201
    path = ReferencePath(np.column_stack([np.linspace(0.0, 200.0, n), np.zeros(n)]),
                         np.full(n, 13.89), ("e",) * n, (0,) * n)
    limits = planner_limits(PlannerConfig())
    planner = LocalPlanner(path, limits, None, 0.01, s0=20.0)
    planner.car[:] = (20.0, speed, 0.0)
    line = 20.0 + out
    for k in range(100):  # 10 s, replanned every 0.1 s
        s = float(planner.car[0])
        planner.update(s, float(planner.car[1]), Traffic(
            light_distance=line - s, light_state="y" if k < 30 else "r", light_id="J"))
        for _ in range(10):
            planner.step()
    if speed * speed <= 2.0 * limits.speed.max_decel * out:
        assert planner.car[1] == 0.0 and planner.car[0] <= line
    else:
        assert planner.car[0] > line + 20.0


def test_time_to_reach_drives_the_cap_and_slows_for_it():
    """Constant cap: distance / speed; from rest: the ramp sqrt(2 d / a); a slow stretch
    ahead makes it longer by at least the time the slow stretch itself takes."""
    grid = np.linspace(0.0, 200.0, 401)
    fast = np.full(401, 10.0)
    assert time_to_reach(grid, fast, 20.0, 10.0, 70.0, 1.0, 2.4) == pytest.approx(5.0)
    assert time_to_reach(grid, fast, 20.0, 0.0, 38.0, 1.0, 2.4) == pytest.approx(6.0,
                                                                                 rel=1e-3)
    assert time_to_reach(grid, fast, 20.0, 10.0, 20.0, 1.0, 2.4) == 0.0
    slow = np.where(grid > 60.0, 4.0, 10.0)
    assert time_to_reach(grid, slow, 20.0, 10.0, 70.0, 1.0, 2.4) > 4.0 + 10.0 / 4.0


@pytest.mark.parametrize("street", [13.89, 5.7])
def test_at_amber_a_car_goes_on_only_if_it_reaches_the_line_before_red(street):
    """Amber 3 s, then red, for a reference at 12.7 m/s 27.9 m from the line (a stop at
    max_decel no longer fits, at emergency_decel it does) and a street of ``street`` m/s
    past the line: on a fast street it goes on and crosses during the amber; where it
    would slow down for a slow one and cross on red, it stands before the line (bg148 of
    ``plan_target``: it crossed 3.4 s after the amber began)."""
    n = 401
    x = np.linspace(0.0, 200.0, n)
    line = 20.0 + 27.9
    limit = np.where((x > line) & (x < line + 20.0), street, 13.89)
    path = ReferencePath(np.column_stack([x, np.zeros(n)]), limit, ("e",) * n, (0,) * n)
    planner = LocalPlanner(path, planner_limits(PlannerConfig()), None, 0.01, s0=20.0)
    planner.car[:] = (20.0, 12.7, 0.0)
    crossed = np.inf
    for k in range(100):  # 10 s, replanned every 0.1 s
        s, amber = float(planner.car[0]), k < 30
        planner.update(s, float(planner.car[1]), Traffic(
            light_distance=line - s, light_state="y" if amber else "r", light_id="J",
            light_amber_left=3.0 - 0.1 * k if amber else float("inf")))
        for i in range(10):
            planner.step()
            if crossed == np.inf and planner.car[0] > line:
                crossed = 0.1 * k + 0.01 * (i + 1)
    if street > 12.7:
        assert crossed < 3.0
    else:
        assert crossed == np.inf and planner.car[1] == 0.0


def test_a_car_inserted_as_fast_as_sumo_allows_stops_for_the_red_light():
    """SUMO inserts a car as fast as its driver can still stop for a red light ahead at
    4.5 m/s^2 without a jerk limit (departSpeed="max"); the planner, braking at up to
    emergency_decel with emergency_jerk, and the cascade stop the plant before the line.
    With the comfortable jerk's ramp it crossed (17 fleet cars of one density-40 run)."""
    controller = LPVCascade()
    params = controller.params
    front = BodyGeometry().cog_to_front(params)
    n = 201
    path = ReferencePath(np.column_stack([np.linspace(0.0, 200.0, n), np.zeros(n)]),
                         np.full(n, 13.89), ("e",) * n, (0,) * n)
    planner = LocalPlanner(path, planner_limits(PlannerConfig(), front),
                           SteadySlip.of(params), controller.sample_time_s, s0=20.0)
    speed = 9.86  # m/s, as SUMO inserted such cars on barcelona_grid's 16 m edges
    line = 20.0 + front + speed * speed / (2.0 * 4.5)  # m, the stop line's arc length
    plant = BicyclePlant(params, VehicleState(20.0, 0.0, 0.0, speed))
    controller.follow(path.path)
    controller.reset(plant.state)
    planner.car[:] = (20.0, speed, 0.0)
    inner = InnerLoop(planner, controller, plant, 10)
    s, fronts = 20.0, []
    for _ in range(60):  # 6 s
        planner.update(s, float(plant.x[3]), Traffic(
            leader_gap=float("inf"), leader_speed=0.0, light_distance=line - s - front,
            light_state="r", light_id="J"))
        inner.run(10)
        s = path.project(plant.x[0], plant.x[1], s)
        fronts.append(s + front)
    assert plant.x[3] < 0.05  # it stands ...
    assert max(fronts) < line  # ... before the line


def test_a_lane_change_wait_is_braked_for_late_a_junction_stop_glided_to():
    """At 12 m/s on a straight road, a stop 80 m ahead: the reference glides to a
    junction's stop from there (``speed_profile.STOP_ENGAGE``), not to a lane change's
    wait, which the gap may yet lift: it keeps its speed; held there, it still stands at
    the wait, braking no harder than max_decel (no emergency braking)."""
    n = 401
    path = ReferencePath(np.column_stack([np.linspace(0.0, 400.0, n), np.zeros(n)]),
                         np.full(n, 13.89), ("e",) * n, (0,) * n)
    limits = planner_limits(PlannerConfig())
    stop = 100.0  # m, where the stop is (the car's arc length taken as its front's)
    for wait_only in (False, True):
        planner = LocalPlanner(path, limits, None, 0.01, s0=20.0)
        planner.car[:] = (20.0, 12.0, 0.0)
        speeds, accels = [], []
        for _ in range(300):  # 30 s, replanned every 0.1 s
            s, v = float(planner.car[0]), float(planner.car[1])
            planner.update(s, v, Traffic(yield_distance=stop - s, yield_wait_only=wait_only))
            for _ in range(10):
                planner.step()
            speeds.append(float(planner.car[1]))
            accels.append(float(planner.car[2]))
        if wait_only:
            assert speeds[9] > 11.95  # after 1 s
        else:
            assert speeds[9] < 11.6
        assert speeds[-1] == 0.0
        assert stop - limits.stop_line_margin - 0.5 <= planner.car[0] <= (
            stop - limits.stop_line_margin + 1e-9)
        assert min(accels) >= -limits.speed.max_decel - 1e-9
