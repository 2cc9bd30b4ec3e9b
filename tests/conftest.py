"""Shared fixtures: one synthesised design per session (the solver runs once).

``pytest --design fresh`` runs the whole suite with a design synthesised on this machine
(through ``$SUMO_LPV_DESIGN``, so subprocesses use it too) instead of the shipped one.
"""

from __future__ import annotations

import os
import signal
import sys
import tempfile
from pathlib import Path

import pytest

from sumo_lpv.lpv.design import (
    DESIGN_ENV,
    SHIPPED_DESIGN,
    Design,
    DesignSettings,
    synthesize_design,
)

sys.path.insert(0, str(Path(__file__).parent))


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--design", choices=("shipped", "fresh"), default="shipped",
                     help="the LPV design every test runs with (default: the shipped one)")


def pytest_configure(config: pytest.Config) -> None:
    if config.getoption("--design") == "fresh":
        path = Path(tempfile.mkdtemp(prefix="sumo-lpv-design-")) / "design.json"
        synthesize_design(DesignSettings()).save(path)
        os.environ[DESIGN_ENV] = str(path)


@pytest.fixture(scope="session")
def fresh_design() -> Design:
    """The default settings solved now, not read from the shipped file."""
    return synthesize_design(DesignSettings())


@pytest.fixture(scope="session")
def shipped_design() -> Design:
    return Design.load(SHIPPED_DESIGN)


@pytest.fixture
def own_signals():
    """main() installs SIGINT / SIGTERM / SIGHUP handlers: give pytest its own back
    afterwards."""
    saved = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    yield
    for s, handler in saved.items():
        signal.signal(s, handler)


@pytest.fixture(scope="session")
def networks(tmp_path_factory):
    """Paths of the synthetic test networks, built once per session."""
    import sumo_networks

    root = tmp_path_factory.mktemp("networks")
    return {name: getattr(sumo_networks, name)(root / name)
            for name in ("straight", "curve", "ring", "signalled", "grid3")}


@pytest.fixture(scope="session")
def nets(tmp_path_factory):
    """The small networks of the city-driving and route tests, built once per session."""
    import sumo_networks

    root = tmp_path_factory.mktemp("city_nets")
    return {"bus": sumo_networks.bus_lanes(root / "bus"),
            "narrow": sumo_networks.dead_end(root / "narrow", 1),
            "wide": sumo_networks.dead_end(root / "wide", 3),
            "corner": sumo_networks.sharp_corner(root / "corner"),
            "acute": sumo_networks.acute_corner(root / "acute"),
            "two_way": sumo_networks.two_way_corner(root / "two_way"),
            "signals": sumo_networks.two_signals(root / "signals"),
            "straight": sumo_networks.straight(root / "straight")}
