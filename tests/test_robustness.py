"""Plant, sensor and actuator departures (``plant_io``) and how the controllers cope with
them on the paper-like circuit (issue 14's acceptance, as stability and ordering)."""

from __future__ import annotations

import numpy as np
import pytest

from sumo_lpv.circuit import drive_circuit
from sumo_lpv.config import ConfigError, scenario_from_dict
from sumo_lpv.control.registry import NAMES
from sumo_lpv.planning.slip import SteadySlip
from sumo_lpv.planning.speed_profile import SpeedLimits
from sumo_lpv.planning.synthetic import paper_circuit
from sumo_lpv.planning.trajectory import Trajectory
from sumo_lpv.plant_io import Robustness, apply_commands, plant_io, reset_io, sense
from sumo_lpv.vehicle.disturbances import ActuatorLimits, PlantScale, SensorNoise
from sumo_lpv.vehicle.model import PlantConstants, VehicleState
from sumo_lpv.vehicle.params import VehicleParams

P = VehicleParams()
NOISE = SensorNoise(position_m=0.05, yaw_rad=0.005, speed_mps=0.05, yaw_rate_radps=0.005)
WET = Robustness(plant=PlantScale(cornering_stiffness=0.5))
LOADED_WET = Robustness(plant=PlantScale(mass=1.5, cornering_stiffness=0.5))
PLANT_CONTROLLERS = tuple(n for n in NAMES if n != "sumo")


def test_plant_scale_changes_only_the_named_parameters():
    true = PlantScale(mass=1.5, cornering_stiffness=0.5, drag=2.0).apply(P)
    assert true.mass == pytest.approx(1.5 * P.mass)
    assert true.cornering_stiffness == pytest.approx(0.5 * P.cornering_stiffness)
    assert true.drag_factor == pytest.approx(2.0 * P.drag_factor)
    assert true.friction_force == pytest.approx(1.5 * P.friction_force)  # mu M g
    assert (true.yaw_inertia, true.a, true.b) == (P.yaw_inertia, P.a, P.b)


def test_steering_delay_holds_each_command_for_its_samples_then_applies_it():
    io = plant_io(Robustness(actuators=ActuatorLimits(steer_delay_s=0.05)), P, 0.01)
    reset_io(io, VehicleState(), seed=1)
    c = PlantConstants.of(P)
    applied = [apply_commands(io, 100.0 * k, 0.01 * k, c) for k in range(1, 9)]
    assert [f for f, _ in applied] == [100.0 * k for k in range(1, 9)]  # force: no delay
    assert [s for _, s in applied] == pytest.approx([0.0] * 5 + [0.01, 0.02, 0.03])


def test_steering_rate_limit_and_actuator_limits():
    io = plant_io(Robustness(actuators=ActuatorLimits(steer_rate_max_radps=1.0)), P, 0.01)
    reset_io(io, VehicleState(), seed=1)
    c = PlantConstants.of(P)
    steps = [apply_commands(io, 1e5, 1.0, c) for _ in range(3)]
    assert [s for _, s in steps] == pytest.approx([0.01, 0.02, 0.03])
    assert steps[0][0] == P.max_force


def noisy_estimates(seed: int, samples: int = 200) -> tuple[np.ndarray, np.ndarray]:
    """(raw position errors, estimate position errors) [m] of a car at rest."""
    io = plant_io(Robustness(sensors=NOISE), P, 0.01)
    state = VehicleState(3.0, -2.0, 0.3, 0.0, 0.0, 0.0)
    reset_io(io, state, seed)
    x = np.array(state)
    raw, est = [], []
    for _ in range(samples):
        seen = sense(io, x)
        raw.append(io.measured[0] - x[0])
        est.append(seen.x - x[0])
        apply_commands(io, -500.0, 0.0, PlantConstants.of(P))
    return np.array(raw), np.array(est)


def test_sensor_noise_is_seeded_and_the_estimate_filters_it():
    raw, est = noisy_estimates(seed=7)
    again, _ = noisy_estimates(seed=7)
    other, _ = noisy_estimates(seed=8)
    assert np.array_equal(raw, again) and not np.array_equal(raw, other)
    assert np.std(raw) == pytest.approx(0.05, rel=0.2)
    assert np.sqrt(np.mean(est[100:] ** 2)) < 0.3 * np.std(raw)


def test_exact_sensors_show_the_plant_state_itself():
    io = plant_io(Robustness(), P, 0.01)
    x = np.array([1.0, 2.0, 0.1, 5.0, 0.01, 0.2])
    assert tuple(sense(io, x)) == tuple(x)


