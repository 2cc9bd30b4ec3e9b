"""LMI synthesis, verification, the shipped design and its cache."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from sumo_lpv.cli import main
from sumo_lpv.lpv import models
from sumo_lpv.lpv.design import (
    PAPER_DESIGN,
    PAPER_SETTINGS,
    SHIPPED_DESIGN,
    Design,
    DesignSettings,
    KinematicDesignSettings,
    LoopDesign,
    kinematic_vertex_As,
    load_design,
    synthesize_design,
    verify_design,
)
from sumo_lpv.lpv.paper_gains import DYNAMIC_TABLE, KINEMATIC_TABLE, vertex_gains
from sumo_lpv.lpv.synthesis import PoleRegion, SynthesisError, synthesize


@pytest.mark.slow
def test_both_syntheses_solve_and_verify(fresh_design):
    for name in ("kinematic", "dynamic"):
        loop = getattr(fresh_design, name)
        assert loop.status == "optimal", name
        report = fresh_design.verification[name]
        assert report.passed, report.failures
    k = fresh_design.verification["kinematic"]
    assert k.slowest_pole_real <= -0.1 + 1e-6 and k.fastest_pole_real >= -3.0 - 1e-6
    d = fresh_design.verification["dynamic"]
    assert d.slowest_pole_real <= -3.0 + 1e-6
    assert d.spectral_radius < 1.0 and k.spectral_radius < 1.0
    assert d.points == 69 * 37 and k.points == 18 * 15 * 5


def test_kinematic_beta_above_the_feasible_limit_is_a_clear_error():
    settings = KinematicDesignSettings(min_decay=0.2)
    with pytest.raises(SynthesisError, match="infeasible"):
        synthesize(kinematic_vertex_As(settings), models.KINEMATIC_B, np.diag(settings.q),
                   np.diag(settings.r), PoleRegion(0.2, 3.0))


@pytest.mark.slow
def test_vertex_gains_place_the_poles_in_the_strip(fresh_design):
    for A, K in zip(kinematic_vertex_As(fresh_design.settings.kinematic),
                    fresh_design.kinematic.gains, strict=True):
        poles = np.linalg.eigvals(A + models.KINEMATIC_B @ K)
        assert poles.real.max() <= -0.1 + 1e-6
        assert poles.real.min() >= -3.0 - 1e-6


@pytest.mark.slow
def test_verification_catches_a_bad_design():
    settings = DesignSettings()
    zero_k = LoopDesign(settings.kinematic.polytope(), np.zeros((8, 2, 3)), None)
    paper_d = LoopDesign(settings.dynamic.polytope(),
                         vertex_gains(DYNAMIC_TABLE, settings.dynamic.polytope()), None)
    report = verify_design(settings, zero_k, paper_d)
    assert not report["kinematic"].passed  # open loop: poles at 0 and +-j omega
    assert report["kinematic"].slowest_pole_real >= 0.0
    # the paper's dynamic table does not hold at the paper's 0.01 s sampling
    assert not report["dynamic"].passed
    assert report["dynamic"].spectral_radius > 1.0


@pytest.mark.slow
def test_paper_kinematic_table_meets_the_strip():
    settings = DesignSettings()
    paper_k = LoopDesign(settings.kinematic.polytope(),
                         vertex_gains(KINEMATIC_TABLE, settings.kinematic.polytope()), None)
    paper_d = LoopDesign(settings.dynamic.polytope(),
                         vertex_gains(DYNAMIC_TABLE, settings.dynamic.polytope()), None)
    assert verify_design(settings, paper_k, paper_d)["kinematic"].passed


OBJECTIVE_RTOL = 1e-5
"""Objectives of the shipped and a fresh design agree to this (seen: 1e-7 across CPUs)."""
CIRCUIT_RTOL = 0.03
"""Their circuit RMSEs agree to this (seen: 0.8 % for gains 0.84 % apart)."""


def _circuit_rmse(design: Design) -> np.ndarray:
    """(speed, yaw rate, lateral) RMSE of the cascade with ``design`` on the paper circuit."""
    from sumo_lpv.closed_loop import simulate, tracking_metrics
    from sumo_lpv.control.cascade import LPVCascade
    from sumo_lpv.planning.slip import SteadySlip
    from sumo_lpv.planning.speed_profile import SpeedLimits
    from sumo_lpv.planning.synthetic import paper_circuit
    from sumo_lpv.planning.trajectory import Trajectory

    controller = LPVCascade(design=design)
    trajectory = Trajectory.plan(paper_circuit(), SpeedLimits(), SteadySlip.of(design.settings
                                                                               .vehicle))
    m = tracking_metrics(simulate(controller, trajectory, design.settings.vehicle))
    return np.array([m.rmse_speed_mps, m.rmse_yaw_rate_radps, m.rmse_lat_m])


@pytest.mark.slow
def test_shipped_design_is_current_and_verifies(shipped_design, fresh_design):
    """The shipped design is what the default settings give on this machine, in what
    matters: both verify, the objectives agree and so does the closed loop. (The optimum
    is flat: on another CPU the solver lands on gains about 1 % away with the same
    objective, so the gains themselves are not compared.)"""
    assert shipped_design.settings.key() == DesignSettings().key()
    assert shipped_design.passed and fresh_design.passed
    rerun = verify_design(shipped_design.settings, shipped_design.kinematic,
                          shipped_design.dynamic)
    assert all(r.passed for r in rerun.values())
    for name in ("kinematic", "dynamic"):
        shipped, fresh = getattr(shipped_design, name), getattr(fresh_design, name)
        assert shipped.objective_value == pytest.approx(fresh.objective_value,
                                                        rel=OBJECTIVE_RTOL), name
    np.testing.assert_allclose(_circuit_rmse(shipped_design), _circuit_rmse(fresh_design),
                               rtol=CIRCUIT_RTOL)


@pytest.mark.slow
def test_design_round_trips_through_json(fresh_design, tmp_path):
    path = tmp_path / "d.json"
    fresh_design.save(path)
    again = Design.load(path)
    assert np.array_equal(again.kinematic.gains, fresh_design.kinematic.gains)
    assert np.array_equal(again.dynamic.P, fresh_design.dynamic.P)
    assert again.settings == fresh_design.settings
    assert again.verification == fresh_design.verification


@pytest.mark.slow
def test_custom_settings_are_synthesised_once_then_cached(tmp_path):
    base = DesignSettings()
    settings = dataclasses.replace(
        base, kinematic=dataclasses.replace(base.kinematic, min_decay=0.12))
    first = load_design(settings, cache=tmp_path)
    cached = tmp_path / f"{settings.key()}.json"
    assert cached.exists() and first.passed
    stamp = cached.stat().st_mtime_ns
    second = load_design(settings, cache=tmp_path)
    assert cached.stat().st_mtime_ns == stamp
    assert np.array_equal(first.kinematic.gains, second.kinematic.gains)
    assert settings.key() != base.key()


def test_shipped_file_exists():
    assert SHIPPED_DESIGN.exists()


@pytest.mark.slow
def test_synthesize_json_prints_one_object(capsys):
    assert main(["synthesize", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) == {"kinematic", "dynamic", "verification"}
    k, d = data["kinematic"], data["dynamic"]
    assert k["scheduling"] == ["v_d", "omega", "theta_e"]
    assert np.array(k["gains"]).shape == (8, 2, 3) and len(k["vertices"]) == 8
    assert k["sample_time_s"] == 0.1 and d["sample_time_s"] == 0.01
    assert d["scheduling"] == ["v", "sigma"] and np.array(d["gains"]).shape == (4, 2, 6)
    assert d["state"] == ["v", "alpha", "omega", "F_xR", "delta", "i_p"]
    assert d["sigma_offset"] == pytest.approx(0.5236, abs=1e-4) and d["filter_gain"] == 50.0
    assert data["verification"]["dynamic"]["passed"] is True


def test_interior_scheduling_points_can_be_added_as_constraints():
    """With a grid point as an extra LMI, the certificate holds there by construction."""
    from sumo_lpv.lpv.synthesis import InteriorPoint

    k = KinematicDesignSettings()
    poly = k.polytope()
    point = np.array([9.5, 0.7, 0.05])
    extra = InteriorPoint(models.kinematic_A(*point), poly.weights(point))
    result = synthesize(kinematic_vertex_As(k), models.KINEMATIC_B, np.diag(k.q),
                        np.diag(k.r), PoleRegion(0.1, 3.0), interior=[extra])
    K = np.tensordot(poly.weights(point), result.gains, axes=1)
    Acl = models.kinematic_A(*point) + models.KINEMATIC_B @ K
    H = Acl @ result.P + result.P @ Acl.T + 2 * 0.1 * result.P
    assert np.linalg.eigvalsh(H).max() <= 1e-6 * np.linalg.eigvalsh(result.P).max()


@pytest.mark.slow
def test_shipped_paper_design_is_current_and_verifies():
    """``lpv-paper``'s design (filter gain 10) as for the default one: it is what its
    settings give, verified again, with the objectives of a fresh synthesis."""
    shipped = Design.load(PAPER_DESIGN)
    assert shipped.settings.key() == PAPER_SETTINGS.key()
    assert shipped.settings.dynamic.filter_gain == 10.0
    rerun = verify_design(shipped.settings, shipped.kinematic, shipped.dynamic)
    assert all(r.passed for r in rerun.values())
    fresh = synthesize_design(PAPER_SETTINGS)
    assert fresh.passed
    for name in ("kinematic", "dynamic"):
        assert getattr(shipped, name).objective_value == pytest.approx(
            getattr(fresh, name).objective_value, rel=OBJECTIVE_RTOL), name
