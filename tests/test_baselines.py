"""Every controller in the same harness: it completes the curve and the 3x3 grid."""

from __future__ import annotations

import pytest

from sumo_lpv.config import load_scenario
from sumo_lpv.control.registry import NAMES
from sumo_lpv.run import execute


@pytest.mark.parametrize("controller", NAMES)
def test_controller_completes_the_curve(controller, networks, tmp_path):
    scenario = load_scenario(networks["curve"], {
        "controller": controller, "density": 0.0, "duration": 120.0,
        "ego": {"route": ["AB", "BC", "CD"]}, "output": {"plots": False}})
    summary = execute(scenario, tmp_path).summary
    assert summary["route_completed"] and summary["collisions"] == 0
    assert summary["controller"] == controller
    assert summary["max_abs_lat_m"] < 0.5  # stayed on its lane


@pytest.mark.parametrize("controller", NAMES)
def test_controller_completes_the_grid_with_traffic(controller, networks, tmp_path):
    scenario = load_scenario(networks["grid3"], {
        "controller": controller, "density": 40.0, "seed": 3, "duration": 400.0,
        "output": {"plots": False}})
    summary = execute(scenario, tmp_path).summary
    assert summary["route_completed"] and summary["collisions"] == 0