def test_scenario_tables_are_read_and_validated(tmp_path):
    net = tmp_path / "a.net.xml"
    net.write_text("<net/>")
    data = {"network": str(net), "plant": {"mass": 1.5}, "sensors": {"position_m": 0.05},
            "actuators": {"steer_delay_s": 0.1, "steer_rate_max_radps": 2.0}}
    s = scenario_from_dict(data, "x.toml", tmp_path)
    assert s.robustness.plant.mass == 1.5 and s.robustness.sensors.position_m == 0.05
    assert s.robustness.delays_s == (0.0, 0.1)
    assert s.actuators.steer_rate_max_radps == 2.0
    for table, key, value in (("plant", "mass", 0.0), ("sensors", "yaw_rad", -1.0),
                              ("actuators", "steer_delay_s", 5.0),
                              ("plant", "grip", 1.0)):
        with pytest.raises(ConfigError, match=rf"x\.toml: .*'{table}\.{key}'"):
            scenario_from_dict({"network": str(net), table: {key: value}}, "x.toml", tmp_path)


def test_simulate_gives_geometric_trackers_their_path():
    m = drive_circuit("stanley").metrics
    assert m.rmse_lat_m < 0.1 and m.max_abs_lat_m < 0.5


def test_nominal_circuit_beats_the_paper_cascade_and_is_smooth():
    m = drive_circuit("lpv").metrics
    paper = drive_circuit("lpv-paper").metrics
    assert m.rmse_lat_m <= 0.0052 and m.rmse_speed_mps <= 0.005
    assert m.rms_lat_jerk_mps3 <= 1.0 and m.rmse_yaw_rate_radps <= 0.0025
    assert m.rmse_lat_m < paper.rmse_lat_m and m.rmse_speed_mps < paper.rmse_speed_mps
    assert m.saturated_steps == 0 and m.scheduling_clamped_steps == 0


def test_the_planned_yaw_rate_has_no_steps_and_is_the_rate_of_the_planned_yaw():
    params = VehicleParams()
    trajectory = Trajectory.plan(paper_circuit(), SpeedLimits(), SteadySlip.of(params))
    refs = [trajectory.reference(t) for t in trajectory.t]
    yaw = np.array([r.yaw for r in refs])
    omega = np.array([r.yaw_rate for r in refs])
    dt = trajectory.dt
    # the steady-state sideslip taken on the curvature itself steps by v dkappa/ds (b - c
    # v^2) at every clothoid end: up to 0.05 rad/s in one 0.01 s sample on this circuit
    assert np.abs(np.diff(omega)).max() < 0.005
    assert np.gradient(yaw, dt)[1:-1] == pytest.approx(omega[1:-1], abs=1e-3)
    steady = SteadySlip.of(params)  # where the curvature holds, the steady sideslip
    arc = [r for r in refs if abs(r.curvature) > 0.01 and r.speed > 1.0]
    assert max(abs(r.sideslip - r.curvature * (steady.b - steady.c * r.speed ** 2))
               for r in arc[len(arc) // 2:len(arc) // 2 + 50]) < 1e-4


def test_steering_delay_needs_the_prediction():
    delayed = Robustness(actuators=ActuatorLimits(steer_delay_s=0.1))
    m = drive_circuit("lpv", delayed).metrics
    assert m.max_abs_lat_m < 0.1 and m.rmse_lat_m < 0.01
    paper = drive_circuit("lpv-paper", Robustness(actuators=ActuatorLimits(steer_delay_s=0.05)))
    # without it the steering oscillates against its limit for the rest of the lap (it
    # diverged on the reference whose yaw rate stepped at every clothoid end)
    bad = paper.metrics
    assert bad.saturated_steps > 0.1 * bad.steps and bad.rms_lat_jerk_mps3 > 20.0


def test_noisy_sensors():
    m = drive_circuit("lpv", Robustness(sensors=NOISE)).metrics
    assert m.rmse_lat_m <= 0.02 and m.rmse_yaw_rate_radps <= 0.015


@pytest.mark.parametrize("case, limit", [(WET, 0.01), (LOADED_WET, 0.03)])
def test_low_grip(case, limit):
    assert drive_circuit("lpv", case).metrics.rmse_lat_m <= limit


@pytest.mark.slow
@pytest.mark.parametrize("case", [
    Robustness(), WET, LOADED_WET,
    Robustness(plant=PlantScale(rolling_friction=2.0, drag=2.0)),
    Robustness(sensors=NOISE),
    Robustness(actuators=ActuatorLimits(steer_delay_s=0.1)),
], ids=["nominal", "wet", "loaded-wet", "friction-drag", "noise", "delay-100ms"])
def test_lpv_has_the_lowest_lateral_error(case):
    lpv = drive_circuit("lpv", case).metrics.rmse_lat_m
    for name in PLANT_CONTROLLERS:
        if name != "lpv":
            try:
                other = drive_circuit(name, case).metrics
            except FloatingPointError:
                continue  # diverged: lpv is better
            assert lpv < other.rmse_lat_m, name
